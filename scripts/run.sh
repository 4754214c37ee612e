#!/usr/bin/env bash
# The main job: installs what is missing, builds, and flies the paper's setting 1 with the camera
# (rendered images -> ArUco -> PnP -> Ceres) and the analytic backend, writing out/setting1/.
# Extra arguments go to `cbfnav fly` (e.g. --backend ipopt, --sensing ideal, --save-frames).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/release/apps/cbfnav/cbfnav fly --config configs/setting1.yaml --backend analytic \
  --out out/setting1 "$@"
