#!/usr/bin/env bash
# Installs what is missing, builds once, and runs the whole test suite on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build/release -j2 --output-on-failure "$@"
