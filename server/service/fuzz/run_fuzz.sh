#!/bin/sh
# Builds the request fuzzer with clang (libFuzzer + ASan + UBSan, the whole tree
# instrumented) and runs it for SECONDS (default 60). Usage: run_fuzz.sh [SECONDS]
# Build folder: $SPHBIM_FUZZ_BUILD or build/fuzz. Findings are written there (crash-*).
set -eu
seconds=${1:-60}
root=$(cd "$(dirname "$0")/../../.." && pwd)
build=${SPHBIM_FUZZ_BUILD:-$root/build/fuzz}
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSPHBIM_FUZZ=ON -DSPHBIM_BUILD_TESTS=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
cmake --build "$build" --target request_fuzzer
mkdir -p "$build/fuzz-corpus"
cd "$build"
exec "$build/server/service/fuzz/request_fuzzer" -max_total_time="$seconds" -max_len=4096 \
  -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  "$build/fuzz-corpus" "$root/server/service/fuzz/corpus"
