#!/usr/bin/env bash
# Strong scaling 1 -> 2 MPI ranks of the reduced Sippola column (issue 7 benchmark): the tutorial
# deck with its one reduction override (IC_DES_NP(2,1) = 35100), gas, tribocharging and each
# electrostatic model, run serially and at 2 ranks on NODESJ slabs and on METIS, with the gas
# solved in slabs (GAS_DECOMPOSITION = 'SLABS', the default) and, on METIS, replicated, and on
# METIS with the cross-rank pairs computed on both ranks (DES_CROSS_RANK_PAIRS = 'TWICE'), and on
# METIS with dynamic load balance (DLB_DT = 5e-4 s, DLB_IMBALANCE = 1.05).
# The cost per fluid step is the wall-time difference of a run to TSTOP_LONG and one to
# TSTOP_SHORT (start-up, seeding and the first outputs cancel). Writes
# bench/results/sippola_mpi_scaling.{json,md}, with the load average at the start, rank 0's
# fluid (gas solve) time per step from RUN_NAME_timing.csv, and the particles-per-rank imbalance
# over time (the monitor's rank_imbalance column). ROUNDS (default 3): rounds of every point.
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
# Rounds: each runs every point once, and a point keeps its fastest round. The machine's speed
# drifts by tens of per cent over minutes; repeats of one point in a row would let a slow spell
# fall on some points only.
rounds="${ROUNDS:-3}"
for ((round = 1; round <= rounds; ++round)); do
for model in "${model_list[@]}"; do
  es=("DES_ES_MODEL=$model")
  [ "$model" = NONE ] && es=("DES_ES_MODEL=NONE" "DES_TRIBOCHARGING=.F.")
  for spec in "serial 0" "np2_nodesj 2 NODESJ=2" "np2_metis 2 DOMAIN_DECOMPOSITION=METIS" \
              "np2_metis_replicated 2 DOMAIN_DECOMPOSITION=METIS GAS_DECOMPOSITION=REPLICATED" \
              "np2_metis_twice 2 DOMAIN_DECOMPOSITION=METIS DES_CROSS_RANK_PAIRS=TWICE" \
              "np2_metis_dlb 2 DOMAIN_DECOMPOSITION=METIS DLB_DT=5.0E-4 DLB_IMBALANCE=1.05"; do
    set -- $spec
    name="${model}_$1" ranks=$2
    shift 2
    REPEATS=1 timed_run "${name}_short" "$ranks" "${common[@]}" "${es[@]}" "$@" "TSTOP=$short"
    REPEATS=1 timed_run "${name}_long" "$ranks" "${common[@]}" "${es[@]}" "$@" "TSTOP=$long"
  done
done
done

/usr/bin/python3 - "$work" "$root/bench/results" "$load" "$models" "$short" "$long" <<'PY'
import csv, json, os, re, sys, pathlib, platform
work, out, load = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), float(sys.argv[3])
models, short, long_ = sys.argv[4].split(","), float(sys.argv[5]), float(sys.argv[6])
times = {}
for line in (work / "times.txt").read_text().splitlines():  # one line per round: the fastest
    key, seconds = line.split()
    times[key] = min(float(seconds), times.get(key, float("inf")))
def imbalance(name):
    text = (work / name / "SIPPOLA.LOG").read_text() if (work / name / "SIPPOLA.LOG").exists() else ""
    found = re.findall(r"imbalance max/mean ([0-9.]+)", text)
    return float(found[-1]) if found else None
def last_row(name, file):
    path = work / name / file
    if not path.exists():
        return None
    rows = list(csv.DictReader(line for line in path.read_text().splitlines() if not line.startswith("#")))
    return rows
def fluid_seconds(name):
    rows = last_row(name, "SIPPOLA_timing.csv")
    return float(rows[-1]["wall_fluid_s"]) if rows else None
def imbalance_series(name):
    rows = last_row(name, "SIPPOLA_monitor.csv") or []
    return [(float(r["time"]), float(r["rank_imbalance"])) for r in rows if r.get("rank_imbalance")]
steps = round((long_ - short) / 1.0e-4)
result = {"case": "tutorials/sippola_column/mfix.dat IC_DES_NP(2,1)=35100", "load_average_at_start": load,
          "fluid_steps_timed": steps, "tstop_short_s": short, "tstop_long_s": long_, "machine": platform.machine(),
          "runs": []}
for model in models:
    base = None
    for name, ranks in (("serial", 1), ("np2_nodesj", 2), ("np2_metis", 2), ("np2_metis_replicated", 2),
                        ("np2_metis_twice", 2), ("np2_metis_dlb", 2)):
        key = f"{model}_{name}"
        step = (float(times[key + "_long"]) - float(times[key + "_short"])) / steps
        base = step if name == "serial" else base
        gas = [fluid_seconds(key + "_long"), fluid_seconds(key + "_short")]
        series = imbalance_series(key + "_long")
        result["runs"].append({"model": model, "name": name, "ranks": ranks, "fluid_step_s": step,
                               "speedup": base / step, "efficiency": base / step / ranks,
                               "gas_solve_step_s": (gas[0] - gas[1]) / steps if None not in gas else None,
                               "imbalance_end": imbalance(key + "_long") if ranks > 1 else None,
                               "imbalance_over_time": series if ranks > 1 else None})
(out / "sippola_mpi_scaling.json").write_text(json.dumps(result, indent=2) + "\n")
lines = ["# Reduced Sippola column, 1 -> 2 MPI ranks (bench/sippola_mpi_scaling/run.sh)", "",
         f"35 100 particles, 10 x 60 x 10 gas cells (solved in slabs of k, or replicated on every rank in "
         f"np2_metis_replicated), tribocharging on except for NONE; np2_metis_twice computes the cross-rank "
         f"pairs on both ranks (DES_CROSS_RANK_PAIRS = 'TWICE'; the others once, with a reverse message); "
         f"np2_metis_dlb re-partitions every 5e-4 s when max/mean particles exceeds 1.05. "
         f"Cost per fluid step (DT = 1e-4 s): wall-time difference of runs to {long_} s and {short} s (each the "
         f"fastest of {os.environ.get('ROUNDS', '3')} rounds, each round running every point once) over "
         f"{steps} fluid steps. Load average at the start: {load} on 2 cores.", "",
         "| model | run | ranks | s per fluid step | speed-up | efficiency | gas solve s per step (rank 0) | "
         "imbalance max/mean over time (start / middle / end) |",
         "|---|---|---|---|---|---|---|---|"]
for r in result["runs"]:
    series = r["imbalance_over_time"] or []
    imb = " / ".join(f"{series[i][1]:.2f}" for i in (0, len(series) // 2, -1)) if series else "-"
    gas = f'{r["gas_solve_step_s"]:.4f}' if r["gas_solve_step_s"] is not None else "-"
    lines.append(f'| {r["model"]} | {r["name"]} | {r["ranks"]} | {r["fluid_step_s"]:.3f} | {r["speedup"]:.2f} | '
                 f'{100 * r["efficiency"]:.0f} % | {gas} | {imb} |')
(out / "sippola_mpi_scaling.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
PY
