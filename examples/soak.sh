#!/usr/bin/env bash
# Soak test (docs/reliability.md; not in CI; ~1e6 steps, tens of minutes on one core):
#
#   examples/soak.sh [DENSA_BINARY [OUT_DIR]]        default: build/densa, out/soak
#
# Runs examples/soak.toml, samples the process's resident memory (VmRSS in /proc/PID/status)
# every SOAK_SAMPLE_SECONDS, and afterwards checks, from OUT_DIR/thermo.csv and rss.csv:
#   - the run completed (exit 0, summary.json status "completed") and took at least
#     SOAK_MIN_STEPS steps (default 1e6);
#   - no NaN or infinity in any thermo column;
#   - max_overlap stays below SOAK_MAX_OVERLAP (default 0.05, in units of a');
#   - the non-affine momentum per unit mass, |sum m (u - rate y x)| / sum m, stays below
#     SOAK_MAX_MOMENTUM (default 0.05; the active forces' random net push keeps it ~1e-2 at
#     most, a leak across the Lees-Edwards boundary would make it grow without bound);
#   - memory is flat: after the first SOAK_WARMUP_SECONDS (60) the RSS stays within
#     SOAK_RSS_TOLERANCE (0.10) of its first value then.
# Prints the figures and exits non-zero if an invariant fails. Extra arguments for
# `densa run` can go in SOAK_ARGS; a short try:
#   SOAK_ARGS="--set shear.strain=0.02" SOAK_MIN_STEPS=1e4 examples/soak.sh build/densa /tmp/s
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
densa=${1:-$here/../build/densa}
out=${2:-out/soak}
threads=${SOAK_THREADS:-1}
interval=${SOAK_SAMPLE_SECONDS:-10}

rm -rf "$out"
mkdir -p "$out"
echo "soak: $densa run $here/soak.toml --out $out --threads $threads ${SOAK_ARGS:-}"
# shellcheck disable=SC2086
"$densa" run "$here/soak.toml" --out "$out" --threads "$threads" ${SOAK_ARGS:-} \
  >"$out/console.txt" 2>&1 &  # densa keeps its own copy in $out/log.txt
pid=$!
start=$(date +%s)
echo "elapsed_s,rss_kb" >"$out/rss.csv"
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null)
  [[ -n "$rss" ]] && echo "$(($(date +%s) - start)),$rss" >>"$out/rss.csv"
  sleep "$interval"
done
wait "$pid"
rc=$?
echo "soak: densa exited with $rc after $(($(date +%s) - start)) s"

python3 - "$out" "$rc" <<'PY'
import csv, json, math, os, sys

out, rc = sys.argv[1], int(sys.argv[2])
env = lambda k, d: float(os.environ.get(k, d))
tol_overlap = env("SOAK_MAX_OVERLAP", 0.05)
tol_momentum = env("SOAK_MAX_MOMENTUM", 0.05)
tol_rss = env("SOAK_RSS_TOLERANCE", 0.10)
warmup = env("SOAK_WARMUP_SECONDS", 60)
failures = []

def check(ok, what):
    print(("  ok    " if ok else "  FAIL  ") + what)
    if not ok:
        failures.append(what)

with open(os.path.join(out, "thermo.csv")) as f:
    rows = list(csv.DictReader(f))
try:
    summary = json.load(open(os.path.join(out, "summary.json")))
except (OSError, ValueError):
    summary = {}
t = summary.get("timings", {})
print(f"soak figures ({out}):")
print(f"  steps {t.get('steps')}, {len(rows)} thermo rows to strain "
      f"{rows[-1]['strain'] if rows else '-'}, loop {t.get('loop_seconds', 0):.0f} s, "
      f"{t.get('steps_per_second', 0):.0f} steps/s, {t.get('neighbor_builds')} neighbour builds")
check(rc == 0 and summary.get("status") == "completed",
      f"run completed (exit {rc}, status {summary.get('status')!r})")
min_steps = env("SOAK_MIN_STEPS", 1e6)
check((t.get("steps") or 0) >= min_steps, f"at least {min_steps:.0f} steps ({t.get('steps')})")
bad = [(r["strain"], k) for r in rows for k, v in r.items() if not math.isfinite(float(v))]
check(not bad, f"no NaN or infinity in thermo.csv ({len(bad)} bad values"
      + (f", first at strain {bad[0][0]} in {bad[0][1]})" if bad else ")"))
ovl = [float(r["max_overlap"]) for r in rows]
check(bool(ovl) and max(ovl) < tol_overlap,
      f"max_overlap below {tol_overlap}: max {max(ovl, default=float('nan')):.4g}, "
      f"mean {sum(ovl) / max(len(ovl), 1):.4g}")
mom = [float(r["nonaffine_momentum"]) for r in rows]
q = max(len(mom) // 4, 1)
first, last = sum(mom[:q]) / q, sum(mom[-q:]) / q
check(bool(mom) and max(mom) < tol_momentum,
      f"non-affine momentum bounded: max {max(mom, default=float('nan')):.4g} "
      f"(< {tol_momentum}); mean over the first quarter {first:.4g}, last quarter {last:.4g}")
for k in ("eta_r", "pressure"):
    v = [float(r[k]) for r in rows[len(rows) // 2:]]
    if v:
        print(f"  info  {k} over the second half: mean {sum(v) / len(v):.5g}, "
              f"min {min(v):.5g}, max {max(v):.5g}")
with open(os.path.join(out, "rss.csv")) as f:
    rss = [(float(r["elapsed_s"]), float(r["rss_kb"])) for r in csv.DictReader(f)]
late = [kb for s, kb in rss if s >= warmup]
if len(late) >= 2:
    drift = max(late) / late[0] - 1.0
    check(max(late) <= (1 + tol_rss) * late[0] and min(late) >= (1 - tol_rss) * late[0],
          f"memory flat after {warmup:.0f} s: RSS {late[0] / 1024:.1f} MiB then, "
          f"min {min(late) / 1024:.1f}, max {max(late) / 1024:.1f} MiB "
          f"({100 * drift:+.1f} %, {len(late)} samples)")
else:
    print(f"  skip  memory: the run was shorter than {warmup:.0f} s + 2 samples")
print("soak: PASSED" if not failures else f"soak: FAILED ({len(failures)} invariant(s))")
sys.exit(1 if failures else 0)
PY
