#!/usr/bin/env bash
# Records the reference flights that a refactor must keep bit-identical: the paper's settings 1
# and 2, ideal sensing, seed 1, with every backend. Writes DIR/<setting>_<backend>/trajectory.csv
# and DIR/fingerprints.txt: the sha256 of each trajectory without its wall-clock columns (the
# solver time differs between identical flights; every state, command and estimate is kept).
# Compare two recordings with
#   diff OLD/fingerprints.txt NEW/fingerprints.txt
# Usage: scripts/record_flights.sh DIR [BUILD_DIR (default build/release)]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/record_flights.sh DIR [BUILD_DIR]}
build=${2:-build/release}
cbfnav="$build/apps/cbfnav/cbfnav"
[[ -x "$cbfnav" ]] || { echo "record_flights: $cbfnav not built" >&2; exit 2; }
# The trajectory without the columns whose names end in _time_s (wall-clock measurements).
without_wall_clock() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) drop[i] = ($i ~ /_time_s$/) }
           { line = ""; for (i = 1; i <= NF; ++i) if (!drop[i]) line = line $i ","; print line }' "$1"
}
mkdir -p "$out"
: > "$out/fingerprints.txt"
for setting in setting1 setting2; do
  for backend in analytic ipopt nlopt; do
    dir="$out/${setting}_${backend}"
    "$cbfnav" fly --config "configs/$setting.yaml" --backend "$backend" --sensing ideal --seed 1 \
      --no-plots --quiet --out "$dir" >/dev/null || true  # a failed landing is a record too
    echo "$(without_wall_clock "$dir/trajectory.csv" | sha256sum | cut -d' ' -f1)  ${setting}_${backend}" \
      >> "$out/fingerprints.txt"
  done
done
cat "$out/fingerprints.txt"
