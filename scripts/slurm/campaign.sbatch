#!/usr/bin/env bash
# One shard of a cbfnav Monte Carlo campaign, as one task of a Slurm array job
# (docs/montecarlo.md, "Slurm: a real cluster"). Array task i flies the runs whose index % N == i
# into OUT/shard_<i>; scripts/slurm/merge.sbatch combines the shards afterwards.
#
#   sbatch --array=0-<N-1> --cpus-per-task=<J> campaign.sbatch CBFNAV N CONFIG OUT [montecarlo args]
#
# CBFNAV is the cbfnav binary (an absolute path every node can run), OUT a folder on the shared
# filesystem. --jobs is the task's CPU count. A failed task is re-run alone with --array=<i>:
# shard i is reproducible from the campaign seed and i.
#SBATCH --job-name=cbfnav-mc
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
set -uo pipefail

if (($# < 4)); then
  echo "campaign.sbatch: usage: campaign.sbatch CBFNAV SHARDS CONFIG OUT [montecarlo args]" >&2
  exit 2
fi
cbfnav=$1 shards=$2 config=$3 out=$4
shift 4
if [[ -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
  echo "campaign.sbatch: SLURM_ARRAY_TASK_ID is not set: submit with sbatch --array=0-$((shards - 1))" >&2
  exit 2
fi
shard=$SLURM_ARRAY_TASK_ID
if ((shard < 0 || shard >= shards)); then
  echo "campaign.sbatch: array index $shard is outside 0..$((shards - 1)) (SHARDS = $shards)" >&2
  exit 2
fi
jobs=${SLURM_CPUS_PER_TASK:-1}

echo "cbfnav shard $shard/$shards on $(hostname) with $jobs CPUs: $config -> $out/shard_$shard"
status=0
"$cbfnav" montecarlo --config "$config" --shard "$shard/$shards" --jobs "$jobs" \
  --out "$out/shard_$shard" "$@" || status=$?
# Exit 1 is "some run of the campaign failed": a result, written like any other, that the merge
# must still count. Bad input (2), an unwritten output (3) or a signal fail the task, and with it
# the merge's afterok dependency.
if ((status == 1)); then
  echo "cbfnav shard $shard/$shards: some runs failed (counted in runs.csv)"
  exit 0
fi
exit "$status"
