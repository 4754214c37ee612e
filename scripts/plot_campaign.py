#!/usr/bin/env python3
"""Figures of a `cbfnav montecarlo` campaign.

Usage: plot_campaign.py OUT_DIR   (reads OUT_DIR/runs.csv, writes OUT_DIR/figures/*.png:
landing_error_histogram.png, success_vs_wind.png, success_vs_mass.png, worst_runs.png).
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

    # The worst runs: failures first, then the largest landing errors.
    def badness(r):
        return (r["success"] == "1", -number(r, "landing_error_m"))

    worst = sorted(rows, key=badness)[:10]
    columns = ["index", "outcome", "cause", "landing_error_m", "wind_speed_mps", "mass_scale",
               "min_h_d_landing"]
    cells = [[r["index"], r["outcome"], r["cause"] or "-"] +
             [f"{number(r, c):.4f}" for c in columns[3:]] for r in worst]
    fig, ax = plt.subplots(figsize=(10, 0.4 * len(cells) + 1))
    ax.axis("off")
    if cells:
        table = ax.table(cellText=cells, colLabels=columns, loc="center")
        table.auto_set_font_size(False)
        table.set_fontsize(8)
    ax.set_title("worst runs (re-fly one with its index's seed inputs from runs.csv)")
    paths.append(os.path.join(fig_dir, "worst_runs.png"))
    fig.savefig(paths[-1], dpi=120, bbox_inches="tight")
    plt.close(fig)


if __name__ == "__main__":
    main()
