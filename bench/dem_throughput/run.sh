#!/usr/bin/env bash
# Builds and runs the DEM throughput benchmark; writes bench/results/dem_throughput.{json,md}.
#
#   bench/dem_throughput/run.sh [--native] [--build-dir DIR] [--] [dem_throughput options]
#
# --native       configure with TRIBOFIX_NATIVE=ON (-march=native) in its own build directory
# --build-dir    build directory (default /tmp/tribofix-bench, /tmp/tribofix-bench-native)
# Everything else goes to dem_throughput (dem_throughput --help), e.g. --quick, --cases,
# --tag. The binary is pinned to one core with taskset when there is one.
#
# The build is the project's own (Release, TRIBOFIX_BENCH=ON, tests off).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
native=OFF
build=""
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --native) native=ON; shift ;;
    --build-dir) build="$2"; shift 2 ;;
    --) shift; args+=("$@"); break ;;
    *) args+=("$1"); shift ;;
  esac
done
if [[ -z "$build" ]]; then
  build=/tmp/tribofix-bench
  [[ "$native" == ON ]] && build=/tmp/tribofix-bench-native
fi
if [[ "$native" == ON && ! " ${args[*]-} " =~ " --tag " ]]; then
  args+=(--tag dem_throughput_native)
fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DTRIBOFIX_BENCH=ON -DTRIBOFIX_TESTS=OFF \
      -DTRIBOFIX_NATIVE="$native" > "$build.configure.log"
cmake --build "$build" -j2 --target dem_throughput > "$build.build.log"
exe="$build/bench/dem_throughput/dem_throughput"
pin=()
if command -v taskset > /dev/null && [[ $(nproc) -gt 1 ]]; then pin=(taskset -c "$(($(nproc) - 1))"); fi
"${pin[@]}" "$exe" "${args[@]}"
