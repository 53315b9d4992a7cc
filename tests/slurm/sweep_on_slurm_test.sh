#!/usr/bin/env bash
# A small sweep through a real SLURM (started by start_cluster.sh): submitted as a job array,
# one task stopped with SIGTERM while it runs (`scancel --batch --signal=TERM`, what the batch
# shell gets before a time limit with --signal=B:TERM@), requeued and resumed from the run's
# checkpoint; the collected table must equal, bit for bit, that of the same sweep run locally.
# Exits 77 (skipped) when no cluster is up.
set -euo pipefail
densa=$1
work=${2:-$(mktemp -d /tmp/densa-slurm-test.XXXXXX)}
if ! command -v scontrol >/dev/null 2>&1 || ! scontrol ping 2>/dev/null | grep -q 'is UP'; then
  echo "no SLURM cluster is up (tests/slurm/start_cluster.sh): skipped"
  exit 77
fi
rm -rf "$work" && mkdir -p "$work" && cd "$work"
job=
cleanup() {
  [[ -n $job ]] && scancel "$job" 2>/dev/null || true
  cd / && rm -rf "$work"
}
trap cleanup EXIT

cat >base.toml <<'TOML'
[system]
n = 100
phi = 0.5
[shear]
rate = 0.01
strain = 1.0
[output]
thermo_every = 0.01
checkpoint_every = 0.05
[analysis]
correlation_every = 0.0
TOML
cat >sweep.toml <<'TOML'
[sweep]
base = "base.toml"
replicas = 2
[sweep.grid]
"system.phi" = [0.5, 0.52]
[sweep.slurm]
partition = "debug"
time = "00:10:00"
signal_seconds = 30
TOML

t0=$SECONDS
"$densa" sweep sweep.toml --out local --jobs 2 >local.log
"$densa" collect local --out local.csv 2>/dev/null
echo "local sweep: $((SECONDS - t0)) s"

t0=$SECONDS
"$densa" sweep sweep.toml --out cluster --slurm | tee submit.log
job=$(tail -n 1 submit.log)
[[ $job =~ ^[0-9]+$ ]] || { echo "FAIL: no job id from densa sweep --slurm"; exit 1; }
# Task 0's run: stopped once it has written a checkpoint.
first=$(sed -n 's/^  .\(.*\).$/\1/p' cluster/slurm/array_1.sh | head -n 1)
for _ in $(seq 600); do
  [[ -f cluster/$first/checkpoint.bin ]] && break
  sleep 0.1
done
[[ -f cluster/$first/checkpoint.bin ]] || { echo "FAIL: $first wrote no checkpoint"; exit 1; }
# scancel may report an error although the signal went through (the task was requeued while it
# waited for the answer, or was still configuring): the task's output tells.
out=cluster/slurm/${job}_0.out
for attempt in $(seq 10); do
  scancel --batch --signal=TERM "${job}_0" 2>/dev/null || true
  for _ in $(seq 50); do
    grep -q "signal 15: stopping the run" "$out" 2>/dev/null && break 2
    sleep 0.1
  done
done
grep -q "signal 15: stopping the run" "$out" ||
  { echo "FAIL: task ${job}_0 did not get SIGTERM"; exit 1; }
echo "sent SIGTERM to task ${job}_0 ($first)"
for _ in $(seq 2400); do
  [[ -z $(squeue -h -j "$job" 2>/dev/null) ]] && break
  sleep 0.1
done
if [[ -n $(squeue -h -j "$job" 2>/dev/null) ]]; then
  echo "FAIL: job $job still queued after 4 minutes"
  squeue -r -j "$job"
  exit 1
fi
echo "SLURM sweep: $((SECONDS - t0)) s"
"$densa" collect cluster --out cluster.csv 2>/dev/null

fail=0
grep -q "scontrol requeue ${job}_0: exit 0" "cluster/slurm/${job}_0.out" ||
  { echo "FAIL: task ${job}_0 was not requeued"; fail=1; }
grep -q "densa resume $first" "cluster/$first/densa.log" ||
  { echo "FAIL: $first was not resumed from its checkpoint"; fail=1; }
if ! cmp -s local.csv cluster.csv; then
  echo "FAIL: the tables differ"
  diff local.csv cluster.csv | cut -c1-200
  fail=1
fi
if [[ $(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "status") c = i } NR > 1 && $c != "done"' cluster.csv | wc -l) != 0 ]]; then
  echo "FAIL: runs not done"
  fail=1
fi
for f in cluster/slurm/*.out; do echo "--- $f"; cat "$f"; done
((fail == 0)) && echo "the SLURM sweep's table equals the local one ($(($(wc -l <cluster.csv) - 1)) runs)"
exit $fail
