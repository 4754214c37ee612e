#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the solver comparison benchmark.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/release/bench/qp_backends_benchmark "$@"
