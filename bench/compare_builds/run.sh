#!/usr/bin/env bash
# Two builds of tribofix on the same case, in alternating rounds (old, new, old, new, ...), so a
# slow spell of the machine touches both alike: the reduced Sippola column (the tutorial with
# IC_DES_NP(2,1) = 35100, no electrostatics) to TSTOP = 6 ms, each round's wall time and rank
# 0's timing CSV (ms per fluid step in each stage). Writes bench/results/compare_builds.{json,md}
# with each build's fastest round (NAME=... for another results name).
#
#   bench/compare_builds/run.sh OLD_TRIBOFIX NEW_TRIBOFIX [RANKS=2] [OVERRIDES...]
#   (default overrides: DOMAIN_DECOMPOSITION=METIS; ROUNDS=3)
#
# Needs 2 idle cores for a meaningful number.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
old="$(realpath "$1")" new="$(realpath "$2")"
ranks="${3:-2}"
shift $(($# < 3 ? $# : 3))
overrides=("$@")
[ ${#overrides[@]} -eq 0 ] && overrides=("DOMAIN_DECOMPOSITION=METIS")
work="$(mktemp -d /tmp/tribofix_compare.XXXXXX)"
trap 'rm -rf "$work"' EXIT
load="$(cut -d' ' -f1 /proc/loadavg)"
deck="$root/tutorials/sippola_column/mfix.dat"
case_args=("IC_DES_NP(2,1)=35100" "RES_DT=1" "PART_SNAPSHOT_DT=1" "DES_ES_MODEL=NONE" "DES_TRIBOCHARGING=.F."
           "TSTOP=6.0E-3" "${overrides[@]}")
for ((round = 1; round <= ${ROUNDS:-3}; ++round)); do
  for which in old new; do
    exe=$old
    [ "$which" = new ] && exe=$new
    dir="$work/${which}_$round"
    mkdir -p "$dir"
    cp "$deck" "$dir/mfix.dat"
    start=$(date +%s.%N)
    if [ "$ranks" = 1 ]; then
      (cd "$dir" && "$exe" -f mfix.dat "${case_args[@]}" > output.txt 2>&1)
    else
      (cd "$dir" && mpirun --allow-run-as-root --oversubscribe -np "$ranks" "$exe" -f mfix.dat "${case_args[@]}" \
         > output.txt 2>&1)
    fi
    end=$(date +%s.%N)
    echo "$which $round $(echo "$end - $start" | bc)" | tee -a "$work/times.txt"
  done
done
/usr/bin/python3 - "$work" "$root/bench/results" "$load" "$ranks" "${overrides[*]}" "$old" "$new" "${NAME:-compare_builds}" <<'PY'
import csv, json, pathlib, sys
work, out, load, ranks, overrides, old, new = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5], sys.argv[6], sys.argv[7]
rows = [line.split() for line in (work / "times.txt").read_text().splitlines()]
result = {"case": "tutorials/sippola_column/mfix.dat IC_DES_NP(2,1)=35100 DES_ES_MODEL=NONE TSTOP=6e-3",
          "ranks": ranks, "overrides": overrides, "load_average_at_start": load, "builds": {}}
for which, exe in (("old", old), ("new", new)):
    mine = [(float(t), int(r)) for w, r, t in rows if w == which]
    wall, best = min(mine)
    timing = list(csv.DictReader(l for l in (work / f"{which}_{best}" / "SIPPOLA_timing.csv").read_text().splitlines()
                                 if not l.startswith("#")))[-1]
    steps = float(timing["fluid_steps"])
    stages = {k[5:-2]: 1e3 * float(v) / steps for k, v in timing.items() if k.startswith("wall_")}
    log = (work / f"{which}_{best}" / "SIPPOLA.LOG").read_text()
    summary = [l for l in log.splitlines() if "parallel DEM:" in l and "ghost copies" in l]
    result["builds"][which] = {"exe": exe, "wall_s": wall, "rounds_s": sorted(t for t, _ in mine),
                               "ms_per_fluid_step": stages, "summary": summary[-1] if summary else ""}
(out / (sys.argv[8] + ".json")).write_text(json.dumps(result, indent=2) + "\n")
o, n = result["builds"]["old"], result["builds"]["new"]
lines = ["# Two builds on the reduced Sippola column (bench/compare_builds/run.sh)", "",
         f"{ranks} rank(s), overrides `{overrides}`, no electrostatics, to 6 ms (60 fluid steps); old = `{old}`, "
         f"new = `{new}`; alternating rounds, each build's fastest round. Load average at the start: {load}.", "",
         f"Wall time: old {o['wall_s']:.2f} s (rounds {', '.join(f'{t:.2f}' for t in o['rounds_s'])}), "
         f"new {n['wall_s']:.2f} s (rounds {', '.join(f'{t:.2f}' for t in n['rounds_s'])}).", "",
         "| stage (rank 0, ms per fluid step) | old | new |", "|---|---|---|"]
for k in o["ms_per_fluid_step"]:
    lines.append(f"| {k} | {o['ms_per_fluid_step'][k]:.1f} | {n['ms_per_fluid_step'].get(k, float('nan')):.1f} |")
lines += ["", f"old: {o['summary']}", "", f"new: {n['summary']}"]
(out / (sys.argv[8] + ".md")).write_text("\n".join(lines) + "\n")
print("\n".join(lines))
PY
