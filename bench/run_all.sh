#!/usr/bin/env bash
# Every performance figure of docs/performance.md, from a build in ./build:
#   bash bench/run_all.sh [OUTDIR]
# 1. the issue's two cases (N = 1000, phi = 0.56, dt = 2e-3) with 1 and 2 threads;
# 2. the full model from N = 1e3 to 1e6 (cost per particle-step, 2-thread speed-up, peak RSS);
# 3. software prefetch forced on and off at N = 1e4 and 1e5 (is run.prefetch = auto right here?);
# 4. the Google Benchmark kernels (cell list, rebuild, step, stress, thermo, VTK write, render);
# 5. one thread pinned to each CPU in turn (taskset), N = 1e3 and 1e6 interleaved, from
#    checkpoints of bench/full_model.toml: the cost per particle-step from 1e3 to 1e6 on one
#    core, and what each core gives alone against the 2-thread run. A VM's vCPUs can differ in
#    speed by 1.5x (docs/performance.md), which unpinned 1-thread runs mix up.
# Run it on an otherwise idle machine; it takes about 20 minutes (each N = 1e6 packing alone
# takes 1.5).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
densa=${DENSA:-$here/build/densa}
micro=${MICROBENCH:-$here/build/bench/densa_microbench}
out=${1:-bench-results}
mkdir -p "$out"
echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
echo "== 1. the paper's system, contact+drag and full model"
"$densa" bench contact full --threads 1 2 --steps 3000 --json "$out/cases.json"
echo "== 2. size scaling of the full model"
for n in 1000 10000 100000 1000000; do
  steps=$((3000000 / n)); ((steps < 20)) && steps=20
  /usr/bin/time -f "   peak RSS %M KiB" "$densa" bench full --set system.n=$n --threads 1 2 \
    --steps "$steps" --warmup 5 --json "$out/full_n$n.json"
done
echo "== 3. software prefetch on and off, alternating in one process (N = 1e4 and 1e5)"
for n in 10000 100000; do
  "$densa" bench full --set system.n=$n --threads 1 --prefetch on off on off \
    --steps $((3000000 / n)) --warmup 5 --json "$out/prefetch_n$n.json"
done
echo "== 4. kernels"
"$micro" --benchmark_min_time=0.5 --benchmark_out="$out/microbench.json" --benchmark_out_format=json
echo "== 5. one thread on each CPU (taskset), N = 1e3 and 1e6 interleaved, then 2 threads"
for n in 1000 1000000; do
  "$densa" run "$here/bench/full_model.toml" --set system.n=$n --out "$out/state_n$n" >/dev/null
done
if command -v taskset >/dev/null; then
  for cpu in $(seq 0 $(($(nproc) - 1))); do
    for round in 1 2; do
      for n in 1000 1000000; do
        steps=$((3000000 / n)); ((steps < 20)) && steps=20
        echo "   cpu $cpu, N = $n:"
        taskset -c "$cpu" "$densa" bench "$out/state_n$n/checkpoint.bin" --threads 1 \
          --steps "$steps" --warmup 2 --json "$out/pinned_cpu${cpu}_n${n}_$round.json"
      done
    done
  done
else
  echo "   (taskset not found: install util-linux)"
fi
for n in 1000 1000000; do
  steps=$((3000000 / n)); ((steps < 20)) && steps=20
  "$densa" bench "$out/state_n$n/checkpoint.bin" --threads 2 --steps "$steps" --warmup 2 \
    --json "$out/two_threads_n$n.json"
done
