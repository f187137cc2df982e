#!/usr/bin/env bash
# Builds the image from docker/Dockerfile with podman, brings docker/compose.yaml up
# (podman-compose), checks GET /healthz, submits one small sweep and reads its results,
# restarts the service and finds the same results on the volume, then tears it all down.
#   docker/test.sh            (host port 18080; SPHBIM_TEST_PORT=N picks another)
# Needs no registry: the base images debian:12 and debian:12-slim are made once with
# debootstrap from the Debian mirror apt uses (SPHBIM_DEBIAN_MIRROR overrides it) and kept.
# Installs what it lacks with apt-get when run as root. Leaves no container, volume or network
# behind, even when a step fails; the built image stays (its size is printed at the end).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
port="${SPHBIM_TEST_PORT:-18080}"
project=sphbim-docker-test
image=localhost/sphbim-server:latest
started=$SECONDS

say() { printf '\n== %s (%ds)\n' "$*" $((SECONDS - started)); }
fail() {
  echo "docker/test.sh: FAIL: $*" >&2
  exit 1
}

# --- the tools ------------------------------------------------------------------------------
need=()
for tool in podman:podman runc:runc podman-compose:podman-compose debootstrap:debootstrap \
  curl:curl jq:jq; do
  command -v "${tool%%:*}" >/dev/null || need+=("${tool#*:}")
