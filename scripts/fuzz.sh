#!/usr/bin/env bash
# Runs each fuzz target of the sanitizer build (scripts/sanitize.sh) for a bounded time on a copy
# of its seed corpus, plus its regressions. Fails, naming the crashing input, if any target finds
# a crash, a sanitizer report, a hang over 10 s or more than 2 GB. Longer runs: docs/fuzzing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizer_env.sh
seconds=${CBFNAV_FUZZ_SECONDS:-20}
# One target: 0 when it found nothing; its report (or its failure) on stdout.
fuzz_one() {
  local target_path=$1 target work inputs
  target=$(basename "$target_path")
  work="$CBFNAV_SANITIZE_BUILD/fuzzing/$target"
  rm -rf "$work" && mkdir -p "$work/corpus" "$work/crashes"
  cp "$target_path"* "$work/corpus/"
  inputs=("$work/corpus")
  if compgen -G "tests/fuzz/regressions/$target/*" >/dev/null; then
    inputs+=("tests/fuzz/regressions/$target")
  fi
  if "$CBFNAV_SANITIZE_BUILD/tests/fuzz/$target" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/crashes/" \
      "${inputs[@]}" >"$work/log.txt" 2>&1; then
    echo "fuzz: $target: $(grep -E '^#[0-9]+[[:space:]]+DONE' "$work/log.txt" | tail -1)," \
         "$(grep -E 'stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' \
              "$work/log.txt" | sed 's/stat:://' | tr -s ' \n' ' ')"
  else
    tail -n 60 "$work/log.txt"
    echo "fuzz: $target FAILED; input: $(ls "$work"/crashes/* 2>/dev/null || echo 'see the log')" >&2
    echo "fuzz: keep it as tests/fuzz/regressions/$target/<what_it_does> once fixed" >&2
    return 1
  fi
}

# Two targets at a time, one per core; each prints when it is done.
failed=0
running=0
for target_path in tests/fuzz/corpus/*/; do
  if ((running == 2)); then
    wait -n || failed=1
    running=$((running - 1))
  fi
  fuzz_one "$target_path" &
  running=$((running + 1))
done
while ((running > 0)); do
  wait -n || failed=1
  running=$((running - 1))
done
exit "$failed"
