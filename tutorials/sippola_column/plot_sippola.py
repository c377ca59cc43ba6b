#!/usr/bin/python3
"""The Sippola column's comparison figures from a `tribofix batch` folder (seed Figs. 3-4).

    /usr/bin/python3 plot_sippola.py BATCH_DIR            (e.g. batch/ next to mfix.dat)

Reads each scenario folder's SIPPOLA_monitor.csv, SIPPOLA_gas_monitor.csv and particle snapshots
(SIPPOLA_particles_NNNNNN.h5) and writes into BATCH_DIR/comparison/:
  charge_vs_time.png     mean particle charge vs time per model            (seed Fig. 3b)
  fes_over_weight.png    mean |F_es|/(m g) vs time per model               (seed Fig. 4a)
  short_vs_long.png      mean |F_SR| and |F_LR| vs time for DIPOLE_LR      (seed Fig. 4b)
  snapshots.png          the last snapshot of each model, front view, coloured by charge (Fig. 3a)
  wall_layer.png         fraction of particles within one diameter of a side wall, and of those
                         the fraction there for more than 50 ms (consecutive snapshots)
  pressure_drop.png      bed pressure drop (end faces) vs time
and prints sippola_summary.csv (the numbers the tutorial README quotes) and claims.md (the seed's
claims (a)-(d) against these runs: charging half-time and plateau, F_es/W, long- vs short-range
force, wall layers and the centre's share). Needs Debian's
python3-matplotlib, python3-numpy and python3-h5py (scripts/setup.sh installs them).
"""
import csv
import glob
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

WIDTH = 0.010      # column cross-section, m (mfix.dat)
DIAMETER = 276e-6  # m
HOLD = 0.050       # s: "held at the wall" threshold (issue 6)
SHORT_HOLD = 0.010  # s: the same for runs shorter than HOLD


def monitor(path):
    if not os.path.exists(path):
        return {}
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    header, body = rows[0], rows[1:]
    data = {name: [] for name in header}
    for r in body:
        for k, name in enumerate(header):
            try:
                data[name].append(float(r[k]) if k < len(r) and r[k] != "" else np.nan)
            except ValueError:
                data[name].append(np.nan)
    return {k: np.array(v) for k, v in data.items()}


def snapshots(folder):
    out = []
    for path in sorted(glob.glob(os.path.join(folder, "SIPPOLA_particles_*.h5"))):
        with h5py.File(path, "r") as f:
            t = float(f.attrs["time"]) if "time" in f.attrs else np.nan
            out.append((t, f["id"][:], f["position"][:], f["charge"][:] if "charge" in f else None))
    return out


def wall_layer(snaps, hold=HOLD):
    """time, fraction near a side wall, fraction of those held > hold (near the wall in every
    snapshot of the last `hold` seconds)."""
    times, near_fraction, held_fraction = [], [], []
    history = []  # (time, set of ids near a wall)
    for t, ids, x, _ in snaps:
        d = np.minimum.reduce([x[:, 0], WIDTH - x[:, 0], x[:, 2], WIDTH - x[:, 2]])
        near = set(ids[d < DIAMETER].tolist())
        history.append((t, near))
        held = set(near)
        for t_old, old in history:
            if t - t_old <= hold + 1e-9:
                held &= old
        enough = history[0][0] <= t - hold + 1e-9
        times.append(t)
        near_fraction.append(len(near) / max(1, len(ids)))
        held_fraction.append(len(held) / max(1, len(near)) if enough and near else np.nan)
    return np.array(times), np.array(near_fraction), np.array(held_fraction)


def charge_metrics(m):
    """Final mean charge (last-quarter mean), the time the mean charge first reached half of it,
    and the plateau indicator: the charging rate of the last quarter over the run's mean rate
    (1 = still charging at the average pace, 0 = flat)."""
    t, q = m["time"], np.abs(m["charge_mean"])
    ok = np.isfinite(q)
    t, q = t[ok], q[ok]
    if len(t) < 4 or t[-1] <= 0:
        return np.nan, np.nan, np.nan
    tail = t >= 0.75 * t[-1]
    q_end = np.mean(q[tail])
    t_half = t[np.argmax(q >= 0.5 * q_end)] if q_end > 0 else np.nan
    t0 = t[tail][0]
    late_rate = (q[-1] - q[tail][0]) / max(t[-1] - t0, 1e-30)
    mean_rate = q[-1] / t[-1]
    return q_end, t_half, late_rate / mean_rate if mean_rate > 0 else np.nan


