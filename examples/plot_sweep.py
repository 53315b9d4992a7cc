#!/usr/bin/env python3
"""Plots one quantity of a sweep against one varied key, a line per value of the others.

usage: examples/plot_sweep.py TABLE.csv --x active.force [--y eta_r] [--logx] [--out plot.png]

TABLE.csv is `densa collect DIR --by-state` (or without --by-state: then every run is a point
and the error bars are the runs' own block errors). docs/sweeps.md shows the whole path.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("table")
    ap.add_argument("--x", required=True, help="varied key on the x axis, e.g. active.force")
    ap.add_argument("--y", default="eta_r", help="quantity (its _mean and _err columns)")
    ap.add_argument("--logx", action="store_true")
    ap.add_argument("--logy", action="store_true")
    ap.add_argument("--out", default="sweep.png")
    a = ap.parse_args()

    df = pd.read_csv(a.table)
    if "status" in df.columns:
        df = df[df["status"] == "done"]
    first = [c for c in df.columns if c.endswith("_mean")][0]
    keys = list(df.columns[: df.columns.get_loc(first)])
    others = [k for k in keys if "." in k and k != a.x]
    fig, ax = plt.subplots(figsize=(5, 4))
    groups = df.groupby(others if len(others) > 1 else others[0]) if others else [((), df)]
    for values, g in groups:
        values = values if isinstance(values, tuple) else (values,)
        label = ", ".join(f"{k} = {v}" for k, v in zip(others, values))
        g = g.sort_values(a.x)
        ax.errorbar(g[a.x], g[f"{a.y}_mean"], yerr=g[f"{a.y}_err"], marker="o", capsize=3,
                    label=label or None)
    ax.set_xlabel(a.x)
    ax.set_ylabel(a.y)
    if a.logx:
        ax.set_xscale("log")
    if a.logy:
        ax.set_yscale("log")
    if others:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"{a.out} written ({len(df)} rows)")


if __name__ == "__main__":
    main()
