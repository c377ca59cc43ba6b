#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh) and runs the whole test suite with ctest.
#   scripts/test.sh          # the default suite (fast: minutes)
#   scripts/test.sh --long   # also the long validations (ctest label "long")
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build}
"$root/scripts/setup.sh"

# Open MPI refuses root without these; tests may start MPI ranks.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

label_args=(-LE long)
[ "${1:-}" = "--long" ] && label_args=()
ctest --test-dir "$build_dir" --output-on-failure -j"${JOBS:-2}" "${label_args[@]}"
