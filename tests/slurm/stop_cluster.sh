#!/usr/bin/env bash
# Stops what start_cluster.sh started (the process ids it recorded in STATE_DIR, default
# /tmp/densa-slurm), and nothing else; waits until those processes are gone.
set -uo pipefail
state=${1:-/tmp/densa-slurm}
alive() { [[ -n $1 ]] && kill -0 "$1" 2>/dev/null; }
pid_of() { [[ -s $state/$1.pid ]] && cat "$state/$1.pid"; }
ctld=$(pid_of slurmctld) slurmd=$(pid_of slurmd) munged=$(pid_of munged)
if alive "$ctld" || alive "$slurmd"; then
  # Jobs left by a failed test go first; then slurmctld and slurmd stop together.
  if alive "$ctld"; then
    scancel --user=root 2>/dev/null || true
    for _ in $(seq 100); do
      [[ -z $(squeue -h 2>/dev/null) ]] && break
      sleep 0.1
    done
    scontrol shutdown 2>/dev/null || true
  fi
  for _ in $(seq 100); do
    alive "$ctld" || alive "$slurmd" || break
    sleep 0.1
  done
  for p in "$ctld" "$slurmd"; do alive "$p" && kill -TERM "$p"; done
  for _ in $(seq 50); do
    alive "$ctld" || alive "$slurmd" || break
    sleep 0.1
  done
fi
if alive "$munged"; then
  kill -TERM "$munged"
  for _ in $(seq 50); do alive "$munged" || break; sleep 0.1; done
fi
for p in "$ctld" "$slurmd" "$munged"; do
  if alive "$p"; then echo "stop_cluster: pid $p is still running"; exit 1; fi
done
rm -f "$state"/{slurmctld,slurmd,munged}.pid
echo "stop_cluster: stopped"
