#!/usr/bin/env bash
# Builds the tests of what runs on several threads, the campaign's runner and the safety filters
# every run's thread uses, with clang and ThreadSanitizer (-O1, line tables for the reports) in
# build/tsan, and runs them:
# a data race is a failure. Only these targets and the libraries they link are built (the rest of
# the suite gains nothing from TSan and would cost CI minutes). The Ipopt campaign case is left
# out: Ipopt is not thread-safe, never runs on two threads (campaign_threads_test checks that in
# the Release build) and its runs take minutes under TSan.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${CBFNAV_TSAN_BUILD:-build/tsan}
bash scripts/setup.sh
export TSAN_OPTIONS="halt_on_error=1:abort_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp"
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCBFNAV_TSAN=ON -DCBFNAV_BUILD_BENCHMARKS=OFF >/dev/null
tests=(tests/sim/campaign_threads_test tests/sim/campaign_test tests/core/filters_test)
cmake --build "$build" -j2 --target "${tests[@]##*/}"
skip='CampaignThreadSafety.ABackendThatIsNotThreadSafeFliesOnOneThread'
status=0
for t in "${tests[@]}"; do
  echo "tsan: $t"
  "$build/$t" --gtest_filter="-$skip" --gtest_brief=1 || status=1
done
exit $status