def layers_of(snap):
    """Of the particles of a snapshot: the fractions within 0-1, 1-2 and 2-3 diameters of the
    nearest side wall, and the fraction in the central square of half the width (a quarter of
    the cross-section: 0.25 when the particles are spread evenly over it)."""
    _, _, x, _ = snap
    d = np.minimum.reduce([x[:, 0], WIDTH - x[:, 0], x[:, 2], WIDTH - x[:, 2]])
    n = max(1, len(d))
    bands = [np.count_nonzero((d >= k * DIAMETER) & (d < (k + 1) * DIAMETER)) / n for k in range(3)]
    centre = np.count_nonzero((np.abs(x[:, 0] - WIDTH / 2) < WIDTH / 4) & (np.abs(x[:, 2] - WIDTH / 2) < WIDTH / 4)) / n
    return bands, centre


def write_claims(out, names, mons, snaps):
    """claims.md: the seed's claims (a)-(d) with the numbers of these runs, one row per model."""
    rows = []
    for name, m, s in zip(names, mons, snaps):
        if "time" not in m or len(m["time"]) < 4:
            continue
        q_end, t_half, plateau = charge_metrics(m)
        tail = m["time"] >= 0.75 * m["time"][-1]
        fw = np.nanmean(m["fes_over_weight_mean"][tail])
        sr = np.nanmean(m["fes_sr_mean"][tail])
        lr = np.nanmean(m["fes_lr_mean"][tail]) if "fes_lr_mean" in m else np.nan
        bands, centre = layers_of(s[-1]) if s else ([np.nan] * 3, np.nan)
        bands0, centre0 = layers_of(s[0]) if s else ([np.nan] * 3, np.nan)
        rows.append((name, m["time"][-1], q_end * 1e12, t_half, plateau, fw, lr / sr if sr > 0 and lr > 0 else np.nan,
                     bands, bands0, centre, centre0))
    with open(os.path.join(out, "claims.md"), "w") as f:
        f.write("| model | end (s) | (a) |mean charge|, last quarter (pC) | (a) time to half of it (s) | "
                "(a) late/mean charging rate | (b) mean F_es/W, last quarter | (c) mean F_LR / F_SR | "
                "(d) within 0-1 / 1-2 / 2-3 d of a side wall, last snapshot (first) | (d) in the central quarter, last (first) |\n")
        f.write("|---|---|---|---|---|---|---|---|---|\n")
        for name, t_end, q, th, pl, fw, ratio, b, b0, c, c0 in rows:
            f.write(f"| {name} | {t_end:.3f} | {q:.3g} | {th:.3g} | {pl:.2f} | {fw:.3g} | "
                    f"{'-' if not np.isfinite(ratio) else f'{ratio:.3g}'} | "
                    f"{b[0]:.3f} / {b[1]:.3f} / {b[2]:.3f} ({b0[0]:.3f} / {b0[1]:.3f} / {b0[2]:.3f}) | {c:.3f} ({c0:.3f}) |\n")
    with open(os.path.join(out, "claims.md")) as f:
        print(f.read(), end="")


