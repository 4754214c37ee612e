#!/usr/bin/env python3
"""The reachable target distance against the ceiling (docs/mission.md, "When the target is out
of reach"), from `cbfnav reach --csv`. (The default D455's shorter half field of view is 32 deg,
the ideal sensor's cone: both sensings give the same curves.)

Usage: plot_reachability.py CONFIG OUT.png [--sensing ideal|camera] [--cbfnav PATH]
"""
import argparse
import csv
import io
import os
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def table(cbfnav, config, sensing):
    text = subprocess.run([cbfnav, "reach", "--config", config, "--sensing", sensing, "--csv",
                           "--min-ceiling", "1.0", "--max-ceiling", "4.0", "--step", "0.05"],
                          capture_output=True, text=True).stdout
    rows = list(csv.DictReader(io.StringIO(text)))
    return ([float(r["ceiling_m"]) for r in rows],
            [float(r["reach_at_switch_bound_m"]) for r in rows],
            [float(r["reach_at_view_edge_m"]) for r in rows])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("config")
    parser.add_argument("out")
    parser.add_argument("--sensing", default="ideal", choices=["ideal", "camera"])
    parser.add_argument("--cbfnav", default=os.path.join(ROOT, "build/release/apps/cbfnav/cbfnav"))
    args = parser.parse_args()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ceiling, switch, edge = table(args.cbfnav, args.config, args.sensing)
    ax.fill_between(ceiling, 0.0, switch, color="tab:green", alpha=0.15)
    ax.fill_between(ceiling, switch, edge, color="tab:orange", alpha=0.15)
    ax.plot(ceiling, switch, color="tab:green",
            label="within reach: seen within the 25 deg switch bound")
    ax.plot(ceiling, edge, color="tab:orange", linestyle="--",
            label="seen at the edge of the view (32 deg) only")
    ax.set_ylim(0.0, max(edge) + 0.4)
    ax.axvline(2.5, color="gray", linewidth=0.8)
    ax.text(2.53, max(edge) + 0.2, "default ceiling 2.5 m", color="gray", fontsize=8)
    ax.set_xlabel("ceiling max_altitude_m above the base (m)")
    ax.set_ylabel("farthest target along u_D (m)")
    ax.set_title("Targets the ascent can find under the visual lock")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(args.out)


if __name__ == "__main__":
    main()
