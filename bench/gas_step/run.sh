#!/usr/bin/env bash
# Builds and runs the gas step benchmark; writes bench/results/gas_step.{json,md}.
#   bench/gas_step/run.sh [--build-dir DIR] [-- --steps N]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=/tmp/tribofix-bench-gas
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build="$2"; shift 2 ;;
    --) shift; args+=("$@"); break ;;
    *) args+=("$1"); shift ;;
  esac
done
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DTRIBOFIX_TESTS=OFF -DTRIBOFIX_BENCH=ON >/dev/null
cmake --build "$build" -j2 --target gas_step
runner=()
command -v taskset >/dev/null && runner=(taskset -c 0)
"${runner[@]}" "$build/bench/gas_step/gas_step" "${args[@]}"
