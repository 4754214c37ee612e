#!/usr/bin/env bash
# Builds the libraries, their tests and the fuzz targets once with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer (-O1, line tables for the reports, assertions on) in build/sanitize,
# then runs those tests there: any sanitizer report ends its test with a failure. The apps' tests,
# the install test, the Slurm campaign and whole flights run in the Release suite only (CI's 25
# minutes on two cores). scripts/fuzz.sh reuses this build.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizer_env.sh
# Too slow under ASan for CI (1 to 10 min each on 2 cores, measured): whole flights, the camera
# localization sweeps and Ipopt's randomized property sweeps. They run in Release;
# CBFNAV_SANITIZE_SKIP= (empty) runs them here too. OffboardSitl flies two processes in real
# time with a rendered camera stream, which ASan's slowdown would make miss its deadlines.
skip=${CBFNAV_SANITIZE_SKIP-'^(CameraSensingFlight|PaperSettings/IdealSensingFlight|PassthroughFlight|OffboardSitl)\.|^Localization\.(PositionErrorAgainstTruth|TargetDetectionRange)|^EveryBackend/PropertyTest\..*/ipopt'}
bash scripts/setup.sh
cmake -S . -B "$CBFNAV_SANITIZE_BUILD" -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCBFNAV_SANITIZE=ON -DCBFNAV_FUZZ=ON -DCBFNAV_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$CBFNAV_SANITIZE_BUILD" -j2
ctest --test-dir "$CBFNAV_SANITIZE_BUILD" -j2 --output-on-failure ${skip:+-E "$skip"} "$@"
