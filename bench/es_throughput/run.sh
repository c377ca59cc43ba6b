#!/usr/bin/env bash
# Builds and runs the electrostatic force-model cost-and-error benchmark; writes bench/results/es_throughput.{json,md}.
#
#   bench/es_throughput/run.sh [--build-dir DIR] [--] [es_throughput options]
#
# --build-dir    build directory (default /tmp/tribofix-bench)
# Everything else goes to es_throughput (es_throughput --help): --quick (the 1e4 bed), --no-write, --output-dir.
# The binary is pinned to one core with taskset when there is one.
#
# The build is the project's own (Release, TRIBOFIX_BENCH=ON, tests off); it needs the line
# add_subdirectory(es_throughput) in bench/CMakeLists.txt.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=/tmp/tribofix-bench
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build="$2"; shift 2 ;;
    --) shift; args+=("$@"); break ;;
    *) args+=("$1"); shift ;;
  esac
done
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DTRIBOFIX_BENCH=ON -DTRIBOFIX_TESTS=OFF \
      > "$build.configure.log"
cmake --build "$build" -j2 --target es_throughput > "$build.build.log"
exe="$build/bench/es_throughput/es_throughput"
pin=()
if command -v taskset > /dev/null && [[ $(nproc) -gt 1 ]]; then pin=(taskset -c "$(($(nproc) - 1))"); fi
"${pin[@]}" "$exe" "${args[@]+"${args[@]}"}"
