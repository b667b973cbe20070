#!/usr/bin/env bash
# evgrid batch --slurm end to end on a real Slurm: starts munged, slurmctld and slurmd on this
# machine only (a one-node cluster in a temporary folder, on free local ports, root's own), runs
# a manifest of four quick worlds as one job array, and checks that every output exists and is
# byte-identical to the same lines run locally by `evgrid batch`. Where Slurm cannot start (not
# root, no slurm-wlm/munge, a container that will not run slurmd) it says why and exits 77,
# which ctest counts as skipped, never as passed. Everything it started is stopped on exit.
#   batch_slurm_single_node_test.sh EVGRID SOURCE_DIR
set -uo pipefail
evgrid=$(readlink -f "$1")
source_dir=$(readlink -f "$2")
readonly SKIP=77

skip() {
  echo "SKIPPED: $*"
  exit "$SKIP"
}
fail() {
  echo "FAILED: $*"
  show_logs
  exit 1
}
show_logs() {
  for f in "$tmp"/log/*; do
    [ -s "$f" ] && { echo "--- $f (last lines)"; tail -n 15 "$f"; }
  done
  for f in "$tmp"/work/*.state/slurm-*.out "$tmp"/work/*.state/*.log; do
    [ -s "$f" ] && { echo "--- $f"; tail -n 5 "$f"; }
  done
}

[ "$(id -u)" -eq 0 ] || skip "not root: slurmd must run as root to start jobs"
for tool in munged slurmctld slurmd sbatch squeue sinfo scontrol scancel python3; do
  command -v "$tool" >/dev/null || skip "no $tool on PATH (Debian: slurm-wlm and munge)"
done
# an outer Slurm's variables (a CI job on a cluster) must not leak into this one
while read -r v; do unset "$v"; done < <(compgen -e | grep '^SLURM_')

tmp=$(mktemp -d /tmp/evg-slurm.XXXXXX)
chmod 755 "$tmp"
mkdir -p "$tmp"/{munge,state,spool,log,work}
daemons=()  # pids, stopped last-started first
jobs_submitted=()
cleanup() {
  if [ "${#jobs_submitted[@]}" -gt 0 ]; then  # cancelled tasks end before their daemons do
    scancel "${jobs_submitted[@]}" 2>/dev/null
    for _ in $(seq 50); do
      [ -z "$(squeue -h 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  for ((i = ${#daemons[@]} - 1; i >= 0; i--)); do kill "${daemons[i]}" 2>/dev/null; done
  for _ in $(seq 50); do
    alive=0
    for p in "${daemons[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ "$alive" -eq 0 ] && break
    sleep 0.1
  done
  for p in "${daemons[@]}"; do kill -KILL "$p" 2>/dev/null; done
  wait 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' TERM INT HUP  # a ctest timeout or ^C still runs cleanup

# munge: a fresh key, its own socket
head -c 1024 /dev/urandom > "$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" \
  --seed-file="$tmp/munge/seed" > "$tmp/log/munged.out" 2>&1 &
daemons+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge/socket" ] && break; sleep 0.1; done
[ -S "$tmp/munge/socket" ] || { show_logs; skip "munged did not start"; }

# slurm.conf: this host with its real CPUs and memory (slurmd -C), two free ports, no cgroups
node=$(slurmd -C 2>/dev/null | head -n 1)
[[ "$node" == NodeName=* ]] || skip "slurmd -C does not describe this machine: $node"
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
export SLURM_CONF="$tmp/slurm.conf"
cat > "$SLURM_CONF" << CONF
ClusterName=evgtest
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/socket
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
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=evgtest Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -f "$SLURM_CONF" > "$tmp/log/slurmctld.out" 2>&1 &
daemons+=($!)
slurmd -D -f "$SLURM_CONF" > "$tmp/log/slurmd.out" 2>&1 &
daemons+=($!)
state=""
for _ in $(seq 100); do
  state=$(sinfo -h -o %T 2>/dev/null | head -n 1)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { show_logs; skip "Slurm did not come up (node state '${state:-none}')"; }

wait_for_job() {  # JOB SECONDS: until the job has left the queue; 1 if it has not
  for _ in $(seq $(($2 * 5))); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.2
  done
  return 1
}

# can this Slurm run a job at all here? (a container may refuse slurmstepd what it needs)
probe=$(sbatch --parsable --output=/dev/null --wrap=true 2>&1) || skip "sbatch refused a probe job: $probe"
jobs_submitted+=("$probe")
wait_for_job "$probe" 30 && scontrol show job "$probe" | grep -q 'JobState=COMPLETED' ||
  { show_logs; skip "Slurm started but does not run a job here"; }
echo "single-node Slurm up: $node"

# the array: four quick worlds, through evgrid batch --slurm
cd "$tmp/work" || fail "no work folder"
for i in 1 2 3 4; do
  echo "simulate $source_dir/scenes/hallway.scene --out slurm/s$i --quick --no-pictures --seed $i"
done > jobs.txt
sed 's# --out slurm/# --out local/#' jobs.txt > local.txt
start=$SECONDS
out=$("$evgrid" batch jobs.txt --slurm --partition evgtest --time 10 2>&1) || fail "evgrid batch --slurm: $out"
echo "$out"
job=$(sed -n 's/^submitted slurm-1.sbatch as job \([0-9]*\): 4 tasks.*/\1/p' <<< "$out")
[ -n "$job" ] || fail "no job id of a 4-task array in the output above"
jobs_submitted+=("$job")
wait_for_job "$job" 240 || fail "the array did not finish in 240 s"
echo "array $job finished in $((SECONDS - start)) s"
tasks=$(scontrol show job "$job" | grep -c 'JobState=COMPLETED')
[ "$tasks" -eq 4 ] || fail "$tasks of 4 array tasks COMPLETED: $(scontrol show job "$job" | grep -o 'JobState=[A-Z_]*' | tr '\n' ' ')"

# the same lines locally, and every file of every world compared
"$evgrid" batch local.txt --jobs 2 || fail "the local batch failed"
for i in 1 2 3 4; do
  [ -f "slurm/s$i/dataset.json" ] || fail "slurm/s$i is missing"
  diff -r "slurm/s$i" "local/s$i" > /dev/null || fail "slurm/s$i and local/s$i differ: $(diff -rq "slurm/s$i" "local/s$i" | head -n 3)"
done
echo "4 worlds from the Slurm array are byte-identical to the local batch ($(find slurm -type f | wc -l) files)"

# resubmitting finds everything finished
out=$("$evgrid" batch jobs.txt --slurm 2>&1) || fail "resubmission: $out"
grep -q "nothing to submit" <<< "$out" || fail "resubmission submitted again: $out"
echo "PASSED"
