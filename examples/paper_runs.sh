#!/usr/bin/env bash
# Runs the state points of examples/paper_states.txt (or the file given) with
# examples/passive.toml as the base, JOBS at a time with one thread each, into runs/NAME, then
# prints a table of the steady-state results from each summary.json.
#   usage: examples/paper_runs.sh [STATES_FILE] [JOBS]     (env DENSA: the densa binary)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
states=${1:-$here/paper_states.txt}
jobs=${2:-2}
densa=${DENSA:-$here/../build/densa}
mkdir -p runs
grep -v '^#' "$states" | grep -v '^\s*$' | while read -r name overrides; do
  sets=""
  for o in $overrides; do sets="$sets --set $o"; done
  echo "$densa run $here/passive.toml --threads 1 --out runs/$name $sets > runs/$name.log 2>&1"
done | xargs -P "$jobs" -I{} bash -c '{}' || true
"$here/summary_table.py" runs/*/summary.json
