#!/usr/bin/env bash
# Builds and runs neighbor_list_build (NeighborList::build on rows in and out of cell order, see
# main.cpp); writes bench/results/neighbor_list_build.md with its output.
#
#   bench/neighbor_list_build/run.sh [--build-dir DIR] [--] [n_side [repeats]]
#   EXE=build/bench/neighbor_list_build/neighbor_list_build bench/neighbor_list_build/run.sh   (an existing build)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="$here/../results/neighbor_list_build.md"
if [[ -n "${EXE:-}" ]]; then
  pin=()
  if command -v taskset > /dev/null && [[ $(nproc) -gt 1 ]]; then pin=(taskset -c "$(($(nproc) - 1))"); fi
  run=("${pin[@]}" "$EXE" "$@")
else
  run=("$here/../run_target.sh" neighbor_list_build "$@")
fi
{
  echo "# NeighborList::build (bench/neighbor_list_build/run.sh)"
  echo
  echo "Median of the builds, wall and thread CPU time; hash = the CSR arrays (equal hashes: the same list)."
  echo "Load average at the start: $(cut -d' ' -f1 /proc/loadavg) on $(nproc) cores."
  echo
  echo '```'
  "${run[@]}"
  echo '```'
} > "$out.tmp"
mv "$out.tmp" "$out"
cat "$out"
