#!/usr/bin/env bash
# Every performance figure of docs/performance.md, from a build in ./build:
#   bash bench/run_all.sh [OUTDIR]
# 1. the issue's two cases (N = 1000, phi = 0.56, dt = 2e-3) with 1 and 2 threads;
# 2. the full model from N = 1e3 to 1e6 (cost per particle-step, 2-thread speed-up, peak RSS);
# 3. software prefetch forced on and off at N = 1e4 and 1e5 (is run.prefetch = auto right here?);
# 4. the Google Benchmark kernels (cell list, rebuild, step, stress, thermo, VTK write, render);
# 5. pinned runs (taskset) from checkpoints of bench/full_model.toml: at N = 1e4, 1e5 and 1e6,
#    1 thread on CPU 0, 1 thread on CPU 1 and 2 threads on both, one after the other (2 threads
#    against each CPU alone and against their sum); and 1e3 / 1e6 / 1e3 on each CPU (the cost
#    per particle-step from 1e3 to 1e6 on one core). A VM's vCPUs can differ in speed by 1.5x
#    (docs/performance.md), which unpinned 1-thread runs mix up.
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
echo "== 5. pinned (taskset): 1 thread on CPU 0, on CPU 1, 2 threads on both; two rounds"
for n in 1000 10000 100000 1000000; do
  "$densa" run "$here/bench/full_model.toml" --set system.n=$n --out "$out/state_n$n" >/dev/null
done
# particle-steps/s of one `densa bench` of a checkpoint (the row of the table it prints)
rate() { awk '$1 ~ /kpoint/ {print $7}'; }
# run CPUS THREADS LABEL: the state at N = $n, $steps steps, pinned to CPUS
run() {
  taskset -c "$1" "$densa" bench "$out/state_n$n/checkpoint.bin" --threads "$2" \
    --steps "$steps" --warmup 2 --json "$out/pinned_$3_n${n}_$round.json" | rate
}
# one N STEPS LABEL: 1 thread on CPU $cpu
one() {
  taskset -c "$cpu" "$densa" bench "$out/state_n$1/checkpoint.bin" --threads 1 \
    --steps "$2" --warmup 2 --json "$out/flat_cpu${cpu}_n$1_${round}_$3.json" | rate
}
if command -v taskset >/dev/null && (($(nproc) >= 2)); then
  for round in 1 2; do
    for n in 10000 100000 1000000; do
      steps=$((3000000 / n)); ((steps < 20)) && steps=20
      c0=$(run 0 1 cpu0)
      c1=$(run 1 1 cpu1)
      t2=$(run 0,1 2 both)
      echo "$n $c0 $c1 $t2" | awk '{printf "   round '"$round"', N = %s: CPU 0 %s, CPU 1 %s, 2 threads %s" \
        "  (2 threads / CPU 0 %.2f, / CPU 1 %.2f, / sum %.2f)\n", $1, $2, $3, $4, $4/$2, $4/$3, $4/($2+$3)}'
    done
    # The cost per particle-step from 1e3 to 1e6 on one core: 1e3, 1e6, 1e3 on the same CPU.
    for cpu in 0 1; do
      x=$(one 1000 3000 a)
      y=$(one 1000000 20 b)
      z=$(one 1000 3000 c)
      echo "$x $y $z" | awk '{printf "   round '"$round"', CPU '"$cpu"': N = 1e3 %s, 1e6 %s, 1e3 %s" \
        "  (1e6 / 1e3 %.3f)\n", $1, $2, $3, $2 / (($1 + $3) / 2)}'
    done
  done
else
  echo "   (needs taskset, from util-linux, and 2 CPUs)"
fi
