#!/bin/sh
# The force pass's software prefetches are in the object code, and its per-pair code is inlined. GCC treats __builtin_prefetch as
# free of side effects and may delete a call to a helper made only of them (engine/parallel/prefetch.hpp):
# the batched pair loop then has no prefetch, which no timing shows as a failure.
# usage: prefetch_emitted_test.sh OBJDUMP FILE   (FILE: the engine library or the densa binary)
set -eu
objdump=$1
file=$2
listing=$("$objdump" -d --no-show-raw-insn -C "$file")

# Prefetch instructions in the functions whose header contains $1 (lambdas inside them count).
count() {
  printf '%s\n' "$listing" | awk -v fn="$1" '
    /^[0-9a-f]+ <.*>:$/ { inside = index($0, fn) > 0 }
    inside && /prefetch(t0|t1|t2|nta|w)[[:space:]]/ { n++ }
    END { print n + 0 }'
}

status=0
# expect FUNCTION MINIMUM WHAT
expect() {
  n=$(count "$1")
  if [ "$n" -lt "$2" ]; then
    echo "FAIL: $1 has $n prefetch instructions, expected at least $2 ($3)"
    status=1
  else
    echo "ok: $1 has $n prefetch instructions ($3)"
  fi
}
# lubrication: far segments 64 pairs ahead (position, velocity, spin, type, both sum lines) and
# each batch's velocity, spin and sum lines at its first stage, with the next batch's partner
# positions and types (14 and 8 without those)
# (the third template argument is the repulsion: each variant prefetches the same)
for rep in false true; do
  expect "ForceCompute::pair_pass<true, false, $rep>(" 16 'far segments and batches'
  # the same on a detail step, without the sums
  expect "ForceCompute::pair_pass<true, true, $rep>(" 10 'far segments and batches, detail'
  # contact only, one pair at a time
  expect "ForceCompute::pair_pass<false, false, $rep>(" 6 'contact-only loop'
done
# the particle pass's pair records (observed steps, and the cut particles' remote records), in
# a team the velocity, spin and both sum lines for writing (prefetch_shared_lines), and its own
# fields 8 particles ahead (prefetch_particle_lines; 8 without those)
expect 'ForceCompute::particle_pass(' 12 'pair records, shared lines and own fields'
# the drift's positions for writing (engine/force_pass/drift.cpp)
expect 'Drift::run(' 1 'drift'
# The pair loop's per-pair members (PairLoop, engine/force_pass/pair_pass.cpp) are inlined into
# the pass: an out-of-line one is a function of its own in the listing (GCC had made `interact`
# one, called for every pair in range: 0.10-0.13 of the pair pass's time, docs/performance.md,
# "The pair pass").
outlined_pattern='^[0-9a-f]* <.*(PairLoop<|ForceCompute::pair_pass<.*\{lambda)'
outlined=$(printf '%s\n' "$listing" | grep -Ec "$outlined_pattern" || true)
if [ "$outlined" -ne 0 ]; then
  echo "FAIL: $outlined members of the pair loop are functions of their own:"
  printf '%s\n' "$listing" | grep -E "$outlined_pattern" | cut -c1-200
  status=1
else
  echo "ok: the pair loop's members are inlined"
fi
exit $status
