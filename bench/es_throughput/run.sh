#!/usr/bin/env bash
# Builds and runs es_throughput; writes bench/results/es_throughput.{json,md} (README.md next to this file).
#
#   bench/es_throughput/run.sh [--build-dir DIR] [--] [es_throughput options: --quick, --no-write, --output-dir]
#
# bench/run_target.sh does the configure (Release, TRIBOFIX_BENCH=ON, tests off, default build
# dir /tmp/tribofix-bench), the build of this one target and the pinned run.
exec "$(dirname "${BASH_SOURCE[0]}")/../run_target.sh" es_throughput "$@"
