#!/usr/bin/env bash
# The rate-independence check (docs/model.md "Rate independence"): in the overdamped, hard-sphere
# regime (rate << eta_f/(rho a^2) and rate << sqrt(k_n/(rho a^3))) eta_r depends neither on the
# shear rate nor on the time step. Runs N = 500 at phi = 0.50, mu_p = 1 (examples/passive.toml
# otherwise) to strain 2 with the steady window [1, 2], three times from the same packing:
#   rate 1e-3, dt 2e-3 (the default step)   rate 5e-4, dt 2e-3   rate 1e-3, dt 1e-3
# (the last two take twice the steps), and prints eta_r and eta_r_contact of each with their
# standard errors and the differences from the first in units of the combined error.
# usage: examples/rate_independence.sh [OUTDIR]   (env DENSA: the densa binary)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
densa=${DENSA:-$here/../build/densa}
out=${1:-runs/rate}
mkdir -p "$out"
common=(--set system.n=500 --set system.phi=0.50 --set shear.strain=2.0
        --set analysis.steady_start=1.0 --set output.vtk_every=0 --set output.render_every=0
        --threads 1)
# A rerun replaces the runs of an earlier one, where densa refuses to write over a run unless told.
if "$densa" run --help 2>&1 | grep -q -- --overwrite; then common+=(--overwrite); fi
run() {  # NAME RATE DT
  "$densa" run "$here/passive.toml" "${common[@]}" --set shear.rate="$2" --set run.dt="$3" \
    --out "$out/$1" > "$out/$1.log" 2>&1
}
run rate_1e-3 1e-3 2e-3 &
run rate_5e-4 5e-4 2e-3 &
run dt_1e-3 1e-3 1e-3 &
wait
python3 - "$out" <<'PY'
import json
import math
import sys

out = sys.argv[1]
runs = [("rate_1e-3", "rate 1e-3, dt 2e-3"), ("rate_5e-4", "rate 5e-4, dt 2e-3"),
        ("dt_1e-3", "rate 1e-3, dt 1e-3")]
steady = {name: json.load(open(f"{out}/{name}/summary.json"))["steady"] for name, _ in runs}
for key in ("eta_r", "eta_r_contact"):
    ref = steady[runs[0][0]][key]
    for name, label in runs:
        v = steady[name][key]
        if v["mean"] is None or v["err"] is None:
            print(f"{key:<14} {label}: no steady-state value with an error bar ({v})")
            continue
        flag = "" if v["plateau"] else " (an error without plateau: a lower bound)"
        line = f"{key:<14} {label}: {v['mean']:.4g} +- {v['err']:.2g}{flag}"
        if name != runs[0][0] and ref["mean"] is not None and ref["err"] is not None:
            d = (v["mean"] - ref["mean"]) / math.hypot(v["err"], ref["err"])
            line += f"   difference from the first = {d:+.2f} combined standard errors"
        print(line)
PY
