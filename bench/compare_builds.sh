#!/usr/bin/env bash
# Is build B faster than build A? Runs the two `densa` binaries on the same states in paired
# trials, A then B, then B then A, and so on, and prints for each state the median of the
# trials' speed ratios B / A with their range:
#
#   bash bench/compare_builds.sh [-t THREADS] [-c CPU] [-r PAIRS] [-p PARTICLE_STEPS] \
#        OLD_DENSA NEW_DENSA STATE...
#
# STATE is anything `densa bench` takes: a checkpoint (the usual choice: every trial starts
# from the same particles) or a case name (contact, full). -t sets the threads (default 1);
# with 1 thread the trials are pinned to CPU -c (default: the first CPU this process may use),
# since a VM's vCPUs can differ in speed by 1.5x. -r is the number of pairs (default 12), -p
# the particle-steps per trial (default 4e6, about half a second here).
#
# Why pairs of short trials: on a shared or virtual machine the speed a core gives drifts by
# 10-30 % within minutes (docs/performance.md). Two long runs, one per build, compare two
# moments as much as two builds; two trials next to each other see nearly the same moment, so
# the median of many such ratios is the builds' difference (a build against itself reads 0.997
# and 0.999 with 12 pairs at N = 10^4 and 10^5: docs/performance.md, "Two builds against each
# other").
set -euo pipefail

threads=1 cpu= pairs=12 steps=4e6
usage() {
  sed -n '6,7p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
while getopts "t:c:r:p:h" opt; do
  case $opt in
    t) threads=$OPTARG ;;
    c) cpu=$OPTARG ;;
    r) pairs=$OPTARG ;;
    p) steps=$OPTARG ;;
    *) usage ;;
  esac
done
shift $((OPTIND - 1))
(($# >= 3)) || usage
old=$1 new=$2
shift 2
for bin in "$old" "$new"; do
  [[ -x $bin ]] || { echo "compare_builds: $bin is not an executable" >&2; exit 2; }
done
[[ $pairs =~ ^[1-9][0-9]*$ ]] || { echo "compare_builds: -r must be a positive integer" >&2; exit 2; }
# The first CPU of this process's affinity list ("pid N's current affinity list: 0-3,8").
[[ -n $cpu ]] || cpu=$(taskset -pc $$ | sed 's/.*: *//; s/[-,].*//')

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# One trial: particle-steps per second of `bin` on `state`.
trial() {
  local bin=$1 state=$2 json=$scratch/trial.json
  local cmd=("$bin" bench "$state" --threads "$threads" --particle-steps "$steps" --json "$json")
  if [[ $threads == 1 ]]; then cmd=(taskset -c "$cpu" "${cmd[@]}"); fi
  if ! "${cmd[@]}" >"$scratch/out.txt" 2>&1; then
    echo "compare_builds: this trial failed: ${cmd[*]}" >&2
    cat "$scratch/out.txt" >&2
    exit 1
  fi
  sed -n 's/.*"particle_steps_per_second": *\([0-9.eE+-]*\).*/\1/p' "$json"
}

echo "new: $new"
echo "old: $old"
echo "$threads thread(s)$([[ $threads == 1 ]] && echo ", pinned to CPU $cpu"), $pairs pairs of trials of $steps particle-steps"
for state in "$@"; do
  ratios=()
  for ((r = 1; r <= pairs; ++r)); do
    if ((r % 2)); then
      a=$(trial "$old" "$state")
      b=$(trial "$new" "$state")
    else
      b=$(trial "$new" "$state")
      a=$(trial "$old" "$state")
    fi
    ratios+=("$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.4f", b / a }')")
  done
  printf '%s\n' "${ratios[@]}" | sort -g | awk -v state="$state" '
    { r[NR] = $1 }
    END {
      median = NR % 2 ? r[(NR + 1) / 2] : (r[NR / 2] + r[NR / 2 + 1]) / 2
      printf "%s: new / old speed %.3f (median of %d pairs; range %.3f to %.3f)\n",
             state, median, NR, r[1], r[NR]
    }'
done
