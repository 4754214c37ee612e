#!/usr/bin/env bash
# Builds the libraries, the tests and the fuzz targets once with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer (-O1 -g, assertions on) in build/sanitize, then runs the test suite
# there: any sanitizer report ends its test with a failure. scripts/fuzz.sh reuses this build.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizer_env.sh
bash scripts/setup.sh
cmake -S . -B "$CBFNAV_SANITIZE_BUILD" -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DCBFNAV_SANITIZE=ON -DCBFNAV_FUZZ=ON -DCBFNAV_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$CBFNAV_SANITIZE_BUILD" -j2
ctest --test-dir "$CBFNAV_SANITIZE_BUILD" -j2 --output-on-failure "$@"
