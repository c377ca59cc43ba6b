#!/usr/bin/env bash
# DES_CROSS_RANK_PAIRS = 'ONCE' against 'TWICE' at 2 ranks (METIS) on the 10^5-particle bed of
# bench/dem_mpi_scaling: PAIRS rounds (default 4), each timing ONCE then TWICE, so that a slow
# spell of the shared machine hits both alike. The cost per substep is the wall-time difference
# of runs to 10 ms and to 2 ms (1468 substeps). Writes bench/results/cross_rank_pairs.{json,md}
# with every round's figures and their ranges.
#
#   bench/cross_rank_pairs/run.sh [TRIBOFIX_EXE]   (default: build/tribofix of this tree)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
exe="$(realpath "${1:-$root/build/tribofix}")"
mpirun="${MPIRUN:-mpirun}"
work="$(mktemp -d /tmp/tribofix_cross_rank_pairs.XXXXXX)"
trap 'rm -rf "$work"' EXIT
load="$(cut -d' ' -f1 /proc/loadavg)"
deck="$root/bench/dem_mpi_scaling/mfix.dat"
source "$root/bench/timed_run.sh"
source "$root/bench/dem_mpi_scaling/settled_bed.sh"
settled_bed "$work/settled"

rounds="${PAIRS:-4}"
for ((round = 1; round <= rounds; ++round)); do
  for mode in ONCE TWICE; do
    for length in 2.0E-3 1.0E-2; do
      REPEATS=1 timed_run "${mode}_${round}_${length}" 2 DOMAIN_DECOMPOSITION=METIS \
        "DES_CROSS_RANK_PAIRS=$mode" RUN_TYPE=RESTART_1 "TSTOP=$(after_settling $length)" RES_DT=1
    done
  done
done

/usr/bin/python3 - "$work" "$root/bench/results" "$load" "$rounds" "$settle_time" <<'PY'
import json, re, sys, pathlib
work, out, load, rounds = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
settle = float(sys.argv[5])
times = dict(line.split() for line in (work / "times.txt").read_text().splitlines())
m = re.search(r"DTSOLID = ([0-9.E+-]+)", (work / "ONCE_1_2.0E-3" / "BED.LOG").read_text())
dtsolid = float(m.group(1))
substeps = round((settle + 1.0e-2) / dtsolid + 0.5) - round((settle + 2.0e-3) / dtsolid + 0.5)
ms = {mode: [1e3 * (float(times[f"{mode}_{r}_1.0E-2"]) - float(times[f"{mode}_{r}_2.0E-3"])) / substeps
             for r in range(1, rounds + 1)] for mode in ("ONCE", "TWICE")}
result = {"case": f"bench/dem_mpi_scaling/mfix.dat settled to {settle} s, 2 ranks, DOMAIN_DECOMPOSITION = METIS",
          "load_average_at_start": load, "substeps": substeps, "ms_per_substep": ms}
(out / "cross_rank_pairs.json").write_text(json.dumps(result, indent=2) + "\n")
lines = ["# DES_CROSS_RANK_PAIRS, ONCE against TWICE (bench/cross_rank_pairs/run.sh)", "",
         f"10^5-particle bed settled to t = {settle} s, continued at 2 ranks (METIS), ms per substep over {substeps} substeps, {rounds} rounds each "
         f"timing ONCE then TWICE. Load average at the start: {load} on 2 cores.", "",
         "| round | ONCE | TWICE | ONCE / TWICE |", "|---|---|---|---|"]
for r in range(rounds):
    lines.append(f"| {r + 1} | {ms['ONCE'][r]:.3f} | {ms['TWICE'][r]:.3f} | {ms['ONCE'][r] / ms['TWICE'][r]:.2f} |")
lines.append(f"| range | {min(ms['ONCE']):.3f}-{max(ms['ONCE']):.3f} | {min(ms['TWICE']):.3f}-{max(ms['TWICE']):.3f} | |")
(out / "cross_rank_pairs.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
PY
