#!/usr/bin/env bash
# Every performance figure of docs/performance.md, from a build in ./build:
#   bash bench/run_all.sh [OUTDIR]
# 1. the two reference cases, contact and full (N = 1000, phi = 0.56, dt = 2e-3), 1 and 2 threads;
# 2. the full model from N = 1e3 to 1e6 (cost per particle-step, 2-thread speed-up, peak RSS);
# 3. software prefetch forced on and off at N = 1e4 and 1e5 (is run.prefetch = auto right here?);
# 4. the Google Benchmark kernels (cell list, rebuild, step, stress, thermo, VTK write, render);
# 5. checkpoints of bench/full_model.toml at N = 1e3, 1e4, 1e5 and 1e6, in one process, six
#    rounds: each state with 1 thread pinned on CPU 0, on CPU 1, and 2 threads on both
#    (`densa bench --per-cpu --rounds`). Its summary takes the ratios inside each round: the
#    cost per particle-step against N on one core, and 2 threads against the two CPUs alone.
#    A VM's vCPUs can differ in speed by 1.5x and change within minutes (docs/performance.md),
#    which separate or unpinned runs mix up.
# Run it on an otherwise idle machine; it takes about 8 minutes (7.4 on the 2-vCPU machine of
# docs/performance.md; each N = 1e6 packing alone takes about a minute).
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
echo "== 5. pinned rounds in one process: 1 thread on each CPU, 2 threads on both, N = 1e3 to 1e6"
for n in 1000 10000 100000 1000000; do
  "$densa" run "$here/bench/full_model.toml" --set system.n=$n --out "$out/state_n$n" --overwrite \
    >/dev/null
done
# Six rounds through the four states; in each, every state runs 1.5e7 particle-steps with
# 1 thread pinned to each CPU, then with 2 threads (a VM's phases last minutes: shorter entries
# in more rounds leave the medians less to one phase, in the time of three rounds of 3e7). The
# summary's ratios are taken inside each round: "/ first case" on a pinned 1-thread row is the
# cost per particle-step of N = 1e3 over that of its N on the same CPU; "/ 1 thread" on a
# 2-thread row is 2 threads over the mean of the two pinned CPUs alone (2.0 would be perfect).
if (($(nproc) >= 2)); then
  "$densa" bench "$out"/state_n{1000,10000,100000,1000000}/checkpoint.bin --threads 1 2 \
    --per-cpu --rounds 6 --particle-steps 1.5e7 --json "$out/rounds.json"
else
  echo "   (needs 2 CPUs)"
fi
