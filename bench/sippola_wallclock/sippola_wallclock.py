#!/usr/bin/env python3
"""Wall-clock per simulated second of the Sippola column (issue 6 benchmark).

Runs tutorials/sippola_column/mfix.dat through the real `tribofix`, one process, for each
electrostatic model (NONE as the baseline, COULOMB, DIPOLE, DIPOLE_LR), for the reduced case
(35 100 particles) and the full case (140 400), each from t = 0 for a short window, in two charge
states: the tutorial's initially neutral particles (what a run costs while it charges) and
particles pre-charged to DES_CHARGE_INIT (what a run costs once charged: every pair then has a
force). Reports wall and CPU seconds per simulated second and writes
bench/results/sippola_wallclock.{json,md}. The rate is that of the window measured (the start of
a run: a loose cloud settling into the jet), not of a fluidized bed seconds later.

    bench/sippola_wallclock/run.sh [--quick] [--models M,M] [--cases reduced,full] [--no-write]
"""
import argparse
import json
import os
import platform
import resource
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TUTORIAL = os.path.join(ROOT, "tutorials", "sippola_column", "mfix.dat")

CASES = {
    # name: (overrides, simulated window in s)
    "reduced": (["IC_DES_NP(2,1)=35100"], 0.010),
    "full": ([], 0.003),
}
CHARGE_STATES = {
    "neutral start": [],
    "charged -1 pC": ["DES_CHARGE_INIT(1)=-1.0E-12"],
}


def run_once(exe, overrides, workdir):
    """Runs tribofix in workdir; returns (wall s, cpu s, log tail)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    proc = subprocess.run([exe, "-f", "mfix.dat"] + overrides, cwd=workdir, capture_output=True, text=True)
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode != 0:
        raise RuntimeError(f"tribofix {' '.join(overrides)} failed ({proc.returncode}):\n{proc.stderr[-2000:]}")
    return wall, cpu


def particle_count(workdir):
    with open(os.path.join(workdir, "SIPPOLA_monitor.csv")) as f:
        rows = [r.split(",") for r in f.read().splitlines() if r]
    col = rows[0].index("particles")
    return int(float(rows[-1][col]))


def load_average():
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "tribofix"))
    ap.add_argument("--models", default="NONE,COULOMB,DIPOLE,DIPOLE_LR")
    ap.add_argument("--cases", default="reduced,full")
    ap.add_argument("--states", default="neutral,charged", help="neutral (the tutorial's start), charged (-1 pC each)")
    ap.add_argument("--window-full", type=float, default=CASES["full"][1], help="simulated seconds of the full case")
    ap.add_argument("--window-reduced", type=float, default=CASES["reduced"][1], help="simulated seconds of the reduced case")
    ap.add_argument("--quick", action="store_true", help="a tenth of each window (a smoke run)")
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--output-dir", default=os.path.join(ROOT, "bench", "results"))
    args = ap.parse_args()

    rows = []
    for case in args.cases.split(","):
        overrides, _ = CASES[case]
        window = args.window_full if case == "full" else args.window_reduced
        if args.quick:
            window /= 10.0
        for state, charge in CHARGE_STATES.items():
            if state.split()[0] not in args.states.split(","):
                continue
            for model in args.models.split(","):
                work = tempfile.mkdtemp(prefix=f"sippola_{case}_{model}_")
                try:
                    shutil.copy(TUTORIAL, work)
                    ov = overrides + charge + [f"DES_ES_MODEL={model}", f"TSTOP={window}", f"RES_DT={window}",
                                               f"PART_SNAPSHOT_DT={window}", f"SPX_DT(1)={window}"]
                    load = load_average()
                    wall, cpu = run_once(args.exe, ov, work)
                    n = particle_count(work)
                finally:
                    shutil.rmtree(work, ignore_errors=True)
                row = {"case": case, "particles": n, "charge_state": state, "model": model,
                       "simulated_s": window, "wall_s": wall, "cpu_s": cpu,
                       "wall_per_simulated_s": wall / window, "cpu_per_simulated_s": cpu / window,
                       "load_at_start": load}
                rows.append(row)
                print(f"{case:8s} {state:18s} {model:10s} {n:7d} particles  {window * 1e3:5.1f} ms simulated  "
                      f"wall {wall:7.1f} s  cpu {cpu:7.1f} s  -> {wall / window / 3600:6.2f} h wall per simulated s"
                      f"  (load {load:.1f})", flush=True)
    # Each model against NONE of the same case and charge state.
    for r in rows:
        base = [b for b in rows if b["case"] == r["case"] and b["charge_state"] == r["charge_state"] and b["model"] == "NONE"]
        r["cpu_over_none"] = r["cpu_s"] / base[0]["cpu_s"] if base else None
    if args.no_write:
        return 0
    os.makedirs(args.output_dir, exist_ok=True)
    meta = {"command": "bench/sippola_wallclock/sippola_wallclock.py " + " ".join(sys.argv[1:]), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
            "machine": platform.node(), "cpus": os.cpu_count(), "processes": 1,
            "solver": os.path.realpath(args.exe)}
    with open(os.path.join(args.output_dir, "sippola_wallclock.json"), "w") as f:
        json.dump({"meta": meta, "rows": rows}, f, indent=1)
    with open(os.path.join(args.output_dir, "sippola_wallclock.md"), "w") as f:
        f.write("# Sippola column: wall-clock per simulated second (bench/sippola_wallclock)\n\n")
        f.write(f"`{meta['command']}` on {meta['date']}, one process ({meta['cpus']} cores on the machine, "
                "load average at each start in the table: the machine may be shared). Each run starts at t = 0 "
                "from tutorials/sippola_column/mfix.dat (the loose initial cloud settling into the jet) and "
                "runs the window given; hours per simulated second = wall / window. `mpirun -np 2`: not yet "
                "(MPI decomposition, issue 7).\n\n")
        f.write("| case | particles | charge | model | window (ms) | wall (s) | CPU (s) | wall h / simulated s | CPU x NONE | load |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            ratio = f"{r['cpu_over_none']:.2f}" if r["cpu_over_none"] else "-"
            f.write(f"| {r['case']} | {r['particles']} | {r['charge_state']} | {r['model']} | {r['simulated_s'] * 1e3:.1f} | "
                    f"{r['wall_s']:.1f} | {r['cpu_s']:.1f} | {r['wall_per_simulated_s'] / 3600:.2f} | {ratio} | {r['load_at_start']:.1f} |\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
