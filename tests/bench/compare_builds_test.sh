#!/bin/sh
# bench/compare_builds.sh: a build against itself gives one ratio line per state, and bad
# arguments stop it with exit code 2 before any trial.
# usage: compare_builds_test.sh SCRIPT DENSA
set -u
script=$1 densa=$2
out=$(bash "$script" -r 2 -p 2e4 "$densa" "$densa" contact 2>&1) || {
  echo "FAIL: the comparison exited with $?: $out"; exit 1; }
line=$(printf '%s\n' "$out" | grep '^contact: new / old speed ') || {
  echo "FAIL: no ratio line for the state 'contact' in: $out"; exit 1; }
# A ratio is a positive number. Its value is not judged: the trials are a few milliseconds of
# wall clock, which another process on the machine can stretch tenfold.
printf '%s\n' "$line" | awk '{ r = $6 + 0; exit !(r > 0) }' || {
  echo "FAIL: the ratio is not a positive number: $line"; exit 1; }
printf '%s\n' "$line" | grep -q '(median of 2 pairs; range ' || {
  echo "FAIL: the line does not say how many pairs: $line"; exit 1; }
bash "$script" -r 0 "$densa" "$densa" contact >/dev/null 2>&1
[ $? -eq 2 ] || { echo "FAIL: -r 0 did not exit with 2"; exit 1; }
bash "$script" "$densa" /nonexistent/densa contact >/dev/null 2>&1
[ $? -eq 2 ] || { echo "FAIL: a missing binary did not exit with 2"; exit 1; }
bash "$script" "$densa" "$densa" >/dev/null 2>&1
[ $? -eq 2 ] || { echo "FAIL: no state did not exit with 2"; exit 1; }
bash "$script" -r 1 -p 2e4 "$densa" "$densa" /nonexistent.bin >/dev/null 2>&1
[ $? -eq 1 ] || { echo "FAIL: a failing trial did not exit with 1"; exit 1; }
echo "ok"