done
if ((${#need[@]})); then
  [[ $(id -u) == 0 ]] || fail "missing ${need[*]}: install them (apt-get install ${need[*]})"
  say "installing ${need[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}"
fi

work="$(mktemp -d)"
# podman's own settings for this run: runc (crun fails on hybrid cgroups) and the ulimits the
# host allows (podman's defaults ask for more than an unprivileged host may grant).
cat >"$work/containers.conf" <<'EOF'
[containers]
default_ulimits = ["nofile=20000:20000", "nproc=32768:32768"]

[engine]
runtime = "runc"
EOF
export CONTAINERS_CONF="$work/containers.conf"

compose() { podman-compose -p "$project" -f "$here/docker/compose.yaml" "$@"; }
copied_certs=()
cleanup() {
  local status=$?
  set +e
  echo "== tearing down"
  compose down -v >/dev/null 2>&1
  podman ps -aq --filter "label=io.podman.compose.project=$project" | xargs -r podman rm -f >/dev/null
  podman volume ls -q --filter "label=io.podman.compose.project=$project" |
    xargs -r podman volume rm -f >/dev/null
  podman network ls -q --filter "label=io.podman.compose.project=$project" |
    xargs -r podman network rm -f >/dev/null
  podman rm -f "$project-slim" >/dev/null 2>&1
  for cert in "${copied_certs[@]}"; do rm -f "$here/docker/ca-certificates/$cert"; done
  rm -rf "$work"
  ((status == 0)) || echo "docker/test.sh: failed (status $status) after $((SECONDS - started)) s" >&2
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM # so that the EXIT trap runs when interrupted too

# --- the base images, by debootstrap (no registry is needed) ------------------------------------
# The first URI whose suites include $1, from the one-line and deb822 apt sources.
apt_uri() {
  local files=() f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
    [[ -f $f ]] && files+=("$f")
  done
  ((${#files[@]})) || return 0
  awk -v suite="$1" '
      /^[[:space:]]*deb[[:space:]]/ {
        i = 2; if ($i ~ /^\[/) { while ($i !~ /\]$/) i++; i++ }
        if ($(i + 1) == suite) { print $i; exit }
      }
      /^URIs:/ { uri = $2 }
      /^Suites:/ { for (j = 2; j <= NF; j++) if ($j == suite && uri != "") { print uri; exit } }
      /^[[:space:]]*$/ { uri = "" }' "${files[@]}"
}
if ! podman image exists localhost/debian:12; then
  mirror="${SPHBIM_DEBIAN_MIRROR:-$(apt_uri bookworm)}"
  mirror="${mirror:-http://deb.debian.org/debian}"
  security="$(apt_uri bookworm-security)"
  security="${security:-http://deb.debian.org/debian-security}"
  say "debian:12: debootstrap bookworm from $mirror"
  rootfs="$work/rootfs"
  debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$work/debootstrap.log" 2>&1 ||
    {
      tail -20 "$work/debootstrap.log"
      fail "debootstrap"
    }
  cat >"$rootfs/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb $security bookworm-security main
EOF
  chroot "$rootfs" apt-get clean
  rm -rf "${rootfs:?}"/var/lib/apt/lists/* "${rootfs:?}"/var/cache/apt/*.bin
  tar -C "$rootfs" -c . | podman import --change 'CMD ["/bin/bash"]' - localhost/debian:12 >/dev/null
  rm -rf "${rootfs:?}"
fi
if ! podman image exists localhost/debian:12-slim; then
  # As Debian's own slim images: no documentation (but the copyrights), manual pages or
  # translations, now or in the packages installed later.
  say "debian:12-slim: debian:12 without documentation, manual pages and translations"
  slim="$work/slim"
  mkdir "$slim"
  podman create --name "$project-slim" localhost/debian:12 /bin/true >/dev/null
  podman export "$project-slim" | tar -C "$slim" -x
  podman rm "$project-slim" >/dev/null
  find "${slim:?}/usr/share/doc" -mindepth 1 ! -type d ! -name copyright -delete
  find "${slim:?}/usr/share/doc" -mindepth 1 -type d -empty -delete
  rm -rf "${slim:?}"/usr/share/{man,info,locale,groff,lintian}/*
  printf 'path-exclude /usr/share/%s/*\n' doc man info locale groff lintian \
    >"$slim/etc/dpkg/dpkg.cfg.d/slim"
  echo 'path-include /usr/share/doc/*/copyright' >>"$slim/etc/dpkg/dpkg.cfg.d/slim"
  tar -C "$slim" -c . | podman import --change 'CMD ["/bin/bash"]' - localhost/debian:12-slim \
    >/dev/null
  rm -rf "${slim:?}"
fi

# --- the image, from the real Dockerfile ----------------------------------------------------
for cert in /usr/local/share/ca-certificates/*.crt; do
  [[ -f $cert ]] || continue
  name="host-$(basename "$cert")"
  cp "$cert" "$here/docker/ca-certificates/$name"
  copied_certs+=("$name")
done
say "building $image (${#copied_certs[@]} extra CA certificates)"
podman build --ignorefile "$here/docker/Dockerfile.dockerignore" -f "$here/docker/Dockerfile" \
  -t "$image" "$here"
# The build stage stays as an untagged image, the cache of the next build: keep the newest,
# remove those of earlier sources.
podman images -q --filter dangling=true --filter label=org.sphbim.stage=build | tail -n +2 |
  xargs -r podman rmi >/dev/null || true

# --- up, a sweep, a restart ---------------------------------------------------------------
base="http://127.0.0.1:$port"
wait_healthy() {
  for _ in $(seq 1 100); do
    [[ $(curl -s -o /dev/null -w '%{http_code}' "$base/healthz") == 200 ]] && return 0
    sleep 0.2
  done
  compose logs >&2 || true
  fail "GET /healthz did not answer 200 within 20 s"
}
export SPHBIM_PORT="$port"
unset SPHBIM_TOKEN
say "compose up on port $port"
compose up -d
wait_healthy

# The page and the Plotly.js that npm ci fetched in the build stage.
curl -sf "$base/" | grep -q '<script src="/web/plotly.min.js">' || fail "GET / is not the page"
plotly_bytes="$(curl -sf "$base/web/plotly.min.js" | wc -c)"
((plotly_bytes > 1000000)) || fail "GET /web/plotly.min.js: $plotly_bytes bytes"
echo "GET /healthz 200; the page and Plotly.js ($plotly_bytes bytes) served"

say "a sweep: 2 resolutions x 2 probes (plane wall)"
spec='{"base": {"probes": {"d_over_R": [0, 0.5]}},
       "axes": [{"key": "particles.R_over_dx", "list": [2, 4]}]}'
headers="$work/headers"
curl -sf -D "$headers" -o "$work/submitted.json" -X POST "$base/v1/sweeps" \
  -H 'Content-Type: application/json' -d "$spec" || fail "POST /v1/sweeps"
grep -q '^HTTP/1.1 202' "$headers" || fail "POST /v1/sweeps: $(head -1 "$headers")"
location="$(tr -d '\r' <"$headers" | awk 'tolower($1) == "location:" { print $2 }')"
[[ $location == /v1/sweeps/* ]] || fail "no Location header: $(cat "$headers")"
state=
for _ in $(seq 1 150); do
  state="$(curl -sf "$base$location" | jq -r .state)"
  [[ $state == "done" || $state == failed || $state == cancelled ]] && break
  sleep 0.2
done
[[ $state == "done" ]] || fail "sweep $location ended $state (or not within 30 s)"
curl -sf "$base$location/results" >"$work/results-before.json" || fail "GET results"
rows="$(jq '.items | length' "$work/results-before.json")"
[[ $rows == 4 ]] || fail "expected 4 result rows (2 points x 2 probes), got $rows"
[[ $(jq '[.items[].hash] | unique | length' "$work/results-before.json") == 2 ]] ||
  fail "expected the rows of 2 distinct points"
echo "sweep $location done, $rows result rows"

say "restart (down, up; the volume stays)"
compose down
compose up -d
wait_healthy
[[ $(curl -sf "$base$location" | jq -r .state) == "done" ]] || fail "sweep not done after restart"
curl -sf "$base$location/results" >"$work/results-after.json" || fail "GET results after restart"
cmp -s "$work/results-before.json" "$work/results-after.json" ||
  fail "results differ after the restart"
echo "the same $rows result rows after the restart"

size="$(podman image inspect --format '{{.Size}}' "$image")"
say "PASS; image $image: $((size / 1000000)) MB ($size bytes)"
