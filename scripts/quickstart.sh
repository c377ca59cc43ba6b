#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh) and runs the project's main job: the Sippola column's
# three-model comparison, reduced variant (tutorials/sippola_column/README.md: 35 100 particles,
# 30 ms, COULOMB / DIPOLE / DIPOLE_LR, 2 at a time; about 10-15 minutes on an idle 2-core machine),
# then its figures and the claims table.
#   scripts/quickstart.sh           # the main job
#   scripts/quickstart.sh --smoke   # the smallest tutorial instead (tutorials/usr_hooks, seconds)
# Each run gets its own folder under runs/, so nothing of an earlier run is overwritten.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build}
"$root/scripts/setup.sh"
stamp=$(date +%Y%m%d-%H%M%S)

if [ "${1:-}" = "--smoke" ]; then
  case_dir=$root/tutorials/usr_hooks
  run_dir=$root/runs/usr_hooks-$stamp
  mkdir -p "$run_dir"
  cp "$case_dir"/mfix.dat "$case_dir"/usr_*.cpp "$run_dir"/
  cd "$run_dir"
  "$build_dir/tribofix" -f mfix.dat
else
  case_dir=$root/tutorials/sippola_column
  run_dir=$root/runs/sippola_column-$stamp
  mkdir -p "$run_dir"
  cp "$case_dir"/mfix.dat "$run_dir"/
  cd "$run_dir"
  "$build_dir/tribofix" batch -f mfix.dat --vary DES_ES_MODEL=COULOMB,DIPOLE,DIPOLE_LR --jobs 2 'IC_DES_NP(2,1)=35100'
  /usr/bin/python3 "$case_dir/plot_sippola.py" batch
  echo "quickstart: figures and claims.md in $run_dir/batch/comparison"
fi
echo "quickstart: outputs in $run_dir"
ls -1 "$run_dir"
