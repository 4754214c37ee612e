#!/usr/bin/env python3
"""Figures of one `cbfnav fly` run, the analogues of the paper's Figs. 5-8.

Usage: plot_mission.py OUT_DIR   (reads OUT_DIR/trajectory.csv and OUT_DIR/summary.json,
writes OUT_DIR/figures/*.png and prints their paths). Frames are z-down as in the code; the plots
show height (-z) upward, as the paper's figures do.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PHASE_COLOURS = {
    "takeoff": "tab:gray",
    "ascending": "tab:blue",
    "approaching": "tab:orange",
    "landing": "tab:green",
    "touchdown": "tab:red",
    "failsafe": "tab:purple",
    "landed": "black",
}


def load(out_dir):
    with open(os.path.join(out_dir, "trajectory.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    cols = {}
    for key in rows[0].keys():
        if key in ("phase", "filter_status", "qp_status", "pose_loss"):
            cols[key] = np.array([r[key] for r in rows])
        else:
            cols[key] = np.array([float(r[key]) for r in rows])
    return cols, summary


def by_phase(ax, cols, x, y, **kw):
    for phase, colour in PHASE_COLOURS.items():
        mask = cols["phase"] == phase
        if mask.any():
            ax.plot(x[mask], y[mask], ".", ms=1.5, color=colour, label=phase, **kw)


def vcbf_cone(cols, summary, path):
    """Fig. 5: the base seen from the camera with the VCBF cone (ascending and take-off)."""
    p_D_C = summary["vcbf"]["p_D_C_m"]
    theta_f_deg = summary["vcbf"]["theta_f_deg"]
    mask = np.isin(cols["phase"], ["takeoff", "ascending"])
    x = cols["x_D_W_true_m"][mask] - p_D_C[0]
    y = cols["y_D_W_true_m"][mask] - p_D_C[1]
    z = cols["z_D_W_true_m"][mask] - p_D_C[2]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    r = np.hypot(x, y)
    sub = {"phase": cols["phase"][mask]}
    by_phase(ax, sub, r, z)
    depth = np.linspace(0, max(z.max() if z.size else 1.0, 0.5) * 1.1, 50)
    half = math.radians(theta_f_deg / 2.0)
    ax.plot(depth * math.tan(half), depth, "k--", label=f"VCBF boundary (theta_f = {theta_f_deg:g} deg)")
    ax.fill_betweenx(depth, 0, depth * math.tan(half), color="tab:green", alpha=0.1, label="safe set")
    ax.invert_yaxis()
    ax.set_xlabel("horizontal distance of the base from the camera, sqrt(l_C^W) [m]")
    ax.set_ylabel("depth of the base below the camera, z_C^W [m] (down)")
    ax.set_title("Visual-locking CBF: the base in the camera frame")
    ax.legend(fontsize=7, markerscale=5)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def barrier_values(cols, path):
    """Fig. 6 (a)-(c): h_v and h_d over time, per phase, true and as the filter saw them."""
    t = cols["t_s"]
    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for ax, name, phases in ((axes[0], "h_v", ["takeoff", "ascending"]),
                             (axes[1], "h_d", ["approaching", "landing"])):
        mask = np.isin(cols["phase"], phases)
        ax.plot(t[mask], cols[name + "_true"][mask], ".", ms=1.5, label=f"{name} (true state)")
        ax.plot(t[mask], cols[name][mask], ".", ms=1.0, alpha=0.6, label=f"{name} (estimate)")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_ylabel(name)
        ax.legend(fontsize=7, markerscale=5)
    axes[1].set_xlabel("time [s]")
    axes[0].set_title("Barrier values per phase (h >= 0 is safe)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def dcbf_funnel(cols, summary, path):
    """Figs. 6 (d) and 7: the DCBF boundaries with the drone's path in the target frame."""
    mask = np.isin(cols["phase"], ["approaching", "landing", "touchdown", "landed"])
    r = np.hypot(cols["x_T_true_m"][mask], cols["y_T_true_m"][mask])
    height = -cols["z_T_true_m"][mask]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    by_phase(ax, {"phase": cols["phase"][mask]}, r, height)
    r_max = max(r.max() if r.size else 0.5, 0.3) * 1.1
    grid = np.linspace(0.0, r_max, 400)
    for s in summary.get("switches", []):
        if s["to"] not in ("approaching", "landing"):
            continue
        k1, k2, k3 = s["K1"], s["K2"], s["K3"]
        l = grid ** 2
        boundary = k1 * k2 * l * np.exp(-k1 * l) + k3  # height of the boundary, eq. (dcbf_const)
        ax.plot(grid, boundary, "--", label=f"DCBF at {s['to']}: K1={k1:.3g} K2={k2:.3g} K3={k3:.3g}")
    ax.axhline(0.2, color="tab:brown", lw=0.8, label="body origin resting on the platform")
    ax.set_xlabel("horizontal distance from the target, sqrt(l_T^D) [m]")
    ax.set_ylabel("height above the target, -z_T [m]")
    ax.set_title("Descending CBF: the drone in the target frame")
    ax.legend(fontsize=7, markerscale=5)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def adaptive(cols, path):
    """Fig. 8: velocity tracking errors and the adaptive gains."""
    t = cols["t_s"]
    fig, axes = plt.subplots(3, 1, figsize=(7, 6), sharex=True)
    for axis, colour in zip("xyz", ("tab:blue", "tab:brown", "tab:green")):
        axes[0].plot(t, cols[f"e{axis}_mps"], lw=0.7, color=colour, label=f"e_{axis}")
    axes[0].set_ylabel("velocity error [m/s]")
    axes[0].legend(fontsize=7)
    axes[1].plot(t, cols["kappa_hat_N"], lw=0.8)
    axes[1].set_ylabel("kappa_hat [N]")
    axes[2].plot(t, cols["m_hat_kg"], lw=0.8)
    axes[2].set_ylabel("m_hat [kg]")
    axes[2].set_xlabel("time [s]")
    axes[0].set_title("Adaptive velocity tracker (frame i: W, then T)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def top_view(cols, summary, path):
    """The path over the ground in W, with the base and the target."""
    fig, ax = plt.subplots(figsize=(6, 5))
    by_phase(ax, cols, cols["y_W_true_m"], cols["x_W_true_m"])
    ax.plot([0], [0], "ks", label="base (W origin)")
    ax.set_xlabel("y_W [m] (right)")
    ax.set_ylabel("x_W [m] (forward)")
    ax.set_aspect("equal")
    ax.set_title(f"{summary.get('scenario', '')}: outcome {summary.get('outcome')}, "
                 f"landing error {summary.get('landing_error_m') or float('nan'):.4f} m")
    ax.legend(fontsize=7, markerscale=5)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def image_plane(cols, summary, path):
    """The protected layout in the real image, as Fig. 4 shows the base in the camera frame: the
    outer corners of the base's array (ascending) and of the target's marker (approaching,
    landing), with the image's border, and their margin to it over time. Take-off (the array
    too close to fit) and touchdown (below the landing region) are left out."""
    if "u0_px" not in cols:
        return False
    width = summary.get("camera", {}).get("width_px", 640)
    height = summary.get("camera", {}).get("height_px", 400)
    u = np.stack([cols[f"u{k}_px"] for k in range(4)], axis=1)
    v = np.stack([cols[f"v{k}_px"] for k in range(4)], axis=1)
    seen = np.isfinite(u).all(axis=1) & np.isfinite(v).all(axis=1)
    fig, (ax, ax_margin) = plt.subplots(2, 1, figsize=(7, 8), gridspec_kw={"height_ratios": [3, 2]})
    lo, hi_u, hi_v = -0.5, width - 0.5, height - 0.5
    ax.plot([lo, hi_u, hi_u, lo, lo], [lo, lo, hi_v, hi_v, lo], "k-", lw=1.2, label="image border")
    guarded = np.isin(cols["phase"], ["ascending", "approaching", "landing"])
    seen &= guarded
    for phase, colour in PHASE_COLOURS.items():
        mask = seen & (cols["phase"] == phase)
        if not mask.any():
            continue
        for k in range(4):
            ax.plot(u[mask, k], v[mask, k], ".", ms=1.2, color=colour,
                    label=phase if k == 0 else None)
    # The protected rectangle every 2 s, so that its extent reads as well as its corners' paths.
    t = cols["t_s"]
    order = [0, 1, 3, 2, 0]  # corners x_min y_min, x_max y_min, x_max y_max, x_min y_max
    last = -math.inf
    for i in np.flatnonzero(seen):
        if t[i] - last < 2.0:
            continue
        last = t[i]
        ax.plot(u[i, order], v[i, order], "-", lw=0.5,
                color=PHASE_COLOURS.get(cols["phase"][i], "k"), alpha=0.6)
    span = max(width, height) * 0.35
    ax.set_xlim(lo - span, hi_u + span)
    ax.set_ylim(hi_v + span, lo - span)  # image rows grow downward
    ax.set_aspect("equal")
    ax.set_xlabel("u [px]")
    ax.set_ylabel("v [px]")
    ax.set_title("Protected marker corners in the real image (true camera pose)")
    ax.legend(fontsize=7, markerscale=5, loc="upper right")
    inside = np.minimum.reduce([u - lo, hi_u - u, v - lo, hi_v - v])  # px to the nearest edge
    # A corner far out (NaN) counts as half an image out.
    margin = np.where(guarded, np.nan_to_num(inside, nan=-0.5 * height).min(axis=1), np.nan)
    by_phase(ax_margin, cols, t, margin)
    ax_margin.axhline(0.0, color="k", lw=0.8)
    ax_margin.set_xlabel("time [s]")
    ax_margin.set_ylabel("nearest corner to the border [px]\n(< 0: out of the image)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return True


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out_dir = sys.argv[1]
    cols, summary = load(out_dir)
    fig_dir = os.path.join(out_dir, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    figures = {
        "vcbf_cone.png": lambda p: vcbf_cone(cols, summary, p),
        "barrier_values.png": lambda p: barrier_values(cols, p),
        "dcbf_funnel.png": lambda p: dcbf_funnel(cols, summary, p),
        "adaptive_tracking.png": lambda p: adaptive(cols, p),
        "top_view.png": lambda p: top_view(cols, summary, p),
        "image_plane.png": lambda p: image_plane(cols, summary, p),
    }
    for name, draw in figures.items():
        path = os.path.join(fig_dir, name)
        if draw(path) is False:  # the run's trajectory lacks the figure's columns
            continue
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
