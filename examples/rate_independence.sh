#!/usr/bin/env bash
# The rate-independence check of SPEC §1: in the rate-independent regime (rate << eta_f/(rho a^2)
# and << sqrt(k_n/(rho a^3))) eta_r must not change with the shear rate. Runs N = 500 at
# phi = 0.50, mu_p = 1 to strain 2 at rate 1e-3 and 5e-4 (twice the steps), steady window
# [1, 2], and prints both eta_r with their errors and the difference in units of the combined
# error.  usage: examples/rate_independence.sh [OUTDIR]   (env DENSA: the densa binary)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
densa=${DENSA:-$here/../build/densa}
out=${1:-runs/rate}
mkdir -p "$out"
common=(--set system.n=500 --set system.phi=0.50 --set shear.strain=2.0
        --set analysis.steady_start=1.0 --set output.vtk_every=0 --set output.render_every=0)
"$densa" run "$here/passive.toml" "${common[@]}" --set shear.rate=1e-3 --threads 1 --out "$out/rate_1e-3" > "$out/rate_1e-3.log" 2>&1 &
"$densa" run "$here/passive.toml" "${common[@]}" --set shear.rate=5e-4 --threads 1 --out "$out/rate_5e-4" > "$out/rate_5e-4.log" 2>&1 &
wait
python3 - "$out" <<'PY'
import json, math, sys
out = sys.argv[1]
a = json.load(open(f"{out}/rate_1e-3/summary.json"))["steady"]["eta_r"]
b = json.load(open(f"{out}/rate_5e-4/summary.json"))["steady"]["eta_r"]
if None in (a["mean"], b["mean"], a["err"], b["err"]):
    sys.exit(f"no steady-state eta_r with an error bar to compare: {a} / {b}")
flag = "" if a["plateau"] and b["plateau"] else "  (an error without plateau: a lower bound)"
d = (a["mean"] - b["mean"]) / math.hypot(a["err"], b["err"])
print(f"rate 1e-3: eta_r = {a['mean']:.4g} +- {a['err']:.2g}   rate 5e-4: eta_r = {b['mean']:.4g} +- {b['err']:.2g}"
      f"   difference = {d:+.2f} combined standard errors{flag}")
PY
