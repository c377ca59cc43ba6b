#!/usr/bin/env bash
# Strong scaling of the parallel DEM through the executable: the 10^5-particle bed of mfix.dat
# (here), settled first (settled_bed.sh: to 0.06 s at 2 ranks, or SETTLED_BED=DIR), then
# continued from its restart serially, at 2 ranks on NODESJ slabs and on METIS, timed; writes
# bench/results/dem_mpi_scaling.{json,md} with the cost per substep, speed-ups, efficiencies,
# whole-run times and the particles-per-rank imbalance (max/mean) logged at every restart write.
#
#   bench/dem_mpi_scaling/run.sh [TRIBOFIX_EXE]   (default: build/tribofix of this tree)
#
# Needs 2 free cores for a meaningful number: the load average at the start is recorded.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
exe="$(realpath "${1:-$root/build/tribofix}")"
mpirun="${MPIRUN:-mpirun}"
work="$(mktemp -d /tmp/tribofix_dem_mpi_scaling.XXXXXX)"
trap 'rm -rf "$work"' EXIT
load="$(cut -d' ' -f1 /proc/loadavg)"

deck="$here/mfix.dat"
source "$root/bench/timed_run.sh"
source "$here/settled_bed.sh"
settled_bed "$work/settled"
short=$(after_settling 2.0E-3) long=$(after_settling 1.0E-2)

# Per layout, each continuing from the settled bed (RUN_TYPE = 'RESTART_1'; each rank count
# reads the 2-rank restart): two runs without restarts, 2 ms and 10 ms long (their difference is
# the cost of the substeps alone, without start-up and output), then one 2 ms long with a restart
# every 0.5 ms (the imbalance is logged at each restart write).
# np2_metis_twice: DES_CROSS_RANK_PAIRS = 'TWICE' (cross-rank pairs on both ranks, no reverse
# message), against the default 'ONCE'.
# Rounds: each runs every point once, and a point keeps its fastest round (ROUNDS, default 3).
# The machine's speed drifts by tens of per cent over minutes; repeats of one point in a row
# would let a slow spell fall on some points only.
for ((round = 1; round <= ${ROUNDS:-3}; ++round)); do
for spec in "serial 0" "np2_nodesj 2 NODESJ=2" "np2_metis 2 DOMAIN_DECOMPOSITION=METIS" \
            "np2_metis_twice 2 DOMAIN_DECOMPOSITION=METIS DES_CROSS_RANK_PAIRS=TWICE"; do
  set -- $spec
  name=$1 ranks=$2
  shift 2
  REPEATS=1 timed_run "${name}_short" "$ranks" "$@" RUN_TYPE=RESTART_1 "TSTOP=$short" RES_DT=1
  REPEATS=1 timed_run "${name}_long" "$ranks" "$@" RUN_TYPE=RESTART_1 "TSTOP=$long" RES_DT=1
  REPEATS=1 timed_run "$name" "$ranks" "$@" RUN_TYPE=RESTART_1 "TSTOP=$short"
done
done

/usr/bin/python3 - "$work" "$root/bench/results" "$load" "$settle_time" <<'PY'
import json, os, re, sys, pathlib, platform
work, out, load = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), float(sys.argv[3])
settle = float(sys.argv[4])
times = {}
for line in (work / "times.txt").read_text().splitlines():  # one line per round: the fastest
    key, seconds = line.split()
    times[key] = min(float(seconds), times.get(key, float("inf")))
settled_log = (work / "settled" / "BED.LOG").read_text()
def own_log(name):  # the run's own lines: its log continues the copied log of the settle
    text = (work / name / "BED.LOG").read_text()
    return text[len(settled_log):] if text.startswith(settled_log) else text
def particles(name):
    m = re.findall(r"DEM: (\d+) particles, DTSOLID = ([0-9.E+-]+)", own_log(name))[-1]
    return int(m[0]), float(m[1])
def imbalance(name):
    rows = re.findall(r"particles per rank min (\d+) max (\d+) mean ([0-9.]+), imbalance max/mean ([0-9.]+)",
                      own_log(name))
    return [{"min": int(a), "max": int(b), "mean": float(c), "imbalance": float(d)} for a, b, c, d in rows]
n, dtsolid = particles("serial")
monitor = (work / "settled" / "BED_monitor.csv").read_text().splitlines()
header, last = monitor[0].split(","), monitor[-1].split(",")
contacts = int(float(last[header.index("contacts")]))
kinetic = float(last[header.index("kinetic_energy")])
substeps = lambda tstop: round((settle + tstop) / dtsolid + 0.5)
steps = substeps(1.0e-2) - substeps(2.0e-3)
per_substep = {name: (float(times[name + "_long"]) - float(times[name + "_short"])) / steps
               for name in ("serial", "np2_nodesj", "np2_metis", "np2_metis_twice")}
serial, serial_step = float(times["serial"]), per_substep["serial"]
result = {"case": "bench/dem_mpi_scaling/mfix.dat", "particles": n, "dtsolid_s": dtsolid,
          "settled_to_s": settle, "contacts_when_settled": contacts, "kinetic_energy_when_settled_j": kinetic,
          "load_average_at_start": load, "machine": platform.machine(), "runs": []}
for name, ranks in (("serial", 1), ("np2_nodesj", 2), ("np2_metis", 2), ("np2_metis_twice", 2)):
    t, step = float(times[name]), per_substep[name]
    result["runs"].append({"name": name, "ranks": ranks, "wall_s": t, "speedup_whole_run": serial / t,
                           "substep_ms": 1e3 * step, "speedup_substeps": serial_step / step,
                           "efficiency_substeps": serial_step / step / ranks,
                           "imbalance_at_restart_writes": imbalance(name) if ranks > 1 else []})
(out / "dem_mpi_scaling.json").write_text(json.dumps(result, indent=2) + "\n")
lines = ["# Parallel DEM strong scaling (bench/dem_mpi_scaling/run.sh)", "",
         f"{n} particles, DTSOLID = {dtsolid:.4E} s, settled first to t = {settle} s at 2 ranks ({contacts} contacts, "
         f"{contacts / n:.2f} per particle; kinetic energy {kinetic:.1E} J); every run continues from that restart. "
         f"Substep cost: the wall-time difference of runs 10 ms and 2 ms long without restarts, over the {steps} "
         f"substeps between. Whole run: 2 ms with a restart every 0.5 ms (start-up, restart read and writes "
         f"included). Each time is the fastest of "
         f"{os.environ.get('ROUNDS', '3')} rounds, each round running every point once. Load average at the start: {load} on 2 cores "
         "(shared machine: MPI waits for a descheduled peer).", "",
         "| run | ranks | ms per substep | speed-up (substeps) | efficiency | whole run s | speed-up (whole run) | imbalance max/mean at the restart writes |",
         "|---|---|---|---|---|---|---|---|"]
for r in result["runs"]:
    imb = ", ".join(f'{x["imbalance"]:.2f}' for x in r["imbalance_at_restart_writes"]) or "-"
    lines.append(f'| {r["name"]} | {r["ranks"]} | {r["substep_ms"]:.2f} | {r["speedup_substeps"]:.2f} | '
                 f'{100 * r["efficiency_substeps"]:.0f} % | {r["wall_s"]:.1f} | {r["speedup_whole_run"]:.2f} | {imb} |')
(out / "dem_mpi_scaling.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
PY
