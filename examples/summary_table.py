#!/usr/bin/env python3
"""Prints the steady-state table of one or more densa summary.json files."""
import json
import sys

QUANTITIES = ["eta_r", "eta_r_contact", "eta_r_hydro", "pressure", "mu", "J", "z", "n_fc", "z_nonsliding",
              "theta_s"]


def cell(steady, q):
    """mean ± err, or n/a for a quantity the summary does not have (an older densa's)."""
    if q not in steady or steady[q]["mean"] is None:
        return f"{'n/a':>20s}"
    err = steady[q]["err"]
    return f"{steady[q]['mean']:>11.4g} ± " + (f"{err:<6.2g}" if err is not None else f"{'n/a':<6s}")


def main(paths):
    print(f"{'run':28s} {'window':>11s} " + " ".join(f"{q:>20s}" for q in QUANTITIES) + f" {'xi':>7s}")
    for path in paths:
        with open(path) as f:
            s = json.load(f)
        st = s["steady"]
        w = st["eta_r"]["window"]
        name = path.split("/")[-2] if "/" in path else path
        cells = " ".join(cell(st, q) for q in QUANTITIES)
        xi = s.get("velocity_correlation", {}).get("xi", 0.0)
        print(f"{name:28s} [{w[0]:.2g}, {w[1]:.2g}] {cells} {xi:7.3g}   {s.get('status', '')[:40]}")


if __name__ == "__main__":
    main(sys.argv[1:])
