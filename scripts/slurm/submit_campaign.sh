#!/usr/bin/env bash
# Submits a cbfnav Monte Carlo campaign to Slurm: an array job of N shards (campaign.sbatch), each
# task with J CPUs and `--jobs J`, and a merge job (merge.sbatch) that runs after every shard has
# succeeded (--dependency=afterok). Prints the two job ids. docs/montecarlo.md, "Slurm: a real
# cluster", says what to choose.
#
#   submit_campaign.sh --config FILE --shards N --out DIR [--jobs J] [--cbfnav PATH]
#                      [--max-parallel K] [--time T] [--partition P] [--sbatch ARG]...
#                      [-- montecarlo args for every shard, e.g. --runs 2000 --sensing camera]
#
# DIR must be on a filesystem every node sees (the shards write there, the merge reads there).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

usage() {
  sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
fail() {
  echo "submit_campaign.sh: $*" >&2
  exit 2
}

config="" shards="" out="" jobs=2 cbfnav="" max_parallel="" sbatch_args=() shard_args=()
while (($#)); do
  case "$1" in
    --config) config=${2:?}; shift 2 ;;
    --shards) shards=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --jobs) jobs=${2:?}; shift 2 ;;
    --cbfnav) cbfnav=${2:?}; shift 2 ;;
    --max-parallel) max_parallel=${2:?}; shift 2 ;;
    --time) sbatch_args+=("--time=${2:?}"); shift 2 ;;
    --partition) sbatch_args+=("--partition=${2:?}"); shift 2 ;;
    --sbatch) sbatch_args+=("${2:?}"); shift 2 ;;
    --) shift; shard_args=("$@"); break ;;
    -h | --help) usage ;;
    *) fail "unknown option '$1' (--help lists them)" ;;
  esac
done
[[ -n "$config" && -n "$shards" && -n "$out" ]] || fail "--config, --shards and --out are required"
[[ -f "$config" ]] || fail "--config $config: no such file"
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || fail "--shards $shards: expected a positive integer"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || fail "--jobs $jobs: expected a positive integer"
[[ -z "$max_parallel" || "$max_parallel" =~ ^[1-9][0-9]*$ ]] ||
  fail "--max-parallel $max_parallel: expected a positive integer"
if [[ -z "$cbfnav" ]]; then
  cbfnav=$(command -v cbfnav) || fail "no cbfnav on PATH: give --cbfnav /path/to/cbfnav"
fi
[[ -x "$cbfnav" ]] || fail "--cbfnav $cbfnav: not an executable"
command -v sbatch >/dev/null || fail "sbatch not found: is this a Slurm submit host?"
# Absolute paths: the jobs start in another working directory, possibly on another node.
config=$(realpath "$config") cbfnav=$(realpath "$cbfnav")
mkdir -p "$out/logs"
out=$(realpath "$out")

# The worst runs are re-flown at the merge only when the shards flew the file as it is (merge
# --config cannot repeat a command-line override of the runs, seed, sensing or backend).
merge_args=()
refly=1
for a in "${shard_args[@]}"; do
  case "$a" in --runs | --runs=* | --seed | --seed=* | --sensing | --sensing=* | --backend | --backend=*) refly=0 ;; esac
  [[ "$a" == --no-plots ]] && merge_args+=(--no-plots)
done
((refly)) && merge_args+=(--config "$config")

array="0-$((shards - 1))${max_parallel:+%$max_parallel}"
array_id=$(sbatch --parsable --array="$array" --cpus-per-task="$jobs" "${sbatch_args[@]}" \
  --output="$out/logs/shard_%a.out" "$here/campaign.sbatch" \
  "$cbfnav" "$shards" "$config" "$out" "${shard_args[@]}")
array_id=${array_id%%;*}  # --parsable prints "id[;cluster]"
merge_id=$(sbatch --parsable --dependency=afterok:"$array_id" --kill-on-invalid-dep=yes \
  --cpus-per-task="$jobs" "${sbatch_args[@]}" --output="$out/logs/merge.out" \
  "$here/merge.sbatch" "$cbfnav" "$shards" "$out" "${merge_args[@]}")
merge_id=${merge_id%%;*}
echo "array job $array_id: $shards shards of $config, $jobs CPUs each -> $out/shard_*"
echo "merge job $merge_id (after every shard succeeds) -> $out/merged${refly:+}"
((refly)) || echo "note: the shards override the file's runs/seed/sensing/backend, so the merge does not re-fly the worst runs"
echo "$array_id $merge_id" >"$out/logs/job_ids"
