# sphbim-server in a container. Build from the repository root:
#   docker build -f docker/Dockerfile -t sphbim-server .
#   podman build -f docker/Dockerfile --ignorefile docker/Dockerfile.dockerignore -t sphbim-server .
#   docker run -p 127.0.0.1:8080:8080 -v sphbim-data:/data sphbim-server
# or the compose file beside this one; docker/test.sh builds and checks all of it.

# --- build stage: compilers, the -dev packages, npm for Plotly.js (the page) ---------------
FROM debian:12 AS build
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      g++ cmake ninja-build pkg-config ca-certificates \
      libeigen3-dev nlohmann-json3-dev libcli11-dev \
      libcpp-httplib-dev libsqlite3-dev libssl-dev libmd-dev \
      nodejs npm \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
# Extra CA certificates for npm's HTTPS, for networks whose proxy re-signs TLS traffic.
# docker/ca-certificates/ is in the repository but holds nothing else (git ignores its
# contents), so elsewhere this adds nothing; put PEM files named *.crt there to trust them
# (docker/test.sh copies the host's /usr/local/share/ca-certificates/*.crt). They are trusted in
# this stage only: the runtime image makes no outgoing connections and never sees them.
COPY docker/ca-certificates/ /usr/local/share/ca-certificates/sphbim-build/
RUN update-ca-certificates
WORKDIR /src
# What the build reads, and no more, so that edits elsewhere (docs/, tests/, scripts/, docker/)
# do not invalidate the compiled layer. A new top-level source folder must be added here.
COPY CMakeLists.txt ./
COPY engine/ engine/
COPY verification/ verification/
COPY server/ server/
COPY bench/ bench/
COPY web/ web/
# Only what the image ships: the server, the command line and the page (npm ci fetches the
# Plotly.js pinned by web/package-lock.json), staged where the binaries look for it by default.
# No tests; SPHBIM_NATIVE stays OFF, since the image runs on machines other than the builder.
ARG JOBS=2
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DSPHBIM_BUILD_TESTS=OFF -DSPHBIM_NATIVE=OFF \
      -DSPHBIM_WEB_ROOT=/usr/share/sphbim/web \
 && cmake --build /build -j "${JOBS}" --target sphbim-server sphbim sphbim_web \
 && strip /build/server/service/sphbim-server /build/server/cli/sphbim \
 && test -s /usr/share/sphbim/web/vendor/plotly.min.js
# Marks this stage's image (about 1 GB, kept untagged as the build cache) so that the build
# caches of earlier sources can be found and removed (docker/test.sh keeps the newest).
LABEL org.sphbim.stage=build

# --- runtime stage: only the shared libraries the binaries load ---------------------------
FROM debian:12-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends libcpp-httplib0.11 libsqlite3-0 libssl3 libmd0 \
 && apt-get clean && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /data --shell /usr/sbin/nologin sphbim \
 && mkdir -p /data && chown sphbim:sphbim /data
COPY --from=build /build/server/service/sphbim-server /build/server/cli/sphbim /usr/local/bin/
# The page served at / (and used by `sphbim report --html`): web/ and Plotly.js.
COPY --from=build /usr/share/sphbim/web /usr/share/sphbim/web
USER sphbim
# The database (and its -wal/-shm files) lives on the volume.
VOLUME ["/data"]
EXPOSE 8080
# Exec form: the server is PID 1 and receives SIGTERM from `docker stop` itself; it stops
# accepting, lets running points finish (--grace-seconds, below docker's default 10 s stop
# timeout) and exits 0. Inside the container it must bind 0.0.0.0 to be reachable.
# A token is taken from the SPHBIM_TOKEN environment variable when set. Arguments given to
# `docker run IMAGE ...` are appended (e.g. --workers 4).
ENTRYPOINT ["/usr/local/bin/sphbim-server", "--db", "/data/sphbim.db", "--bind", "0.0.0.0", "--port", "8080", "--grace-seconds", "8"]
# No HEALTHCHECK: the slim image has no HTTP client; probe GET /healthz from outside
# (docker/test.sh does), or from your orchestrator.
