#!/usr/bin/env python3
"""Flow curves of the shear-thickening models (docs/thickening.md): eta_r against sigma/sigma_0
from the `densa collect` table of a sweep through the repulsion's F_R0 (or the critical load F_CL)
at a fixed rate.

    flow_curve.py TABLE.csv [--plot OUT.png] [--small-radius A_S]

sigma_0 = F_0 / (6 pi a_s^2), the stress scale of Mari, Seto, Morris & Denn (J. Rheol. 58,
1693, 2014) with the force scale F_0 (the repulsion's amplitude F_R0, or F_CL for a table that
sweeps contact.critical_load and has no repulsion) and the small radius a_s, so that
sigma / sigma_0 = 6 pi a_s^2 sigma_xy / F_0. With F_0 swept at a fixed rate, each run is one
point of the curve. Prints one line per run (phi, F_0, sigma/sigma_0, eta_r and its error, its
contact, lubrication and repulsion parts, z and n_fc) and, with --plot, draws eta_r against
sigma/sigma_0 on log axes, one curve per phi (and C_a, F_a when the table varies them). A run
that is not `done`, or a table without the columns, is an error (exit 2).
"""
import argparse
import math
import sys

import pandas as pd

NEEDED = ("status", "system.phi", "sigma_xy_mean", "eta_r_mean", "eta_r_err")


def force_scale(table):
    """The column of the force scale F_0: repulsion.force, else contact.critical_load."""
    if "repulsion.force" in table.columns:
        return "repulsion.force"
    if "contact.critical_load" in table.columns:
        return "contact.critical_load"
    raise ValueError("the table has no column repulsion.force or contact.critical_load")


def flow_curve(table, small_radius=1.0):
    """The table with force_scale, the F_0 of each run, and sigma_over_sigma0 =
    6 pi a_s^2 sigma_xy / F_0, sorted by it within each state; ValueError for missing columns, a
    run not done or F_0 <= 0."""
    missing = [c for c in NEEDED if c not in table.columns]
    if missing:
        raise ValueError("the table has no column " + ", ".join(missing))
    not_done = table[table["status"] != "done"]
    if len(not_done):
        names = not_done["dir"] if "dir" in not_done.columns else not_done.index
        raise ValueError("runs not done: " + ", ".join(map(str, names)))
    scale = force_scale(table)
    if (table[scale] <= 0).any():
        raise ValueError(f"a run with {scale} <= 0 has no sigma_0")
    out = table.copy()
    out["force_scale"] = out[scale]
    out["sigma_over_sigma0"] = (6 * math.pi * small_radius**2 * out["sigma_xy_mean"]
                                / out["force_scale"])
    return out.sort_values(state_columns(out) + ["sigma_over_sigma0"]).reset_index(drop=True)


def state_columns(table):
    """The columns besides F_0 that tell the curves apart: phi, and C_a, F_a, tau_p, mu_p and
    the friction model where the table has them."""
    candidates = ["system.phi", "active.fraction", "active.force", "active.persistence",
                  "contact.friction", "contact.friction_model"]
    return [c for c in candidates if c in table.columns]


def describe(curve):
    """One text line per run."""
    cols = {"eta_r_contact_mean": "eta_c", "eta_r_hydro_mean": "eta_h",
            "eta_r_repulsion_mean": "eta_R", "z_mean": "z", "n_fc_mean": "n_fc"}
    lines = []
    for _, r in curve.iterrows():
        parts = [f"phi = {r['system.phi']:.3f}", f"F_0 = {r['force_scale']:.4g}",
                 f"sigma/sigma_0 = {r['sigma_over_sigma0']:.3g}",
                 f"eta_r = {r['eta_r_mean']:.4g} ± {r['eta_r_err']:.2g}"]
        parts += [f"{name} = {r[c]:.3g}" for c, name in cols.items() if c in curve.columns]
        lines.append(", ".join(parts))
    return "\n".join(lines)


def plot(curve, out):
    """eta_r against sigma/sigma_0, log-log, one curve per state, into out (and its .pdf)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    keys = state_columns(curve)
    for state, g in curve.groupby(keys[0] if len(keys) == 1 else keys):
        state = state if isinstance(state, tuple) else (state,)
        label = ", ".join(f"{k.split('.')[-1]} = {v}" for k, v in zip(keys, state)
                          if curve[k].nunique() > 1 or k == "system.phi")
        ax.errorbar(g["sigma_over_sigma0"], g["eta_r_mean"], yerr=g["eta_r_err"], marker="o",
                    capsize=2, label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\sigma/\sigma_0$, $\sigma_0 = F_0/(6\pi a_s^2)$")
    ax.set_ylabel(r"$\eta_r$")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    if str(out).endswith(".png"):
        fig.savefig(str(out)[:-4] + ".pdf")
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("table")
    ap.add_argument("--plot", help="write the figure here (PNG; a PDF beside it)")
    ap.add_argument("--small-radius", type=float, default=1.0, help="a_s (default 1)")
    a = ap.parse_args(argv)
    try:
        curve = flow_curve(pd.read_csv(a.table), a.small_radius)
    except (OSError, ValueError) as e:
        print(f"flow_curve.py: {a.table}: {e}", file=sys.stderr)
        return 2
    print(describe(curve))
    if a.plot:
        plot(curve, a.plot)
        print(a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
