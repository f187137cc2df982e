# docker compose -f docker/compose.yaml up --build
# The API is then on http://127.0.0.1:8080 (published on loopback only); the database is
# kept in the named volume sphbim-data across restarts and rebuilds.
services:
  sphbim-server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: sphbim-server
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - sphbim-data:/data
    environment:
      # Set a token to require Authorization: Bearer ... on every request but /healthz.
      SPHBIM_TOKEN: ${SPHBIM_TOKEN:-}
    stop_grace_period: 10s
    restart: unless-stopped

volumes:
  sphbim-data:
