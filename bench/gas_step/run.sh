#!/usr/bin/env bash
# Builds and runs the gas step benchmark; writes bench/results/gas_step.{json,md} (README.md).
#
#   bench/gas_step/run.sh [--build-dir DIR] [--] [gas_step options, e.g. --steps N]
#
# bench/run_target.sh does the configure, the build of this one target and the pinned run.
exec "$(dirname "${BASH_SOURCE[0]}")/../run_target.sh" gas_step "$@"
