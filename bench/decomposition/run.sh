#!/usr/bin/env bash
# Builds and runs the decomposition benchmark; writes bench/results/decomposition.{json,md}.
#
#   bench/decomposition/run.sh [--build-dir DIR] [--] [decomposition options: --particles N,
#                              --seed S, --no-write, --output-dir DIR]
#
# bench/run_target.sh does the configure (Release, TRIBOFIX_BENCH=ON, tests off, default build
# dir /tmp/tribofix-bench), the build of this one target and the pinned run. The benchmark is
# serial: it partitions on one rank as rank 0 does in a run (model/parallel/metis_partition.h).
exec "$(dirname "${BASH_SOURCE[0]}")/../run_target.sh" decomposition "$@"
