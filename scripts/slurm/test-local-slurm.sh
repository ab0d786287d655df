#!/usr/bin/env bash
# End-to-end test of scripts/slurm on a real, throwaway single-node Slurm: starts munged,
# slurmctld and slurmd of its own (own key, config, ports, pid files and spool, all in a temp
# dir; system services are left alone), submits a sharded sweep with submit-sweep.sh, waits
# for the array and its merge job, and checks the merged results against a local run.
#
#   scripts/slurm/test-local-slurm.sh [GROUNDSTAR]      (default: build/apps/groundstar)
#
# Exit: 0 PASS, 1 FAIL, 2 usage, 77 SKIP (Slurm cannot be installed or started here; the
# reason is on the "SKIP:" line). Every wait is bounded; the daemons and the temp dir go
# on exit, whatever happens.
# Environment:
#   SWEEP                 sweep file (default: tests/data/sweeps/yard-alpha.yaml, 6 cases)
#   SHARDS                shards (default: 4)
#   SLURM_TEST_TIMEOUT    seconds to wait for the jobs (default: 300)
#   SLURM_TEST_INSTALL=0  do not run `install-deps.sh --slurm` (skip if Slurm is missing)
#   SLURM_TEST_STRICT=1   a skip is a failure (for a machine that must run the test)
#   SLURM_TEST_KEEP=1     keep the temp dir (logs, outputs) instead of removing it
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
gs=${1:-$root/build/apps/groundstar}
sweep=${SWEEP:-$root/tests/data/sweeps/yard-alpha.yaml}
shards=${SHARDS:-4}
job_timeout=${SLURM_TEST_TIMEOUT:-300}
start_timeout=60

tmp=""
conf=""
started_pids=() # munged, slurmctld, slurmd: the only daemons this script stops
job_ids=()

log() { echo "test-local-slurm: $*"; }

