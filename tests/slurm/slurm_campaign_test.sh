#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, started and stopped here: munged (own key and socket),
# slurmctld and slurmd as child processes of this script, configured for localhost with 2 CPUs
# and no cgroups. On it, a 4-shard ideal-sensing campaign of 40 runs and its merge go through
# scripts/slurm/submit_campaign.sh, and the merged runs.csv and summary.json must equal a
# single-process run of the same campaign. Then one shard is re-run alone (--array=2), as
# docs/montecarlo.md says to re-run a failed task, and must reproduce its first run.
#
#   slurm_campaign_test.sh CBFNAV_BINARY SOURCE_DIR
set -uo pipefail

cbfnav=${1:?usage: slurm_campaign_test.sh CBFNAV_BINARY SOURCE_DIR}
src=${2:?usage: slurm_campaign_test.sh CBFNAV_BINARY SOURCE_DIR}
campaign=$src/configs/campaign_nominal.yaml
start_s=$SECONDS

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
[[ -x "$cbfnav" ]] || fail "$cbfnav: no cbfnav binary there (build it first)"
for tool in munged mungekey munge unmunge slurmctld slurmd sbatch scontrol sinfo python3; do
  command -v "$tool" >/dev/null ||
    fail "'$tool' not found: install slurm-wlm and munge (bash scripts/setup.sh)"
done

