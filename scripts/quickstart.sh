#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh) and runs the project's main job on its default case.
# Until the Sippola column tutorial exists, the main job is the smallest tutorial there is:
# tutorials/usr_hooks (run control + C++ user hooks, checked against an analytic solution).
# Each run gets its own folder under runs/, so nothing of an earlier run is overwritten.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build}
"$root/scripts/setup.sh"

case_dir=$root/tutorials/usr_hooks
run_dir=$root/runs/usr_hooks-$(date +%Y%m%d-%H%M%S)
mkdir -p "$run_dir"
cp "$case_dir"/mfix.dat "$case_dir"/usr_*.cpp "$run_dir"/
cd "$run_dir"
"$build_dir/tribofix" -f mfix.dat
echo "quickstart: outputs in $run_dir"
ls -1 "$run_dir"