show_logs() {
  [ -n "$tmp" ] || return 0
  local f
  for f in "$tmp"/out/logs/* "$tmp"/log/*; do
    [ -f "$f" ] || continue
    echo "---- ${f#"$tmp"/} (last 30 lines)"
    tail -n 30 "$f"
  done
}

skip() {
  if [ "${SLURM_TEST_STRICT:-0}" = 1 ]; then
    echo "FAIL: (SLURM_TEST_STRICT=1, would skip) $*"
    show_logs
    exit 1
  fi
  echo "SKIP: $*"
  exit 77
}

fail() {
  echo "FAIL: $*"
  show_logs
  exit 1
}

# Slurm commands, each bounded (a client retries an unreachable controller for a while).
sl() { SLURM_CONF=$conf timeout 30 "$@"; }

alive() { kill -0 "$1" 2>/dev/null; }

# Stops PIDs with TERM, then KILL after a few seconds.
stop_pids() {
  local p deadline=$((SECONDS + 10))
  for p in "$@"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "$@"; do
    while alive "$p" && [ $SECONDS -lt $deadline ]; do sleep 0.2; done
    if alive "$p"; then kill -KILL "$p" 2>/dev/null || true; fi
  done
}

# Job steps and job processes of our cluster: they inherit SLURM_CONF=$conf, which nothing
# else on the machine has (the path is new).
our_job_pids() {
  local e p
  for e in /proc/[0-9]*/environ; do
    p=${e#/proc/}
    p=${p%/environ}
    [ "$p" != $$ ] || continue
    if tr '\0' '\n' 2>/dev/null <"$e" | grep -qxF "SLURM_CONF=$conf"; then echo "$p"; fi
  done
}

cleanup() {
  local rc=$? pids
  set +e
  trap - EXIT INT TERM
  if [ ${#job_ids[@]} -gt 0 ] && alive "${started_pids[1]:-}"; then
    sl scancel "${job_ids[@]}" >/dev/null 2>&1
    sleep 1 # let slurmd signal the cancelled steps itself
  fi
  if [ ${#started_pids[@]} -gt 0 ]; then
    # slurmd first (no new steps), then what runs under it, then the controller, then munged.
    stop_pids "${started_pids[2]:-}"
    mapfile -t pids < <(our_job_pids)
    [ ${#pids[@]} -eq 0 ] || stop_pids "${pids[@]}"
    stop_pids "${started_pids[1]:-}"
    stop_pids "${started_pids[0]:-}"
    mapfile -t pids < <(our_job_pids)
    [ ${#pids[@]} -eq 0 ] || stop_pids "${pids[@]}"
  fi
  if [ -n "$tmp" ]; then
    if [ "${SLURM_TEST_KEEP:-0}" = 1 ]; then log "kept $tmp"; else rm -rf "$tmp"; fi
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "SHARDS=$shards is not a positive number" >&2; exit 2; }
[ -x "$gs" ] || { echo "$gs: not an executable (build groundstar first, or pass its path)" >&2; exit 2; }
[ -r "$sweep" ] || { echo "$sweep: no such readable sweep file" >&2; exit 2; }
gs=$(realpath "$gs")
# Settings for some other cluster (SBATCH_PARTITION, SLURM_CONF, or those of an enclosing job)
# must not reach our sbatch and scontrol calls.
while read -r v; do unset "$v"; done < <(compgen -e | grep -E '^(SLURM|SBATCH)_' || true)

# ---- Slurm present and startable here?
[ "$(id -u)" -eq 0 ] || skip "not root (the throwaway slurmctld/slurmd run as root)"
if [ "${SLURM_TEST_INSTALL:-1}" != 0 ]; then
  timeout 900 bash "$root/scripts/install-deps.sh" --slurm || skip "could not install Slurm (scripts/install-deps.sh --slurm failed)"
fi
for c in munged mungekey munge unmunge slurmctld slurmd sbatch squeue sinfo scontrol scancel timeout; do
  command -v "$c" >/dev/null || skip "$c not found (scripts/install-deps.sh --slurm installs Slurm and munge)"
done

tmp=$(mktemp -d /tmp/gs-slurm.XXXXXX)
chmod 0711 "$tmp" # munged wants its socket's directories searchable by all
mkdir -p "$tmp"/{munge,log,state,spool,out}
conf=$tmp/slurm.conf
host=$(hostname -s 2>/dev/null || uname -n)
host=${host%%.*}

# First free TCP port from $1 on (nothing answers on 127.0.0.1), skipping $2.
free_port() {
  local p
  for ((p = $1; p < $1 + 50; p++)); do
    [ "$p" != "${2:-}" ] || continue
    if ! timeout 2 bash -c "exec 3<>/dev/tcp/127.0.0.1/$p" 2>/dev/null; then echo "$p"; return 0; fi
  done
  return 1
}
ctld_port=$(free_port 26817) || skip "no free TCP port in 26817-26866 for slurmctld"
slurmd_port=$(free_port 26867 "$ctld_port") || skip "no free TCP port in 26867-26916 for slurmd"

# ---- munge: a key and a socket of our own.
sock=$tmp/munge/munge.socket
mungekey --create --keyfile="$tmp/munge/munge.key" 2>/dev/null ||
  dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 0600 "$tmp/munge/munge.key"
munged --foreground --socket="$sock" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  >"$tmp/log/munged.log" 2>&1 & # in the foreground, munged logs to stderr
started_pids[0]=$!
deadline=$((SECONDS + start_timeout))
until munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" >/dev/null 2>&1; do
  alive "${started_pids[0]}" || { show_logs; skip "munged exited at start (see munged log above)"; }
  [ $SECONDS -lt $deadline ] || { show_logs; skip "munged not answering within $start_timeout s"; }
  sleep 0.2
done

# ---- slurm.conf: one node (this machine), one partition, no accounting, no cgroups.
mem_mib=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
cat >"$conf" <<EOF
# Throwaway single-node cluster of scripts/slurm/test-local-slurm.sh.
ClusterName=gstest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=600
KillWait=5
InactiveLimit=0
MailProg=/bin/true
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$mem_mib State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

SLURM_CONF=$conf slurmctld -D -c -f "$conf" >"$tmp/log/slurmctld.out" 2>&1 &
started_pids[1]=$!
SLURM_CONF=$conf slurmd -D -f "$conf" -N "$host" >"$tmp/log/slurmd.out" 2>&1 &
started_pids[2]=$!
log "munged, slurmctld (port $ctld_port), slurmd (port $slurmd_port) on node $host, config $conf"

deadline=$((SECONDS + start_timeout))
state=""
while [ "$state" != idle ]; do
  alive "${started_pids[1]}" || { show_logs; skip "slurmctld exited at start (see its log above)"; }
  alive "${started_pids[2]}" || { show_logs; skip "slurmd exited at start (see its log above)"; }
  [ $SECONDS -lt $deadline ] || { show_logs; skip "node $host not idle within $start_timeout s (state '${state:-none}')"; }
  sleep 0.5
  state=$(sl sinfo -h -n "$host" -o %T 2>/dev/null || true)
done
log "node $host idle, $SECONDS s after the start"

# ---- The sweep on Slurm: SHARDS array tasks, then the merge.
t0=$SECONDS
submitted=$(SLURM_CONF=$conf GROUNDSTAR=$gs timeout 60 \
  bash "$root/scripts/slurm/submit-sweep.sh" "$sweep" "$tmp/out" "$shards") ||
  fail "submit-sweep.sh failed"
array=$(awk '$1 == "array" { print $2 }' <<<"$submitted")
merge=$(awk '$1 == "merge" { print $2 }' <<<"$submitted")
[[ "$array" =~ ^[0-9]+$ && "$merge" =~ ^[0-9]+$ ]] || fail "submit-sweep.sh printed no job ids: $submitted"
job_ids=("$array" "$merge")
log "submitted array job $array ($shards tasks) and merge job $merge"

# Every record of both jobs (each array task, the array's pending rest, the merge) as
# "id state", id as sacct shows it: 1_2 for task 2 of array 1, 1_[2-3] for pending ones.
job_states() {
  { sl scontrol -o show job "$array"; sl scontrol -o show job "$merge"; } 2>/dev/null | awk '{
    id = ""; task = ""; state = ""
    for (i = 1; i <= NF; i++) {
      split($i, kv, "=")
      if (kv[1] == "JobId" || kv[1] == "ArrayJobId") id = kv[2]
      else if (kv[1] == "ArrayTaskId") task = "_" (kv[2] ~ /[-,]/ ? "[" kv[2] "]" : kv[2])
      else if (kv[1] == "JobState") state = kv[2]
    }
    if (id != "") print id task " " state
  }'
}
deadline=$((SECONDS + job_timeout))
while :; do
  states=$(job_states || true)
  if [ -n "$states" ] && ! grep -qE ' (PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUED|RESIZING|SUSPENDED|STAGE_OUT|SIGNALING)$' <<<"$states"; then
    break
  fi
  [ $SECONDS -lt $deadline ] || fail "jobs not finished within $job_timeout s: $(tr '\n' ' ' <<<"$states")"
  if ! alive "${started_pids[1]}" || ! alive "${started_pids[2]}"; then fail "a Slurm daemon died while the jobs ran"; fi
  sleep 1
done
n_done=$(grep -c ' COMPLETED$' <<<"$states" || true)
[ "$n_done" -eq $((shards + 1)) ] ||
  fail "expected $shards array tasks and the merge COMPLETED, got: $(tr '\n' ' ' <<<"$states")"
log "array and merge COMPLETED in $((SECONDS - t0)) s"

# ---- The same sweep locally; the merge must match it.
"$gs" sweep "$sweep" -o "$tmp/local" -q >"$tmp/log/local-run.out" 2>&1 || fail "local run failed"
merged=$tmp/out/merged
for f in results.csv results.jsonl; do
  [ -f "$merged/$f" ] || fail "merged $f missing"
  cmp "$tmp/local/$f" "$merged/$f" || fail "merged $f differs from the local run's"
done
for ((k = 0; k < shards; k++)); do
  [ -f "$tmp/out/shard-$k/sweep.json" ] || fail "shard $k wrote no $tmp/out/shard-$k/sweep.json"
done
diff <(cd "$tmp/local/cases" && ls) <(cd "$merged/cases" && ls) >/dev/null ||
  fail "merged cases/ does not hold the same cases as the local run's"
n_cases=$(find "$merged/cases" -name '*.json' | wc -l)
[ "$n_cases" -gt 0 ] || fail "no cases in the sweep"

echo "PASS: $shards-shard Slurm sweep of $(basename "$sweep") ($n_cases cases) merged equal to the local run (results.csv, results.jsonl, cases/); $SECONDS s in all"
