#!/usr/bin/env bash
# How dense the initial packing can be: for each N, volume fraction and seed, `densa run` to
# strain 0 (the packing alone) and the largest overlap it starts with (thermo.csv's first
# max_overlap, in a') or its refusal. The measurement behind engine/state/packing.hpp's
# max_packing_phi (docs/model.md, "Dynamics"):
#
#   bash bench/packing_limit.sh [DENSA] [N...]     # default build/densa, N = 500 1000
#
# PHIS and SEEDS in the environment change the lists (default 0.630 0.635 0.6375 0.640, 1..10).
# About 1 s per packing at N = 1000 on one core.
set -euo pipefail
densa=${1:-build/densa}
shift || true
sizes=("$@")
((${#sizes[@]})) || sizes=(500 1000)
read -r -a phis <<<"${PHIS:-0.630 0.635 0.6375 0.640}"
read -r -a seeds <<<"${SEEDS:-1 2 3 4 5 6 7 8 9 10}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
: >"$work/empty.toml"  # every key at its default but those set below
printf '%6s %7s %4s  %s\n' N phi seed "max overlap / a' (or the refusal)"
for n in "${sizes[@]}"; do
  for phi in "${phis[@]}"; do
    for seed in "${seeds[@]}"; do
      out=$work/run
      rm -rf "$out"
      if log=$(OMP_NUM_THREADS=1 "$densa" run "$work/empty.toml" --out "$out" --set system.n="$n" \
        --set system.phi="$phi" --set system.seed="$seed" --set shear.strain=0 \
        --set output.checkpoint_every=0 2>&1); then
        # The column named max_overlap of the strain-0 row.
        result=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; ++k) if ($k == "max_overlap") c = k }
                          NR == 2 { print $c }' "$out/thermo.csv")
      else
        result="refused: $(grep -o "jammed with overlaps of [^ ]* a'\|is above [0-9.]*" <<<"$log" | head -1)"
      fi
      printf '%6s %7s %4s  %s\n' "$n" "$phi" "$seed" "$result"
    done
  done
done
