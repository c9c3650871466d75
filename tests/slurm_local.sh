#!/usr/bin/env bash
# slurm_local.sh start|stop DIR: a real single-node Slurm (Debian's
# slurmctld, slurmd and munge) for the tests, everything under DIR: its own
# munge key and socket, its own ports, state and logs, so it neither needs
# nor touches a system Slurm and several can run side by side. No cgroups:
# proctrack/linuxproc and task/none. The daemons run as the calling user.
# SLURM_LOCAL_MAX_ARRAY sets MaxArraySize (Slurm's default 1001), so that a
# small sweep can be split into several job arrays as a large one is.
set -u
what=$1
D=$2
stop() {
  for p in "$D/slurmd.pid" "$D/slurmctld.pid" "$D/munge/munged.pid"; do
    [ -s "$p" ] && kill "$(cat "$p")" 2> /dev/null
  done
  return 0
}
if [ "$what" = stop ]; then stop; exit 0; fi

for b in munged slurmctld slurmd; do
  [ -x "/usr/sbin/$b" ] || { echo "slurm_local: /usr/sbin/$b missing (tools/deps.sh --test installs it)"; exit 1; }
done
mkdir -p "$D/munge" "$D/state" "$D/spool"
chmod 700 "$D/munge"
dd if=/dev/urandom of="$D/munge/munge.key" bs=1024 count=1 2> /dev/null
chmod 400 "$D/munge/munge.key"
force=""
[ "$(id -u)" = 0 ] && force=--force     # munged refuses root without it
/usr/sbin/munged $force --socket="$D/munge/socket" --key-file="$D/munge/munge.key" \
  --pid-file="$D/munge/munged.pid" --log-file="$D/munge/munged.log" --seed-file="$D/munge/seed" \
  || { echo "slurm_local: munged did not start"; cat "$D/munge/munged.log"; exit 1; }

# two free ports next to each other (nothing answers on them)
port=0
for try in $(seq 1 50); do
  p=$((20000 + RANDOM % 30000))
  if ! (exec 3<> "/dev/tcp/127.0.0.1/$p") 2> /dev/null && ! (exec 3<> "/dev/tcp/127.0.0.1/$((p + 1))") 2> /dev/null; then
    port=$p
    break
  fi
done
[ "$port" != 0 ] || { echo "slurm_local: no free port"; stop; exit 1; }
user=$(id -un)
cat > "$D/slurm.conf" <<CONF
ClusterName=taxistest$port
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$D/munge/socket
CredType=cred/munge
SlurmUser=$user
SlurmdUser=$user
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/slurmctld.log
SlurmdLogFile=$D/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
SchedulerParameters=defer_batch=0
MaxArraySize=${SLURM_LOCAL_MAX_ARRAY:-1001}
NodeName=localhost CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$D/slurm.conf"
/usr/sbin/slurmctld -f "$SLURM_CONF" -i || { echo "slurm_local: slurmctld did not start"; stop; exit 1; }
/usr/sbin/slurmd -f "$SLURM_CONF" -N localhost || { echo "slurm_local: slurmd did not start"; stop; exit 1; }
for i in $(seq 1 100); do
  sinfo -h -o '%t' 2> /dev/null | grep -qE '^idle' && { echo "slurm_local: up on port $port"; exit 0; }
  sleep 0.2
done
echo "slurm_local: the node never came up"
sinfo 2>&1
tail -n 20 "$D/slurmctld.log" "$D/slurmd.log"
stop
exit 1
