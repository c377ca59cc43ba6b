#!/usr/bin/env bash
# Wall-clock per simulated second of the Sippola column for each electrostatic model, reduced and
# full case, one process; writes bench/results/sippola_wallclock.{json,md}.
#
#   bench/sippola_wallclock/run.sh [--build-dir DIR] [-- options of sippola_wallclock.py: --quick,
#                                   --models NONE,COULOMB, --cases reduced, --no-write]
#
# Builds the solver (Release, tests off) in the bench build dir (default /tmp/tribofix-bench).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=/tmp/tribofix-bench
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build="$2"; shift 2 ;;
    --) shift; args+=("$@"); break ;;
    *) args+=("$1"); shift ;;
  esac
done
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DTRIBOFIX_BENCH=ON -DTRIBOFIX_TESTS=OFF > "$build.configure.log"
cmake --build "$build" -j2 --target tribofix > "$build.build.log"
exec /usr/bin/python3 "$here/sippola_wallclock.py" --exe "$build/tribofix" "${args[@]+"${args[@]}"}"
