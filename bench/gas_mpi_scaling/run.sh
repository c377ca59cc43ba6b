#!/usr/bin/env bash
# Strong scaling 1 -> 2 MPI ranks of the gas solve alone (issue 7 item 2): the pure-CFD jet of
# bench/gas_mpi_scaling/mfix.dat (32 000 cells), serially, at 2 ranks with the gas in slabs of K
# (GAS_DECOMPOSITION = 'SLABS') and replicated ('REPLICATED', every rank solves everything: the
# baseline the slabs replace). The cost per fluid step is the wall-time difference of a run to
# TSTOP_LONG and one to TSTOP_SHORT, each the fastest of REPEATS runs (bench/timed_run.sh).
# Writes bench/results/gas_mpi_scaling.{json,md}.
#
#   bench/gas_mpi_scaling/run.sh [TRIBOFIX_EXE]   (default: build/tribofix)
#
# Needs 2 idle cores for a meaningful number.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
exe="$(realpath "${1:-$root/build/tribofix}")"
mpirun="${MPIRUN:-mpirun}"
short="${TSTOP_SHORT:-5.0E-3}"
long="${TSTOP_LONG:-2.5E-2}"
work="$(mktemp -d /tmp/tribofix_gas_mpi.XXXXXX)"
trap 'rm -rf "$work"' EXIT
load="$(cut -d' ' -f1 /proc/loadavg)"
deck="$here/mfix.dat"

source "$root/bench/timed_run.sh"

for spec in "serial 0" "np2_slabs 2 GAS_DECOMPOSITION=SLABS" "np2_replicated 2 GAS_DECOMPOSITION=REPLICATED"; do
  set -- $spec
  name=$1 ranks=$2
  shift 2
  timed_run "${name}_short" "$ranks" "$@" "TSTOP=$short"
  timed_run "${name}_long" "$ranks" "$@" "TSTOP=$long"
done

/usr/bin/python3 - "$work" "$root/bench/results" "$load" "$short" "$long" <<'PY'
import csv, json, os, sys, pathlib, platform
work, out, load = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), float(sys.argv[3])
short, long_ = float(sys.argv[4]), float(sys.argv[5])
times = dict(line.split() for line in (work / "times.txt").read_text().splitlines())
def outer_iterations(name):
    rows = list(csv.DictReader((work / name / "JET_timing.csv").read_text().splitlines()))
    return float(rows[-1]["outer_iterations_total"])
steps = round((long_ - short) / 1.0e-3)
result = {"case": "bench/gas_mpi_scaling/mfix.dat (20 x 80 x 20 cells, pure CFD)", "load_average_at_start": load,
          "fluid_steps_timed": steps, "tstop_short_s": short, "tstop_long_s": long_, "machine": platform.machine(),
          "repeats": int(os.environ.get("REPEATS", "3")), "runs": []}
base = None
for name, ranks in (("serial", 1), ("np2_slabs", 2), ("np2_replicated", 2)):
    step = (float(times[name + "_long"]) - float(times[name + "_short"])) / steps
    base = step if name == "serial" else base
    iterations = outer_iterations(name + "_long") - outer_iterations(name + "_short")
    result["runs"].append({"name": name, "ranks": ranks, "fluid_step_s": step, "speedup": base / step,
                           "efficiency": base / step / ranks, "outer_iterations_per_step": iterations / steps})
(out / "gas_mpi_scaling.json").write_text(json.dumps(result, indent=2) + "\n")
lines = ["# Gas solve alone, 1 -> 2 MPI ranks (bench/gas_mpi_scaling/run.sh)", "",
         f"Pure-CFD jet, 20 x 80 x 20 cells, MFIX default numerics, DT = 1e-3 s. Cost per fluid step: wall-time "
         f"difference of runs to {long_} s and {short} s (each the fastest of {result['repeats']} runs) over {steps} "
         f"fluid steps. Load average at the start: {load} on 2 cores.", "",
         "| run | ranks | s per fluid step | outer iterations per step | speed-up | efficiency |", "|---|---|---|---|---|---|"]
for r in result["runs"]:
    lines.append(f'| {r["name"]} | {r["ranks"]} | {r["fluid_step_s"]:.4f} | {r["outer_iterations_per_step"]:.1f} | '
                 f'{r["speedup"]:.2f} | {100 * r["efficiency"]:.0f} % |')
(out / "gas_mpi_scaling.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
PY
