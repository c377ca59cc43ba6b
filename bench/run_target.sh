#!/usr/bin/env bash
# Shared by the benchmarks' run.sh: configures the project (Release, TRIBOFIX_BENCH=ON, tests off),
# builds one benchmark target and runs it pinned to the last core.
#
#   bench/run_target.sh TARGET [--build-dir DIR] [--] [TARGET options]
#
# --build-dir    build directory (default /tmp/tribofix-bench)
set -euo pipefail
target="$1"
shift
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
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
cmake --build "$build" -j2 --target "$target" > "$build.build.log"
exe="$build/bench/$target/$target"
pin=()
if command -v taskset > /dev/null && [[ $(nproc) -gt 1 ]]; then pin=(taskset -c "$(($(nproc) - 1))"); fi
"${pin[@]}" "$exe" "${args[@]+"${args[@]}"}"
