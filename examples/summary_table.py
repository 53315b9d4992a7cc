#!/usr/bin/env python3
"""Prints the steady-state table of one or more densa summary.json files.

A quantity without data reads "n/a"; an error bar whose blocking analysis reached no plateau
(a lower bound: the window is too short for the correlation) is marked "*".
"""
import json
import sys

QUANTITIES = ["eta_r", "eta_r_contact", "eta_r_hydro", "pressure", "mu", "J", "z", "n_fc", "z_nonsliding",
              "theta_s"]


def cell(steady, q):
    """mean ± err, or n/a for a quantity without data (or that an older densa's summary lacks)."""
    e = steady.get(q)
    if e is None or e["mean"] is None:
        return f"{'n/a':>20s}"
    err = "n/a" if e["err"] is None else f"{e['err']:.2g}" + ("" if e.get("plateau", True) else "*")
    return f"{e['mean']:>11.4g} ± {err:<6s}"


def main(paths):
    print(f"{'run':28s} {'window':>11s} " + " ".join(f"{q:>20s}" for q in QUANTITIES) + f" {'xi':>7s}")
    for path in paths:
        with open(path) as f:
            s = json.load(f)
        st = s["steady"]
        w = st["eta_r"]["window"]
        window = "no window" if w is None else f"[{w[0]:.2g}, {w[1]:.2g}]"
        name = path.split("/")[-2] if "/" in path else path
        cells = " ".join(cell(st, q) for q in QUANTITIES)
        xi = s.get("velocity_correlation", {}).get("xi")
        xi = "n/a" if xi is None else f"{xi:.3g}"
        print(f"{name:28s} {window:>11s} {cells} {xi:>7s}   {s.get('status', '')[:40]}")
    print("* no plateau of the blocking error: a lower bound (docs/model.md, steady-state statistics)")


if __name__ == "__main__":
    main(sys.argv[1:])
