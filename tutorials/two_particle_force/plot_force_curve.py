"""Seed Fig. 1 from force_curve.csv: |F| vs surface separation, Coulomb, DIPOLE (solver), exact.

Usage: /usr/bin/python3 plot_force_curve.py force_curve.csv   (writes force_curve.png next to it)
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(path: Path) -> None:
    rows = list(csv.DictReader(path.open()))
    s = [float(r["separation_m"]) * 1e6 for r in rows]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for key, label, style in (("coulomb_N", "Coulomb", "-"), ("dipole_N", "Dipole (solver, seed eq. 8)", "-"),
                              ("exact_N", "exact two-sphere", "--")):
        f = [float(r[key]) for r in rows]
        ax.plot(s, [abs(v) for v in f], style, label=label)
        neg = [(x, abs(v)) for x, v in zip(s, f) if v < 0]
        if neg:
            ax.plot([x for x, _ in neg], [v for _, v in neg], ".", ms=3, color=ax.lines[-1].get_color())
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("surface-to-surface separation (um)")
    ax.set_ylabel("|F| (N); dots: attraction")
    ax.set_title("r = 200 / 50 um, q = 0.5 / 5 pC, k = 3")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path.with_suffix(".png"), dpi=120)
    # Where each model's force changes sign (attraction below), by linear interpolation.
    for key in ("dipole_N", "exact_N"):
        f = [float(r[key]) for r in rows]
        for k in range(1, len(f)):
            if f[k - 1] < 0.0 <= f[k]:
                root = s[k - 1] - f[k - 1] * (s[k] - s[k - 1]) / (f[k] - f[k - 1])
                print(f"{key}: sign change at {root:.2f} um surface separation")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
