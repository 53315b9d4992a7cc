#!/usr/bin/env bash
# Starts a one-node SLURM cluster on this machine (munge, slurmctld, slurmd; as root, without
# systemd) for tests/slurm/sweep_on_slurm_test.sh, and records what it started in STATE_DIR
# (default /tmp/densa-slurm) so that stop_cluster.sh stops exactly that. A cluster already up is
# used as it is. Without the SLURM packages (slurm-wlm, munge) or root it starts nothing and
# exits 0: the test then skips.
set -euo pipefail
state=${1:-/tmp/densa-slurm}
mkdir -p "$state"
for p in munged slurmctld slurmd sinfo scontrol; do
  if ! command -v "$p" >/dev/null 2>&1 && [[ ! -x /usr/sbin/$p ]]; then
    echo "start_cluster: $p is not installed (apt-get install slurm-wlm munge): no cluster"
    exit 0
  fi
done
if [[ $(id -u) != 0 ]]; then
  echo "start_cluster: not root: no cluster"
  exit 0
fi

# munge: the key made at install, its directories owned by munge.
mkdir -p /run/munge /var/lib/munge /var/log/munge /etc/munge
if [[ ! -s /etc/munge/munge.key ]]; then
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
chown munge:munge /run/munge /var/lib/munge /var/log/munge /etc/munge/munge.key
chmod 0700 /etc/munge /var/lib/munge /var/log/munge
chmod 0400 /etc/munge/munge.key
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  rm -f /run/munge/munged.pid
  su -s /bin/sh munge -c /usr/sbin/munged
  for _ in $(seq 50); do [[ -s /run/munge/munged.pid ]] && break; sleep 0.1; done
  cp /run/munge/munged.pid "$state/munged.pid"
  echo "start_cluster: munged started (pid $(cat "$state/munged.pid"))"
fi
munge -n | unmunge | grep -q 'STATUS: *Success' || { echo "start_cluster: munge does not work"; exit 1; }

# slurm.conf: written when absent or written by this script before.
conf=/etc/slurm/slurm.conf
marker="# densa tests/slurm/start_cluster.sh"
if [[ ! -f $conf ]] || head -n 1 "$conf" | grep -qF "$marker"; then
  mkdir -p /etc/slurm
  mem_mib=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
  cat >"$conf" <<CONF
$marker
ClusterName=local
SlurmctldHost=localhost
SlurmUser=slurm
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
MinJobAge=60
# A requeued task waits cred_expire seconds before it may start again (120 by default).
AuthInfo=cred_expire=10
NodeName=localhost CPUs=$(nproc) RealMemory=$mem_mib State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
fi
mkdir -p /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
chown slurm:slurm /var/spool/slurmctld /var/log/slurm

if ! scontrol ping 2>/dev/null | grep -q 'is UP'; then
  rm -f /run/slurmctld.pid
  /usr/sbin/slurmctld
  for _ in $(seq 100); do [[ -s /run/slurmctld.pid ]] && break; sleep 0.1; done
  cp /run/slurmctld.pid "$state/slurmctld.pid"
  echo "start_cluster: slurmctld started (pid $(cat "$state/slurmctld.pid"))"
fi
if ! { [[ -s /run/slurmd.pid ]] && kill -0 "$(cat /run/slurmd.pid)" 2>/dev/null; }; then
  rm -f /run/slurmd.pid
  /usr/sbin/slurmd
  for _ in $(seq 100); do [[ -s /run/slurmd.pid ]] && break; sleep 0.1; done
  cp /run/slurmd.pid "$state/slurmd.pid"
  echo "start_cluster: slurmd started (pid $(cat "$state/slurmd.pid"))"
fi
for _ in $(seq 300); do
  if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
    echo "start_cluster: the partition is up: $(sinfo -h -o '%P %T %C')"
    exit 0
  fi
  sleep 0.1
done
echo "start_cluster: the node did not come up within 30 s:"
sinfo || true
tail -n 20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log || true
exit 1
