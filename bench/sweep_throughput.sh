#!/usr/bin/env bash
# The throughput of `densa sweep` on this machine (docs/sweeps.md, "How many processes, how many
# threads"): four N = 1000 runs of the paper's passive state (examples/passive.toml; φ = 0.54
# and 0.56, two seeds each, to strain STRAIN with a checkpoint every 0.05) as J × T = 2 × 1 (two
# 1-thread runs side by side) and 1 × 2 (one 2-thread run at a time), ROUNDS times in turn.
# Per sweep: state points per hour, aggregate particle-steps/s (every run's steps × N over the
# sweep's wall time), and the sweep machinery's overhead: the slots' idle time between runs
# ((J × wall − Σ each run's process time) / runs) and the sweep process's own CPU time.
#   usage: bench/sweep_throughput.sh [DENSA] [OUTDIR] [STRAIN] [ROUNDS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
densa=${1:-$here/../build/densa}
out=${2:-/tmp/densa-sweep-throughput}
strain=${3:-0.2}
rounds=${4:-2}
densa=$(cd "$(dirname "$densa")" && pwd)/$(basename "$densa")
mkdir -p "$out"
cp "$here/../examples/passive.toml" "$out/base.toml"
cat >"$out/sweep.toml" <<TOML
[sweep]
base = "base.toml"
replicas = 2
[sweep.set]
"shear.strain" = $strain
"output.vtk_every" = 0.0
"output.render_every" = 0.0
"output.checkpoint_every" = 0.05
"analysis.steady_start" = -1.0
[sweep.grid]
"system.phi" = [0.54, 0.56]
TOML

report() {  # DIR J T WALL LOG
  python3 - "$@" <<'PY'
import json, os, re, sys
d, jobs, threads, wall, log = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
runs = json.load(open(os.path.join(d, "sweep.json")))["runs"]
steps = busy = 0.0
for r in runs:
    s = json.load(open(os.path.join(d, r["dir"], "summary.json")))
    assert s["status"] == "completed", r["dir"]
    steps += s["timings"]["steps"] * s["config"]["system"]["n"]
    busy += json.load(open(os.path.join(d, r["dir"], "exit.json")))["seconds"]
cpu = re.search(r"own CPU time ([0-9.]+) s", open(log).read()).group(1)
n = len(runs)
print(f"{jobs} x {threads}: {n} runs in {wall:.1f} s: {3600 * n / wall:.1f} state points/hour, "
      f"{steps / wall:.4g} particle-steps/s; idle per run {(jobs * wall - busy) / n:.3f} s, "
      f"sweep CPU {cpu} s")
PY
}

for round in $(seq "$rounds"); do
  if ((round % 2)); then order="2x1 1x2"; else order="1x2 2x1"; fi
  for jt in $order; do
    j=${jt%x*} t=${jt#*x}
    dir=$out/sweep_${jt}_$round
    rm -rf "$dir"
    start=$(date +%s.%N)
    "$densa" sweep "$out/sweep.toml" --out "$dir" --jobs "$j" --threads "$t" >"$dir.log" 2>&1
    end=$(date +%s.%N)
    echo -n "round $round: "
    report "$dir" "$j" "$t" "$(python3 -c "print($end - $start)")" "$dir.log"
  done
done
