#!/usr/bin/env bash
# Builds tribofix and the CFD-DEM cost-split benchmark, runs it; writes
# bench/results/cfd_dem_split.{json,md} (README.md).
#
#   bench/cfd_dem_split/run.sh [--build-dir DIR] [--] [cfd_dem_split options, e.g. --quick]
#
# bench/run_target.sh does the configure, the build of this one target (and of tribofix, a
# dependency) and the pinned run.
exec "$(dirname "${BASH_SOURCE[0]}")/../run_target.sh" cfd_dem_split "$@"
