#!/usr/bin/env bash
# Merges the shards of a cbfnav campaign that scripts/slurm/campaign.sbatch wrote into OUT/merged
# (runs.csv, summary.json, figures). Submit it with --dependency=afterok:<array job id>, so that it
# runs only once every shard has succeeded (scripts/slurm/submit_campaign.sh does both).
#
#   sbatch --dependency=afterok:<id> merge.sbatch CBFNAV N OUT [merge args, e.g. --config FILE]
#SBATCH --job-name=cbfnav-mc-merge
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
set -uo pipefail

if (($# < 3)); then
  echo "merge.sbatch: usage: merge.sbatch CBFNAV SHARDS OUT [merge args]" >&2
  exit 2
fi
cbfnav=$1 shards=$2 out=$3
shift 3
inputs=()
for ((i = 0; i < shards; ++i)); do inputs+=("$out/shard_$i"); done
jobs=${SLURM_CPUS_PER_TASK:-1}

echo "cbfnav merge of $shards shards on $(hostname): $out/shard_* -> $out/merged"
status=0
"$cbfnav" montecarlo --jobs "$jobs" merge --out "$out/merged" "$@" "${inputs[@]}" || status=$?
((status == 1)) && exit 0  # some runs failed: the merged campaign says which
exit "$status"