tmp=$(mktemp -d /tmp/cbfnav-slurm.XXXXXX)
slurm_pids=()
cleanup() {
  local status=$?
  if [[ -n "${SLURM_CONF:-}" ]] && kill -0 "${ctld_pid:-0}" 2>/dev/null; then
    timeout 10 scontrol shutdown >/dev/null 2>&1
  fi
  # slurmctld and slurmd end on the shutdown; whatever is still up then (munged always is) gets
  # SIGTERM: only our own children, by their ids.
  local deadline=$((SECONDS + 10))
  for pid in "${slurm_pids[@]}"; do
    while kill -0 "$pid" 2>/dev/null && ((SECONDS < deadline)); do sleep 0.1; done
  done
  for pid in "${slurm_pids[@]}" "${munged_pid:-}"; do
    [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null && kill -TERM "$pid" 2>/dev/null
  done
  for pid in "${slurm_pids[@]}" "${munged_pid:-}"; do [[ -n "$pid" ]] && wait "$pid" 2>/dev/null; done
  if ((status != 0)); then
    for log in "$tmp"/log/*.log "$tmp"/mc/logs/*.out "$tmp"/munge/munged.log; do
      [[ -f "$log" ]] && { echo "--- $log (last lines)"; tail -n 15 "$log"; } >&2
    done
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Waits up to $1 s for the command "${@:3}" to succeed; on timeout fails with message $2.
wait_for() {
  local limit=$1 message=$2
  shift 2
  local deadline=$((SECONDS + limit))
  until "$@" >/dev/null 2>&1; do
    ((SECONDS < deadline)) || fail "$message (waited $limit s)"
    sleep 0.2
  done
}

# --- munge: its own key, socket, pid, seed and log in the temp folder.
mkdir -p "$tmp/munge/key" "$tmp/munge/run" "$tmp/log" "$tmp/state" "$tmp/spool"
chmod 700 "$tmp/munge/key"
chmod 755 "$tmp/munge/run"
mungekey --create --keyfile="$tmp/munge/key/munge.key" || fail "mungekey could not create a key"
socket=$tmp/munge/run/munge.socket
munged --foreground --force --socket="$socket" --key-file="$tmp/munge/key/munge.key" \
  --pid-file="$tmp/munge/run/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  --log-file="$tmp/munge/munged.log" >"$tmp/munge/stdout" 2>&1 &
munged_pid=$!
munge_works() { munge -n -S "$socket" | unmunge -S "$socket"; }
wait_for 10 "munged did not come up (no credential round trip on $socket)" munge_works

# --- Slurm: two free TCP ports on loopback, the node is this host with 2 CPUs.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
export SLURM_CONF=$tmp/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=cbfnavtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=cbfnav-node NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=cbfnav Nodes=cbfnav-node Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.stdout" 2>&1 &
ctld_pid=$!
slurm_pids+=("$ctld_pid")
ctld_up() { kill -0 "$ctld_pid" && scontrol ping | grep -q 'is UP'; }
wait_for 20 "slurmctld did not come up on 127.0.0.1:$ctld_port (log: slurmctld.log below)" ctld_up

slurmd -D -N cbfnav-node -f "$SLURM_CONF" >"$tmp/log/slurmd.stdout" 2>&1 &
slurm_pids+=("$!")
node_idle() { [[ "$(sinfo -h -n cbfnav-node -o %t)" == idle ]]; }
wait_for 30 "slurmd did not register node cbfnav-node as idle (log: slurmd.log below)" node_idle
echo "slurm up after $((SECONDS - start_s)) s: slurmctld :$ctld_port, slurmd :$slurmd_port, 2 CPUs"

# --- The campaign on Slurm, and the same campaign in one process meanwhile.
args=(--runs 40 --no-plots --quiet)
bash "$src/scripts/slurm/submit_campaign.sh" --config "$campaign" --shards 4 --jobs 1 \
  --out "$tmp/mc" --cbfnav "$cbfnav" -- "${args[@]}" || fail "submit_campaign.sh failed"
read -r array_id merge_id <"$tmp/mc/logs/job_ids"
# Exit 1 (some runs failed, all written) is a result to compare like any other.
single_status=0
"$cbfnav" montecarlo --config "$campaign" "${args[@]}" --jobs 1 --out "$tmp/single" ||
  single_status=$?
((single_status <= 1)) || fail "the single-process campaign failed (exit $single_status)"

job_state() { scontrol -o show job "$1" | grep -o 'JobState=[A-Z_]*' | sort -u | cut -d= -f2 | tr '\n' ' '; }
job_done() { [[ "$(job_state "$1")" =~ ^(COMPLETED|FAILED|CANCELLED|TIMEOUT|OUT_OF_MEMORY|NODE_FAIL)\ $ ]]; }
wait_for 120 "the merge job $merge_id did not finish (state: $(job_state "$merge_id"))" job_done "$merge_id"
[[ "$(job_state "$array_id")" == "COMPLETED " ]] ||
  fail "array job $array_id: tasks in state $(job_state "$array_id"), expected all COMPLETED"
[[ "$(job_state "$merge_id")" == "COMPLETED " ]] ||
  fail "merge job $merge_id ended $(job_state "$merge_id")"

for i in 0 1 2 3; do
  rows=$(($(wc -l <"$tmp/mc/shard_$i/runs.csv") - 1))
  ((rows == 10)) || fail "shard $i holds $rows runs, expected 10"
done
cmp "$tmp/single/runs.csv" "$tmp/mc/merged/runs.csv" ||
  fail "merged runs.csv differs from the single-process run"
# summary.json's "source" names where it came from (the campaign file, or "merge"); every other
# byte must be the same.
without_source() { grep -v '^  "source": ' "$1"; }
cmp <(without_source "$tmp/single/summary.json") <(without_source "$tmp/mc/merged/summary.json") ||
  fail "merged summary.json differs from the single-process run"
echo "merged runs.csv and summary.json equal the single-process run (40 runs, 4 shards)"

# --- A failed task re-run alone: shard 2 again, into another folder.
mkdir -p "$tmp/rerun"
rerun_id=$(sbatch --parsable --array=2 --cpus-per-task=1 --output="$tmp/rerun/shard_%a.out" \
  "$src/scripts/slurm/campaign.sbatch" "$cbfnav" 4 "$campaign" "$tmp/rerun" "${args[@]}")
wait_for 60 "the re-run of shard 2 did not finish" job_done "$rerun_id"
cmp "$tmp/mc/shard_2/runs.csv" "$tmp/rerun/shard_2/runs.csv" ||
  fail "shard 2 re-run alone differs from its first run"
echo "shard 2 re-run alone reproduces its runs.csv"
echo "slurm campaign test passed in $((SECONDS - start_s)) s"
