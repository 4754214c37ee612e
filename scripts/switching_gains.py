#!/usr/bin/env python3
"""Flies the paper's settings 1 and 2 and prints the DCBF gains K1, K2 set at each switch beside
the paper's (approaching 2.38 / 2.94 with K2 = 0; landing 120.6 and 4.2 / 156.1 and 4.0), with the
landing funnel's minimum ring radius as configured (0.2 m) and at 0 (the paper's rule as printed).
docs/deviations.md ("The switching gains") explains each difference.

Usage: scripts/switching_gains.py [--cbfnav build/release/apps/cbfnav/cbfnav] [--sensing camera]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAPER = {"setting1": {"approaching": (2.38, 0.0), "landing": (120.6, 4.2)},
         "setting2": {"approaching": (2.94, 0.0), "landing": (156.1, 4.0)}}


def fly(cbfnav, setting, sensing, min_ring_m, workdir):
    text = open(os.path.join(ROOT, "configs", setting + ".yaml")).read()
    if min_ring_m is not None:
        text = text.replace("\nmission:\n", "\nmission:\n  min_funnel_radius_m: %g\n" % min_ring_m, 1)
    config = os.path.join(ROOT, "configs", ".switching_gains_%d_%s.yaml" % (os.getpid(), setting))
    with open(config, "w") as f:  # beside the originals: they name files relative to themselves
        f.write(text)
    out = os.path.join(workdir, "%s_%s_%s" % (setting, sensing, min_ring_m))
    try:
        subprocess.run([cbfnav, "fly", "--config", config, "--sensing", sensing, "--no-plots",
                        "--quiet", "--out", out], check=False, stdout=subprocess.DEVNULL)
    finally:
        os.remove(config)
    return json.load(open(os.path.join(out, "summary.json")))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cbfnav", default=os.path.join(ROOT, "build/release/apps/cbfnav/cbfnav"))
    parser.add_argument("--sensing", default="camera", choices=["camera", "ideal"])
    args = parser.parse_args()
    print("| setting | min ring (m) | switch | r* (m) | z* (m) | K1 | K2 | paper K1 | paper K2 |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    outcomes = []
    with tempfile.TemporaryDirectory() as workdir:
        for setting in ("setting1", "setting2"):
            for ring in (None, 0.0):
                summary = fly(args.cbfnav, setting, args.sensing, ring, workdir)
                aborts = sum(1 for s in summary["switches"] if s["from"] == "landing" and
                             s["to"] == "approaching")
                outcomes.append("%s, min ring %s: %s %.4f m from the target after %d landing "
                                "abort(s), %.1f s" % (setting, "0.2" if ring is None else "0",
                                                      summary["outcome"],
                                                      summary["landing_error_m"] or float("nan"),
                                                      aborts, summary["mission_time_s"]))
                for s in summary["switches"]:
                    if s["to"] not in ("approaching", "landing") or s["site"] != "target":
                        continue
                    p = s["p_site_D_m"]
                    paper = PAPER[setting][s["to"]]
                    print("| %s | %s | %s at %.1f s | %.3f | %.3f | %.2f | %.2f | %.2f | %.1f |" % (
                        setting, "0.2" if ring is None else "0", s["to"], s["t_s"],
                        math.hypot(p[0], p[1]), p[2], s["K1"], s["K2"], paper[0], paper[1]))
                sys.stdout.flush()
    print()
    for line in outcomes:
        print("- " + line)


if __name__ == "__main__":
    main()
