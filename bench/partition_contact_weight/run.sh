#!/usr/bin/env bash
# PARTITION_CONTACT_WEIGHT (the METIS weight of a contact per particle's) on the settled
# 10^5-particle bed of bench/dem_mpi_scaling at 2 ranks: for each weight, the cost per substep
# (the wall-time difference of runs 10 ms and 2 ms long continuing from the settled bed, 1468
# substeps), the particles per rank and the contact evaluations per rank of the last substep
# (the log's summary line). ROUNDS (default 3) rounds of every weight, each point's fastest.
# Writes bench/results/partition_contact_weight.{json,md}.
#
#   bench/partition_contact_weight/run.sh [TRIBOFIX_EXE] [WEIGHTS]   (default: build/tribofix; 0,1,3,6)
#   SETTLED_BED=DIR reuses a settle (bench/dem_mpi_scaling/settled_bed.sh).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
exe="$(realpath "${1:-$root/build/tribofix}")"
weights="${2:-0,1,3,6}"
mpirun="${MPIRUN:-mpirun}"
work="$(mktemp -d /tmp/tribofix_contact_weight.XXXXXX)"
trap 'rm -rf "$work"' EXIT
load="$(cut -d' ' -f1 /proc/loadavg)"
deck="$root/bench/dem_mpi_scaling/mfix.dat"
source "$root/bench/timed_run.sh"
source "$root/bench/dem_mpi_scaling/settled_bed.sh"
settled_bed "$work/settled"

IFS=, read -r -a weight_list <<< "$weights"
for ((round = 1; round <= ${ROUNDS:-3}; ++round)); do
  for k in "${weight_list[@]}"; do
    for length in 2.0E-3 1.0E-2; do
      REPEATS=1 timed_run "k${k}_${round}_${length}" 2 DOMAIN_DECOMPOSITION=METIS "PARTITION_CONTACT_WEIGHT=$k" \
        RUN_TYPE=RESTART_1 "TSTOP=$(after_settling $length)" RES_DT=1
    done
  done
done

/usr/bin/python3 - "$work" "$root/bench/results" "$load" "$weights" "${ROUNDS:-3}" "$settle_time" <<'PY'
import json, re, sys, pathlib
work, out, load = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), float(sys.argv[3])
weights, rounds, settle = sys.argv[4].split(","), int(sys.argv[5]), float(sys.argv[6])
times = dict(line.split() for line in (work / "times.txt").read_text().splitlines())
settled_log = (work / "settled" / "BED.LOG").read_text()
m = re.search(r"DTSOLID = ([0-9.E+-]+)", settled_log)
dtsolid = float(m.group(1))
substeps = round((settle + 1.0e-2) / dtsolid + 0.5) - round((settle + 2.0e-3) / dtsolid + 0.5)
rows = []
for k in weights:
    ms = [1e3 * (float(times[f"k{k}_{r}_1.0E-2"]) - float(times[f"k{k}_{r}_2.0E-3"])) / substeps
          for r in range(1, rounds + 1)]
    log = (work / f"k{k}_1_1.0E-2" / "BED.LOG").read_text()[len(settled_log):]
    s = re.findall(r"particles per rank min (\d+) max (\d+) mean [0-9.]+, imbalance max/mean ([0-9.]+).*?"
                   r"contact evaluations on all ranks \(per rank (\d+)-(\d+)\)", log)[-1]
    rows.append({"contact_weight": float(k), "ms_per_substep": ms, "best_ms": min(ms),
                 "particles_min": int(s[0]), "particles_max": int(s[1]), "particle_imbalance": float(s[2]),
                 "evaluations_min": int(s[3]), "evaluations_max": int(s[4])})
result = {"case": f"bench/dem_mpi_scaling/mfix.dat settled to {settle} s, 2 ranks, DOMAIN_DECOMPOSITION = METIS",
          "load_average_at_start": load, "substeps": substeps, "rounds": rounds, "runs": rows}
(out / "partition_contact_weight.json").write_text(json.dumps(result, indent=2) + "\n")
lines = ["# PARTITION_CONTACT_WEIGHT on the settled bed (bench/partition_contact_weight/run.sh)", "",
         f"10^5-particle bed settled to t = {settle} s, continued at 2 ranks (METIS; the partition is made at the "
         f"restart from the positions' contacts), ms per substep over {substeps} substeps, each weight's rounds "
         f"({rounds}, every weight once per round). Load average at the start: {load} on 2 cores.", "",
         "| contact weight | ms per substep (rounds) | fastest | particles per rank | max/mean | contact evaluations per rank (last substep) | max/min |",
         "|---|---|---|---|---|---|---|"]
for r in rows:
    lines.append(f"| {r['contact_weight']:g} | {', '.join(f'{x:.2f}' for x in r['ms_per_substep'])} | {r['best_ms']:.2f} | "
                 f"{r['particles_min']}-{r['particles_max']} | {r['particle_imbalance']:.3f} | "
                 f"{r['evaluations_min']}-{r['evaluations_max']} | {r['evaluations_max'] / max(1, r['evaluations_min']):.3f} |")
(out / "partition_contact_weight.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
PY
