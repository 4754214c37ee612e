#!/usr/bin/env bash
# Flies a campaign file on seeds it was not tuned on and prints one table: per seed the success
# rate with its Wilson 95 % interval, the failure causes and the true h_v (ascending) and h_d
# (landing) minima (p50 / p90 / p99 / worst, p90 read on the bad side: 90 % of runs stay above),
# then the spread over the seeds. The nominal campaign was tuned on seed 1; seeds 2, 3 and 4 are
# held out (docs/montecarlo.md).
# Usage: scripts/heldout_campaigns.sh [CONFIG (configs/campaign_nominal.yaml)] [SEED ...]
#   RUNS=1000 JOBS=2 SENSING=ideal OUT=out/heldout BUILD_DIR=build/release
set -euo pipefail
cd "$(dirname "$0")/.."
config=${1:-configs/campaign_nominal.yaml}
shift || true
seeds=("$@")
((${#seeds[@]})) || seeds=(2 3 4)
runs=${RUNS:-1000}
jobs=${JOBS:-2}
sensing=${SENSING:-ideal}
out=${OUT:-out/heldout}
cbfnav="${BUILD_DIR:-build/release}/apps/cbfnav/cbfnav"
[[ -x "$cbfnav" ]] || { echo "heldout_campaigns: $cbfnav not built" >&2; exit 2; }
name=$(basename "$config" .yaml)
folders=()
for seed in "${seeds[@]}"; do
  dir="$out/${name}_seed$seed"
  start=$(date +%s)
  status=0
  "$cbfnav" montecarlo --config "$config" --seed "$seed" --runs "$runs" --sensing "$sensing" \
    --jobs "$jobs" --no-plots --quiet --out "$dir" || status=$?
  ((status <= 1)) || { echo "heldout_campaigns: seed $seed failed (exit $status)" >&2; exit "$status"; }
  echo "seed $seed: $runs runs in $(($(date +%s) - start)) s -> $dir" >&2
  folders+=("$dir")
done
/usr/bin/python3 - "$config" "$sensing" "${folders[@]}" <<'PY'
import csv, json, math, statistics, sys

config, sensing, folders = sys.argv[1], sys.argv[2], sys.argv[3:]
margin = 0.05

def tail(t):
    return "/".join(f"{t[k]:.3f}" if t[k] is not None else "-" for k in ("p50", "p90", "p99", "worst"))

rows, rates = [], []
for folder in folders:
    summary = json.load(open(f"{folder}/summary.json"))
    shard = json.load(open(f"{folder}/shard.json"))
    runs = list(csv.DictReader(open(f"{folder}/runs.csv", newline="")))
    rate, ci = summary["success_rate"], summary["success_rate_ci95"]
    rates.append(rate)
    h = summary["min_h_true"]
    hv = [float(r["min_h_v_ascending"]) for r in runs if r["min_h_v_ascending"] not in ("nan", "-nan")]
    below = lambda v, x: 100.0 * sum(1 for a in v if a < x) / max(1, len(v))
    causes = ", ".join(f"{c} {n}" for c, n in sorted(summary["failure_causes"].items())) or "-"
    rows.append((shard["seed"], summary["runs"], f"{100 * rate:.1f}",
                 f"{100 * ci['low']:.1f}-{100 * ci['high']:.1f}", causes,
                 tail(h["h_v_ascending"]) if "h_v_ascending" in h else "-",
                 f"{below(hv, 0.0):.0f} / {below(hv, -margin):.0f} / {below(hv, -0.1):.0f}",
                 tail(h["h_d_landing"]) if "h_d_landing" in h else "-"))

print(f"{config}, {sensing} sensing")
print("| seed | runs | success, % | Wilson 95 %, % | failure causes | h_v ascending p50/p90/p99/worst, rad "
      "| h_v < 0 / < -0.05 / < -0.1, % of runs | h_d landing p50/p90/p99/worst, m |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
for r in rows:
    print("| " + " | ".join(str(c) for c in r) + " |")
sd = statistics.stdev(rates) if len(rates) > 1 else 0.0
print(f"spread over {len(rates)} seeds: success {100 * min(rates):.1f}-{100 * max(rates):.1f} %, "
      f"mean {100 * statistics.mean(rates):.1f} %, standard deviation {100 * sd:.2f} points")
PY
