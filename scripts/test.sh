#!/usr/bin/env bash
# Installs what is missing, builds once, and runs the whole test suite on two cores; then the same
# tests under AddressSanitizer and UndefinedBehaviorSanitizer, then the campaign and filter tests
# under ThreadSanitizer, then each fuzz target for a bounded time (CBFNAV_RELEASE_ONLY=1 stops
# after the Release tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build/release -j2 --output-on-failure "$@"
[[ "${CBFNAV_RELEASE_ONLY:-0}" == 1 ]] && exit 0
bash scripts/sanitize.sh
bash scripts/tsan.sh
bash scripts/fuzz.sh
