# sphbim-server in a container. Build from the repository root:
#   docker build -f docker/Dockerfile -t sphbim-server .
#   docker run -p 8080:8080 -v sphbim-data:/data sphbim-server
# (or `docker compose -f docker/compose.yaml up`). Not built on the development machine,
# which has no Docker engine: written by reading, keep it simple.

# --- build stage: compilers, the -dev packages, npm for Plotly.js (the page) ---------------
FROM debian:12 AS build
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      g++ cmake ninja-build pkg-config \
      libeigen3-dev nlohmann-json3-dev libcli11-dev \
      libcpp-httplib-dev libsqlite3-dev libssl-dev zlib1g-dev libbrotli-dev \
      nodejs npm \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DSPHBIM_BUILD_TESTS=OFF -DSPHBIM_NATIVE=OFF \
 && cmake --build /build --target sphbim-server sphbim sphbim_web \
 && strip /build/server/service/sphbim-server /build/server/cli/sphbim

# --- runtime stage: only the shared libraries the binaries load ---------------------------
FROM debian:12-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libsqlite3-0 libcpp-httplib0.11 libssl3 zlib1g libbrotli1 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /data --shell /usr/sbin/nologin sphbim \
 && mkdir -p /data && chown sphbim:sphbim /data
COPY --from=build /build/server/service/sphbim-server /build/server/cli/sphbim /usr/local/bin/
# The page served at / : web/ and the Plotly.js that npm ci installed in the build stage.
COPY --from=build /build/web /usr/share/sphbim/web
USER sphbim
# The database (and its -wal/-shm files) lives on the volume.
VOLUME ["/data"]
EXPOSE 8080
# Exec form: the server is PID 1 and receives SIGTERM from `docker stop` itself; it stops
# accepting, lets running points finish (--grace-seconds, below docker's default 10 s stop
# timeout) and exits 0. Inside the container it must bind 0.0.0.0 to be reachable.
# A token is taken from the SPHBIM_TOKEN environment variable when set.
ENTRYPOINT ["/usr/local/bin/sphbim-server", "--db", "/data/sphbim.db", "--bind", "0.0.0.0", "--port", "8080", "--grace-seconds", "8", "--web-root", "/usr/share/sphbim/web"]
# No HEALTHCHECK: the slim image has no HTTP client; probe GET /healthz from outside
# (compose below, or your orchestrator).
