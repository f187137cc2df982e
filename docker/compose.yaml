# docker compose -f docker/compose.yaml up --build      (or podman-compose -f ...)
# The API is then on http://127.0.0.1:8080 (published on loopback only; SPHBIM_PORT picks
# another host port); the database is kept in the named volume sphbim-data across restarts
# and rebuilds.
services:
  sphbim-server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: sphbim-server
    ports:
      - "127.0.0.1:${SPHBIM_PORT:-8080}:8080"
    volumes:
      - sphbim-data:/data
    environment:
      # Passed on from the shell when set there: every request but /healthz then needs
      # Authorization: Bearer $SPHBIM_TOKEN. Unset, the server needs no token.
      - SPHBIM_TOKEN
    stop_grace_period: 10s
    restart: unless-stopped

volumes:
  sphbim-data:
