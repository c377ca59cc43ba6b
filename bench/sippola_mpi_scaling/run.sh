#!/usr/bin/env bash
# Strong scaling 1 -> 2 MPI ranks of the reduced Sippola column (issue 7 benchmark): the tutorial
# deck with its one reduction override (IC_DES_NP(2,1) = 35100), gas (replicated), tribocharging
# and each electrostatic model, run serially and at 2 ranks on NODESJ slabs and on METIS.
# The cost per fluid step is the wall-time difference of a run to TSTOP_LONG and one to
# TSTOP_SHORT (start-up, seeding and the first outputs cancel). Writes
# bench/results/sippola_mpi_scaling.{json,md}, with the load average at the start and the
# particles-per-rank imbalance the runs log.
#
#   bench/sippola_mpi_scaling/run.sh [TRIBOFIX_EXE] [MODELS]   (default: build/tribofix; NONE,DIPOLE_LR)
#
# Needs 2 idle cores for a meaningful number.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
exe="$(realpath "${1:-$root/build/tribofix}")"
models="${2:-NONE,DIPOLE_LR}"
mpirun="${MPIRUN:-mpirun}"
short="${TSTOP_SHORT:-1.0E-3}"
long="${TSTOP_LONG:-6.0E-3}"
work="$(mktemp -d /tmp/tribofix_sippola_mpi.XXXXXX)"
trap 'rm -rf "$work"' EXIT
load="$(cut -d' ' -f1 /proc/loadavg)"
deck="$root/tutorials/sippola_column/mfix.dat"

source "$root/bench/timed_run.sh"

common=("IC_DES_NP(2,1)=35100" "RES_DT=1" "PART_SNAPSHOT_DT=1")
IFS=, read -r -a model_list <<< "$models"
for model in "${model_list[@]}"; do
  es=("DES_ES_MODEL=$model")
  [ "$model" = NONE ] && es=("DES_ES_MODEL=NONE" "DES_TRIBOCHARGING=.F.")
  for spec in "serial 0" "np2_nodesj 2 NODESJ=2" "np2_metis 2 DOMAIN_DECOMPOSITION=METIS"; do
    set -- $spec
    name="${model}_$1" ranks=$2
    shift 2
    timed_run "${name}_short" "$ranks" "${common[@]}" "${es[@]}" "$@" "TSTOP=$short"
    timed_run "${name}_long" "$ranks" "${common[@]}" "${es[@]}" "$@" "TSTOP=$long"
  done
done

/usr/bin/python3 - "$work" "$root/bench/results" "$load" "$models" "$short" "$long" <<'PY'
import json, re, sys, pathlib, platform
work, out, load = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), float(sys.argv[3])
models, short, long_ = sys.argv[4].split(","), float(sys.argv[5]), float(sys.argv[6])
times = dict(line.split() for line in (work / "times.txt").read_text().splitlines())
def imbalance(name):
    text = (work / name / "SIPPOLA.LOG").read_text() if (work / name / "SIPPOLA.LOG").exists() else ""
    found = re.findall(r"imbalance max/mean ([0-9.]+)", text)
    return float(found[-1]) if found else None
steps = round((long_ - short) / 1.0e-4)
result = {"case": "tutorials/sippola_column/mfix.dat IC_DES_NP(2,1)=35100", "load_average_at_start": load,
          "fluid_steps_timed": steps, "tstop_short_s": short, "tstop_long_s": long_, "machine": platform.machine(),
          "runs": []}
for model in models:
    base = None
    for name, ranks in (("serial", 1), ("np2_nodesj", 2), ("np2_metis", 2)):
        key = f"{model}_{name}"
        step = (float(times[key + "_long"]) - float(times[key + "_short"])) / steps
        base = step if name == "serial" else base
        result["runs"].append({"model": model, "name": name, "ranks": ranks, "fluid_step_s": step,
                               "speedup": base / step, "efficiency": base / step / ranks,
                               "imbalance_end": imbalance(key + "_long") if ranks > 1 else None})
(out / "sippola_mpi_scaling.json").write_text(json.dumps(result, indent=2) + "\n")
lines = ["# Reduced Sippola column, 1 -> 2 MPI ranks (bench/sippola_mpi_scaling/run.sh)", "",
         f"35 100 particles, 10 x 60 x 10 gas cells (replicated on every rank), tribocharging on except for NONE. "
         f"Cost per fluid step (DT = 1e-4 s): wall-time difference of runs to {long_} s and {short} s over "
         f"{steps} fluid steps. Load average at the start: {load} on 2 cores.", "",
         "| model | run | ranks | s per fluid step | speed-up | efficiency | imbalance max/mean (end) |",
         "|---|---|---|---|---|---|---|"]
for r in result["runs"]:
    imb = f'{r["imbalance_end"]:.2f}' if r["imbalance_end"] else "-"
    lines.append(f'| {r["model"]} | {r["name"]} | {r["ranks"]} | {r["fluid_step_s"]:.3f} | {r["speedup"]:.2f} | '
                 f'{100 * r["efficiency"]:.0f} % | {imb} |')
(out / "sippola_mpi_scaling.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
PY
