#!/usr/bin/env python3
"""Figures of a `cbfnav montecarlo` campaign.

Usage: plot_campaign.py OUT_DIR   (reads OUT_DIR/runs.csv, writes OUT_DIR/figures/*.png:
landing_error_histogram.png, success_vs_wind.png, success_vs_mass.png, worst_runs.png; the
last draws the trajectories in OUT_DIR/worst_runs/run_<index>.csv when they are there).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

BINS = 6


def load(out_dir):
    with open(os.path.join(out_dir, "runs.csv"), newline="") as f:
        return list(csv.DictReader(f))


def number(row, key):
    try:
        return float(row[key])
    except ValueError:
        return float("nan")


def success_by_bin(ax, x, success, label):
    """Success rate per equal-width bin of x, with each bin's run count printed on it."""
    if len(x) == 0:
        return
    lo, hi = float(np.min(x)), float(np.max(x))
    edges = np.linspace(lo, hi if hi > lo else lo + 1e-9, BINS + 1)
    which = np.clip(np.digitize(x, edges) - 1, 0, BINS - 1)
    centres, rates, counts = [], [], []
    for b in range(BINS):
        mask = which == b
        if mask.any():
            centres.append(0.5 * (edges[b] + edges[b + 1]))
            rates.append(100.0 * success[mask].mean())
            counts.append(int(mask.sum()))
    ax.bar(centres, rates, width=0.9 * (edges[1] - edges[0]), color="tab:blue")
    for c, r, n in zip(centres, rates, counts):
        ax.text(c, r + 1, f"n={n}", ha="center", fontsize=8)
    ax.axhline(90, color="tab:red", linestyle="--", linewidth=1, label="90 %")
    ax.set_xlabel(label)
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(0, 110)
    ax.legend(loc="lower left")


def badness(r):
    """The worst runs first: failures, then the largest landing error, then the lower index
    (the order of sim::WorstRuns, which picks the runs `cbfnav montecarlo` re-flies)."""
    return (r["success"] == "1", -number(r, "landing_error_m"), int(r["index"]))


def load_trajectory(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {key: np.array([number(r, key) for r in rows])
            for key in ("t_s", "x_T_true_m", "y_T_true_m", "z_T_true_m", "h_d_true")}


def worst_runs_figure(out_dir, rows, fig_dir):
    """The worst runs' true trajectories in the target frame T (re-flown by `cbfnav montecarlo`
    into OUT_DIR/worst_runs/run_<index>.csv) above a table of their inputs and outcomes."""
    worst = sorted(rows, key=badness)[:10]
    flown = [(r, os.path.join(out_dir, "worst_runs", f"run_{r['index']}.csv")) for r in worst]
    flown = [(r, load_trajectory(p)) for r, p in flown if os.path.exists(p)]
    columns = ["index", "outcome", "cause", "landing_error_m", "wind_speed_mps", "mass_scale",
               "min_h_v_ascending", "min_h_d_landing"]
    cells = [[r["index"], r["outcome"], r["cause"] or "-"] +
             [f"{number(r, c):.4f}" for c in columns[3:]] for r in worst]
    fig = plt.figure(figsize=(15, 4.5 + 0.22 * len(cells)))
    grid = fig.add_gridspec(2, 3, height_ratios=[3.2, 0.16 * len(cells) + 0.3], hspace=0.3)
    top, side, height = (fig.add_subplot(grid[0, k]) for k in range(3))
    for r, t in flown:
        label = f"run {r['index']}: {r['cause'] or 'ok'}"
        if r["outcome"] in ("landed", "landed_off_target"):
            label += f", {100 * number(r, 'landing_error_m'):.1f} cm"
        line, = top.plot(t["x_T_true_m"], t["y_T_true_m"], linewidth=1, label=label)
        top.plot(t["x_T_true_m"][-1:], t["y_T_true_m"][-1:], "x", color=line.get_color())
        side.plot(t["x_T_true_m"], -t["z_T_true_m"], linewidth=1, color=line.get_color())
        height.plot(t["t_s"], -t["z_T_true_m"], linewidth=1, color=line.get_color())
    for ax in (top, side):
        ax.plot([0], [0], "k+", markersize=12)
    top.set(xlabel="x_T (m)", ylabel="y_T (m)", title="track in the target frame T (x: end)")
    top.axis("equal")
    side.set(xlabel="x_T (m)", ylabel="height above T, -z_T (m)", title="side view")
    height.set(xlabel="t (s)", ylabel="height above T, -z_T (m)", title="height")
    if flown:
        top.legend(fontsize=7)
    else:
        top.text(0.5, 0.5, "no trajectories: run `cbfnav montecarlo` (or merge --config)",
                 ha="center", transform=top.transAxes, fontsize=8)
    table_ax = fig.add_subplot(grid[1, :])
    table_ax.axis("off")
    if cells:
        table = table_ax.table(cellText=cells, colLabels=columns, loc="center")
        table.auto_set_font_size(False)
        table.set_fontsize(8)
    fig.suptitle(f"the worst runs (failures first, then the largest landing errors); "
                 f"{len(flown)} re-flown")
    path = os.path.join(fig_dir, "worst_runs.png")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def main():
    out_dir = sys.argv[1]
    rows = load(out_dir)
    fig_dir = os.path.join(out_dir, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    success = np.array([r["success"] == "1" for r in rows], dtype=float)
    wind = np.array([number(r, "wind_speed_mps") for r in rows])
    mass_error = np.array([100.0 * (number(r, "mass_scale") - 1.0) for r in rows])
    touched = [r for r in rows if r["outcome"] in ("landed", "landed_off_target")]
    errors_cm = np.array([100.0 * number(r, "landing_error_m") for r in touched])
    paths = []

    fig, ax = plt.subplots(figsize=(6, 4))
    if len(errors_cm):
        ax.hist(errors_cm, bins=30, color="tab:green")
    ax.axvline(2.0, color="tab:red", linestyle="--", label="tolerance 2 cm")
    ax.set_xlabel("landing error (cm)")
    ax.set_ylabel("runs")
    ax.set_title(f"landing error, {len(touched)} touchdowns of {len(rows)} runs")
    ax.legend()
    paths.append(os.path.join(fig_dir, "landing_error_histogram.png"))
    fig.savefig(paths[-1], dpi=120, bbox_inches="tight")
    plt.close(fig)

    for name, x, label in (("success_vs_wind.png", wind, "mean wind speed (m/s)"),
                           ("success_vs_mass.png", mass_error, "true mass error (%)")):
        fig, ax = plt.subplots(figsize=(6, 4))
        success_by_bin(ax, x, success, label)
        paths.append(os.path.join(fig_dir, name))
        fig.savefig(paths[-1], dpi=120, bbox_inches="tight")
        plt.close(fig)

    paths.append(worst_runs_figure(out_dir, rows, fig_dir))

if __name__ == "__main__":
    main()