def main(batch):
    scenarios = sorted(d for d in glob.glob(os.path.join(batch, "DES_ES_MODEL=*")) if os.path.isdir(d))
    if not scenarios:
        sys.exit(f"plot_sippola.py: no DES_ES_MODEL=* folders in {batch}")
    out = os.path.join(batch, "comparison")
    os.makedirs(out, exist_ok=True)
    names = [os.path.basename(s).split("=", 1)[1] for s in scenarios]
    mons = [monitor(os.path.join(s, "SIPPOLA_monitor.csv")) for s in scenarios]
    gas = [monitor(os.path.join(s, "SIPPOLA_gas_monitor.csv")) for s in scenarios]
    snaps = [snapshots(s) for s in scenarios]
    summary = []

    def lines(key, ylabel, file, scale=1.0):
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for name, m in zip(names, mons):
            if key in m:
                ax.plot(m["time"], m[key] * scale, label=name)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(ylabel)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, file), dpi=120)
        plt.close(fig)

    lines("charge_mean", "mean particle charge (pC)", "charge_vs_time.png", 1e12)
    lines("fes_over_weight_mean", "mean |F_es| / (m g)", "fes_over_weight.png")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for name, m in zip(names, mons):
        if name == "DIPOLE_LR" and "fes_sr_mean" in m:
            ax.fill_between(m["time"], 0, m["fes_sr_mean"], alpha=0.5, label="short range |F_SR|")
            ax.fill_between(m["time"], 0, m["fes_lr_mean"], alpha=0.5, label="long range |F_LR|")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("mean force (N)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "short_vs_long.png"), dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 6.4), sharey=True)
    axes = np.atleast_1d(axes)
    qmax = max((np.nanmax(np.abs(s[-1][3])) for s in snaps if s and s[-1][3] is not None), default=1.0) or 1.0
    for ax, name, s in zip(axes, names, snaps):
        if s:
            t, _, x, q = s[-1]
            sc = ax.scatter(x[:, 0] * 1e3, x[:, 1] * 1e3, c=(q if q is not None else np.zeros(len(x))) * 1e12, s=1,
                            cmap="coolwarm", vmin=-qmax * 1e12, vmax=qmax * 1e12)
            ax.set_title(f"{name}, t = {t:.3f} s")
        ax.set_xlabel("x (mm)")
        ax.set_aspect("equal")
    axes[0].set_ylabel("y (mm)")
    fig.colorbar(sc, ax=axes.tolist(), label="charge (pC)")
    fig.savefig(os.path.join(out, "snapshots.png"), dpi=120)
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
    layers = {}
    for k, (name, s) in enumerate(zip(names, snaps)):
        t, near, held = wall_layer(s)
        _, _, held_short = wall_layer(s, SHORT_HOLD)
        layers[name] = (near, held, held_short)
        colour = f"C{k}"
        a1.plot(t, near, label=name, color=colour)
        a2.plot(t, held, label=f"{name}, > {HOLD * 1e3:.0f} ms", color=colour)
        a2.plot(t, held_short, "--", label=f"{name}, > {SHORT_HOLD * 1e3:.0f} ms", color=colour)
    a1.set_ylabel("within 1 d of a side wall")
    a2.set_ylabel("of those, held at the wall")
    a2.legend(fontsize="small")
    a2.set_xlabel("time (s)")
    a1.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "wall_layer.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for name, g in zip(names, gas):
        if "pressure_drop_faces_pa" in g:
            ax.plot(g["time"], g["pressure_drop_faces_pa"], label=name)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("bed pressure drop (Pa)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pressure_drop.png"), dpi=120)
    plt.close(fig)

    # The numbers of the README's table: the last quarter of each run (plateau values).
    with open(os.path.join(out, "sippola_summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["model", "end_time_s", "charge_mean_pC", "fes_over_weight", "fes_sr_mean_N", "fes_lr_mean_N",
                    "wall_fraction", "wall_held_fraction", "pressure_drop_pa", "wall_held_10ms_fraction",
                    "max_overlap_over_diameter"])
        for name, m, g in zip(names, mons, gas):
            if "time" not in m or len(m["time"]) == 0:
                continue
            tail = m["time"] >= 0.75 * m["time"][-1]
            gtail = g["time"] >= 0.75 * g["time"][-1] if "time" in g else None
            near, held, held_short = layers.get(name, (np.array([np.nan]),) * 3)
            row = [name, m["time"][-1], np.nanmean(m["charge_mean"][tail]) * 1e12, np.nanmean(m["fes_over_weight_mean"][tail]),
                   np.nanmean(m["fes_sr_mean"][tail]), np.nanmean(m["fes_lr_mean"][tail]) if "fes_lr_mean" in m else np.nan,
                   near[-1] if len(near) else np.nan, held[-1] if len(held) else np.nan,
                   np.nanmean(g["pressure_drop_faces_pa"][gtail]) if gtail is not None else np.nan,
                   held_short[-1] if len(held_short) else np.nan,
                   np.nanmax(m["max_overlap_over_diameter"]) if "max_overlap_over_diameter" in m else np.nan]
            w.writerow([row[0]] + [f"{v:.4g}" for v in row[1:]])
            summary.append(row)
    for row in summary:
        print(", ".join([row[0]] + [f"{v:.4g}" for v in row[1:]]))
    write_claims(out, names, mons, snaps)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "batch")
