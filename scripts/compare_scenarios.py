#!/usr/bin/python3
"""Plots of a `tribofix batch` folder: one PNG per monitor column, one line per scenario vs time.

    /usr/bin/python3 scripts/compare_scenarios.py BATCH_DIR [--out DIR] [--columns a,b,...]

Reads BATCH_DIR/comparison/summary.csv (written by `tribofix batch`: one row per scenario, with
the path of its RUN_NAME_monitor.csv relative to BATCH_DIR) and writes BATCH_DIR/comparison/
<column>.png (or into --out). `tribofix batch` runs this after its scenarios; run it by hand to
redraw, e.g. while a batch is still running. Needs matplotlib (Debian: python3-matplotlib,
installed by scripts/setup.sh). Exit code 0 when every plot was written, 1 on bad input, 2 when
matplotlib is missing.
"""

import argparse
import csv
import math
import os
import re
import sys


def read_monitor(path):
    """time list and {column: [value or None]} of a monitor CSV (numeric columns only)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return [], {}
    header, body = rows[0], [r for r in rows[1:] if r]
    times, columns, numeric = [], {name: [] for name in header[1:]}, {name: True for name in header[1:]}
    for row in body:
        try:
            t = float(row[0])
        except (ValueError, IndexError):
            continue
        times.append(t)
        for k, name in enumerate(header[1:], start=1):
            cell = row[k] if k < len(row) else ""
            if cell == "":
                columns[name].append(None)
                continue
            try:
                columns[name].append(float(cell))
            except ValueError:
                numeric[name] = False
                columns[name].append(None)
    return times, {n: v for n, v in columns.items() if numeric[n]}


def file_name(column):
    return re.sub(r"[^A-Za-z0-9._=+-]+", "_", column) + ".png"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("batch_dir", help="the folder of a tribofix batch (its --out)")
    parser.add_argument("--out", help="where the PNGs go (default BATCH_DIR/comparison)")
    parser.add_argument("--columns", help="comma-separated monitor columns to plot (default: all)")
    args = parser.parse_args(argv)

    summary = os.path.join(args.batch_dir, "comparison", "summary.csv")
    if not os.path.isfile(summary):
        print(f"compare_scenarios: {summary} not found: is {args.batch_dir} a tribofix batch folder "
              "(run `tribofix batch` first)?", file=sys.stderr)
        return 1
    with open(summary, newline="") as f:
        scenarios = list(csv.DictReader(f))

    series = []  # (label, status, times, columns)
    for s in scenarios:
        monitor = s.get("monitor", "")
        if not monitor:
            continue
        path = os.path.join(args.batch_dir, monitor)
        if not os.path.isfile(path):
            print(f"compare_scenarios: warning: {path} not found; {s['scenario']} left out", file=sys.stderr)
            continue
        times, columns = read_monitor(path)
        if times:
            series.append((s["scenario"], s.get("status", ""), times, columns))
    if not series:
        print("compare_scenarios: no scenario has monitor rows yet; nothing to plot", file=sys.stderr)
        return 1

    wanted = []
    for _, _, _, columns in series:
        for name in columns:
            if name not in wanted:
                wanted.append(name)
    if args.columns:
        asked = [c.strip() for c in args.columns.split(",") if c.strip()]
        unknown = [c for c in asked if c not in wanted]
        if unknown:
            print(f"compare_scenarios: no monitor column {', '.join(unknown)}; columns: {', '.join(wanted)}",
                  file=sys.stderr)
            return 1
        wanted = asked

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"compare_scenarios: matplotlib is missing ({e}); install python3-matplotlib "
              "(scripts/setup.sh)", file=sys.stderr)
        return 2

    out_dir = args.out or os.path.join(args.batch_dir, "comparison")
    os.makedirs(out_dir, exist_ok=True)
    written = 0
    for column in wanted:
        fig, ax = plt.subplots(figsize=(7.0, 4.5))
        lines = 0
        for label, status, times, columns in series:
            values = columns.get(column)
            if values is None:
                continue
            pts = [(t, v) for t, v in zip(times, values) if v is not None and math.isfinite(v)]
            if not pts:
                continue
            note = "" if status in ("finished", "") else f" ({status})"
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="." if len(pts) < 30 else None,
                    label=label + note)
            lines += 1
        if lines == 0:
            plt.close(fig)
            continue
        ax.set_xlabel("time [s]")
        ax.set_ylabel(column)
        ax.set_title(column)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
        fig.tight_layout()
        target = os.path.join(out_dir, file_name(column))
        temporary = target + ".tmp.png"
        fig.savefig(temporary, dpi=100)
        os.replace(temporary, target)  # a reader never sees a half-written PNG
        plt.close(fig)
        written += 1
    print(f"compare_scenarios: {written} plots in {out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
