#!/usr/bin/env bash
# Configures and builds cbfnav (Release) in build/release. Used by run.sh and test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
