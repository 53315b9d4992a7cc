#!/usr/bin/env bash
# One command per figure of the paper (docs/paper.md): runs the sweeps of TARGET with
# `densa sweep` (or submits them to SLURM), collects each into a table, fits and plots.
#
#   examples/paper/reproduce.sh TARGET [--reduced] [--slurm] [--collect] [--plot-only]
#                               [--jobs J] [--threads T]
#
# TARGET: all, a figure (fig1 ... fig4, fig4a), a sweep (fig1fg, fig4_mu1, ...) or a panel
# (fig2b); `python3 -m densa_paper panels all` lists them. --reduced runs the _reduced sweep
# files (N = 1000, strain 2, coarser grids: minutes to half an hour each on 2 cores).
#   --slurm      submit with `densa sweep --slurm` and stop; rerun with --collect when done
#   --collect    no runs: collect the sweep directories as they are, then fit and plot
#   --plot-only  no densa at all: fit and plot the tables already in examples/paper/data
# Where things go (environment): DENSA (build/densa), RUNS (runs/paper: one directory per
# sweep), DATA (examples/paper/data: NAME.csv, and NAME/<run>/thermo.csv for Fig. 4(b)),
# FIGURES (docs/figures/paper, or docs/figures/paper/reduced with --reduced: PANEL.png,
# PANEL.pdf, and NAME.json the fits of the sweep's panels), PYTHON.
# `python3 -m densa_paper estimate examples/paper/sweeps/*_reduced.toml` says what a sweep costs.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
usage() { sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

target="" reduced=0 slurm=0 mode=run jobs=2 threads=1
while (($#)); do
  case "$1" in
    --reduced) reduced=1 ;;
    --slurm) slurm=1 ;;
    --collect) mode=collect ;;
    --plot-only) mode=plot ;;
    --jobs) jobs=${2:?--jobs needs a number}; shift ;;
    --threads) threads=${2:?--threads needs a number}; shift ;;
    -h|--help) usage ;;
    -*) echo "reproduce.sh: unknown option '$1'" >&2; usage ;;
    *) [[ -z $target ]] || { echo "reproduce.sh: one TARGET only ('$target', '$1')" >&2; exit 2; }
       target=$1 ;;
  esac
  shift
done
[[ -n $target ]] || usage

suffix=""; ((reduced)) && suffix="_reduced"
densa=${DENSA:-$repo/build/densa}
runs=${RUNS:-$repo/runs/paper}
data=${DATA:-$here/data}
figures=${FIGURES:-$repo/docs/figures/paper$( ((reduced)) && echo /reduced)}

# A python3 with numpy, scipy, pandas and matplotlib (another python3 may come first on PATH).
python=""
for p in ${PYTHON:-} python3 /usr/bin/python3; do
  if "$p" -c 'import numpy, scipy, pandas, matplotlib' 2>/dev/null; then python=$p; break; fi
done
[[ -n $python ]] || { echo "reproduce.sh: no python3 with numpy, scipy, pandas and matplotlib" \
  "(bash .ci/install-deps.sh installs them)" >&2; exit 2; }
paper() { PYTHONPATH="$here${PYTHONPATH:+:$PYTHONPATH}" "$python" -m densa_paper "$@"; }

listing=$(paper panels "$target") || exit 2
sweeps=$(awk '{print $2}' <<<"$listing" | awk '!seen[$0]++')
if [[ $mode != plot ]]; then
  [[ -x $densa ]] || { echo "reproduce.sh: no densa binary at $densa (set DENSA)" >&2; exit 2; }
fi
mkdir -p "$data" "$figures"

for sweep in $sweeps; do
  name=$sweep$suffix
  file=$here/sweeps/$name.toml
  out=$runs/$name
  table=$data/$name.csv
  if [[ $mode == run ]]; then
    if ((slurm)); then
      "$densa" sweep "$file" --out "$out" --threads "$threads" --slurm
      echo "$name: submitted; when its jobs have finished: $0 $target$( ((reduced)) && echo ' --reduced') --collect"
      continue
    fi
    echo "== $name: densa sweep $file --jobs $jobs --threads $threads"
    start=$SECONDS
    rc=0
    "$densa" sweep "$file" --out "$out" --jobs "$jobs" --threads "$threads" || rc=$?
    # Bad input stops here; runs that failed physically are in the table as failed.
    ((rc == 2)) && { echo "reproduce.sh: densa sweep refused $file" >&2; exit 2; }
    ((rc == 0)) || echo "$name: densa sweep exited with $rc; collecting what finished" >&2
    printf '%s,%d,%s,%s,%d,%d\n' "$name" $((SECONDS - start)) "$(date -u +%FT%TZ)" \
      "$(hostname)" "$jobs" "$threads" >> "$data/timings.csv"
  fi
  if [[ $mode != plot ]]; then
    [[ -d $out ]] || { echo "reproduce.sh: no sweep directory $out to collect" >&2; exit 2; }
    "$densa" collect "$out" --out "$table"
    # Panels drawn from each run's thermo.csv keep a copy next to the table.
    if grep -q " $sweep runs$" <<<"$listing"; then
      for run in "$out"/*/; do
        [[ -f $run/thermo.csv ]] || continue
        mkdir -p "$data/$name/$(basename "$run")"
        cp "$run/thermo.csv" "$data/$name/$(basename "$run")/thermo.csv"
      done
    fi
  fi
  [[ -f $table ]] || { echo "reproduce.sh: no table $table (run without --plot-only)" >&2; exit 2; }
  panels=$(awk -v s="$sweep" '$2 == s {print $1}' <<<"$listing" | paste -sd,)
  paper plot "$panels" "$table" --out "$figures" --runs "$out"
  paper fit "$panels" "$table" --json "$figures/$name.json" --runs "$out"
done
