#!/bin/bash
# farm_slurm: a real single-node Slurm on this machine (munged, slurmctld and
# slurmd as root from a generated slurm.conf in a temporary directory), the
# recipe of scripts/slurm (a job array of parts and a dependent merge) run on
# it, and its output compared byte for byte with a local bake.  The daemons
# are stopped by their PIDs however the test ends.  77 (skip) where Slurm is
# not installed or we are not root, except under CI, where that fails.
# usage: farm.sh VXT SOURCE_DIR WORK_DIR
set -u
VXT=$1 SRC=$2 W=$3
skip() {
  echo "farm_slurm: SKIP: $*"
  case "${CI:-}" in '' | 0 | false) exit 77 ;; esac
  echo "farm_slurm: FAIL: CI=true and $*"
  exit 1
}
for b in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$b" > /dev/null 2>&1 || [ -x "/usr/sbin/$b" ] || skip "$b not found (Debian slurmctld slurmd slurm-client munge)"
done
[ "$(id -u)" -eq 0 ] || skip "not root (the daemons run as root from a private slurm.conf)"
PATH=$PATH:/usr/sbin
rm -rf "$W" && mkdir -p "$W"/{state,spool,parts,log} || exit 1
chmod 755 "$W"
export SLURM_CONF=$W/slurm.conf
host=$(hostname -s)
base=$((20000 + ($$ % 20000)))
pids=()
stop() {
  for f in "$W/slurmd.pid" "$W/slurmctld.pid" "$W/munged.pid"; do
    [ -s "$f" ] && kill "$(cat "$f")" 2> /dev/null
  done
  sleep 1
  for f in "$W/slurmd.pid" "$W/slurmctld.pid" "$W/munged.pid"; do
    [ -s "$f" ] && kill -9 "$(cat "$f")" 2> /dev/null
  done
  return 0
}
trap stop EXIT
fail() {
  echo "farm_slurm: FAIL: $*"
  for l in "$W"/log/*.log "$W"/parts/*.log; do [ -f "$l" ] && { echo "--- $l"; tail -15 "$l"; }; done
  exit 1
}

# munge: a private key and socket
dd if=/dev/urandom of="$W/munge.key" bs=1024 count=1 2> /dev/null && chmod 400 "$W/munge.key"
munged --force --key-file="$W/munge.key" --socket="$W/munge.sock" --pid-file="$W/munged.pid" \
  --log-file="$W/log/munged.log" --seed-file="$W/munge.seed" || fail "munged did not start"
cat > "$SLURM_CONF" << CONF
ClusterName=vxtfarm
SlurmctldHost=$host
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$W/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmdTimeout=60
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=farm Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" -c -i || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for i in $(seq 60); do
  sinfo -h -o %T 2> /dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %T | grep -q idle || fail "the node never became idle ($(sinfo -h 2>&1 | head -2))"
echo "farm_slurm: single-node Slurm up ($(sinfo -h -o '%P %D %T %c'))"

# the recipe: N parts in a job array, then the merge after them
scene=$SRC/examples/cloud.scene n=7
VXT=$VXT bash "$SRC/scripts/slurm/submit.sh" $n "$scene" "$W/farm.vxt" "$W/parts" --cells 12 --max-error 0.005 \
  > "$W/submit.txt" || fail "submit.sh: $(cat "$W/submit.txt")"
cat "$W/submit.txt"
merge=$(sed -n 's/.*merge: job \([0-9]*\).*/\1/p' "$W/submit.txt")
[ -n "$merge" ] || fail "no merge job id in: $(cat "$W/submit.txt")"
for i in $(seq 300); do
  [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h -o %i)" ] || fail "jobs still queued after 300 s: $(squeue -h)"
[ -s "$W/farm.vxt" ] || fail "the merge job wrote no file"
"$VXT" bake "$scene" -o "$W/local.vxt" --cells 12 --max-error 0.005 -q || fail "local bake"
cmp "$W/farm.vxt" "$W/local.vxt" || fail "the farm's file differs from the local bake"
[ "$(ls "$W/parts"/part-*.vxtp | wc -l)" -eq $n ] || fail "expected $n part files"
echo "farm_slurm: $n parts on Slurm, merged: $(wc -c < "$W/farm.vxt") bytes, identical to the local bake"
