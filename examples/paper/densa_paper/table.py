"""Reads a table written by `densa collect` (docs/sweeps.md) into one row per state point.

A per-run table (one row per run: `dir`, the varied keys, `seed`, `status`, `strain`,
`<q>_mean`, `<q>_err`) is reduced to its finished runs (status `done`) and then to one row per
state point: the mean over its seeds of each `<q>_mean`, and as `<q>_err` the larger of the
standard error over the seeds and the seeds' block errors combined, sqrt(sum err^2) / K (with
two or three seeds the spread alone can come out accidentally small; one seed keeps its block
error). Runs that the health check stopped (status `failed`, exit code 3: a jammed suspension
compresses its contacts until the overlap limit, docs/model.md, "Dynamics") are kept apart in
`Table.stopped` and drawn as jammed. A `--by-state` table (with a `replicas` column) is taken
as it is. Keys a table has no column for (the sweep's fixed values) come from the sweep file,
else from the defaults of README's configuration table. Empty cells are NaN and stay NaN.
"""
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

# Defaults of README's configuration table for the keys the panels read.
DEFAULTS = {
    "system.n": 1000, "system.phi": 0.56, "contact.friction": 1.0,
    "lubrication.enabled": True, "shear.strain": 5.0, "active.fraction": 0.0,
    "active.force": 0.0, "active.persistence": 1.0, "active.start_strain": 0.0,
}


@dataclass
class Table:
    states: pd.DataFrame            # one row per state point
    runs: pd.DataFrame              # the finished runs, one row each
    path: Path
    left_out: dict = field(default_factory=dict)   # status -> number of runs left out
    stopped: pd.DataFrame = None    # runs stopped by the health check (exit 3): jammed

    def has(self, quantity):
        return f"{quantity}_mean" in self.states

    def value(self, quantity, rows=None):
        """(mean, err) arrays of a quantity over the given state rows (all by default)."""
        df = self.states if rows is None else rows
        mean = df.get(f"{quantity}_mean", pd.Series(np.nan, index=df.index))
        err = df.get(f"{quantity}_err", pd.Series(np.nan, index=df.index))
        return mean.to_numpy(dtype=float), err.to_numpy(dtype=float)

    def note(self):
        """One line on what was left out, or ''."""
        if not self.left_out:
            return ""
        parts = ", ".join(f"{n} {s}" for s, n in sorted(self.left_out.items()))
        return f"{self.path.name}: left out runs not done ({parts})"


def parameter_columns(df):
    """The config keys among a table's columns ("section.key")."""
    return [c for c in df.columns if "." in c]


def quantities(df):
    return [c[: -len("_mean")] for c in df.columns if c.endswith("_mean")]


def read_table(path, shared=None):
    """Read a collected CSV (see the module's docstring); `shared` is the sweep's fixed config."""
    path = Path(path)
    try:
        df = pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as e:
        raise ValueError(f"{path}: cannot read the table ({e})") from e
    if not quantities(df):
        raise ValueError(f"{path}: no <quantity>_mean column: not a table of `densa collect`")
    shared = shared or {}
    for key, default in DEFAULTS.items():
        fill = shared.get(key, default)
        if key not in df:
            df[key] = fill
        else:
            df[key] = df[key].where(df[key].notna(), fill)
    left_out = {}
    if "status" in df:
        status = df["status"].fillna("unknown").astype(str)
        for s, n in status[status != "done"].value_counts().items():
            left_out[s] = int(n)
        code = df["exit_code"] if "exit_code" in df else pd.Series(np.nan, index=df.index)
        stopped = df[(status == "failed") & (code == 3)].reset_index(drop=True)
        df = df[status == "done"].copy()
    else:
        stopped = df.iloc[0:0]
    runs = df.reset_index(drop=True)
    if "replicas" in df or "seed" not in df:
        states = runs.copy()
        if "replicas" not in states:
            states["replicas"] = 1
    else:
        states = _by_state(runs)
    return Table(states=states.reset_index(drop=True), runs=runs, path=path, left_out=left_out,
                 stopped=stopped)


def _by_state(runs):
    keys = [c for c in parameter_columns(runs) if c != "system.seed"]
    rows = []
    for values, group in runs.groupby(keys, sort=True, dropna=False):
        row = dict(zip(keys, values if isinstance(values, tuple) else (values,)))
        row["replicas"] = len(group)
        if "strain" in group:
            row["strain"] = group["strain"].min()
        if "dir" in group:
            row["dir"] = ";".join(str(d) for d in group["dir"])
        for q in quantities(group):
            mean, err = _combine(group[f"{q}_mean"].to_numpy(float),
                                 group.get(f"{q}_err", pd.Series(np.nan, index=group.index))
                                 .to_numpy(float))
            row[f"{q}_mean"], row[f"{q}_err"] = mean, err
        rows.append(row)
    return pd.DataFrame(rows)


def _combine(means, errs):
    """Mean over seeds and its error (see the module's docstring); NaN when a seed has none."""
    k = len(means)
    if k == 0 or not np.all(np.isfinite(means)):
        return math.nan, math.nan
    mean = float(np.mean(means))
    blocks = float(np.sqrt(np.sum(errs ** 2)) / k) if np.all(np.isfinite(errs)) else math.nan
    if k == 1:
        return mean, blocks
    spread = float(np.std(means, ddof=1) / math.sqrt(k))
    return mean, max(spread, blocks) if math.isfinite(blocks) else spread


def is_passive(df):
    """States without activity: no active spheres or no active force."""
    return (df["active.fraction"] == 0) | (df["active.force"] == 0)


def activity_label(fraction, force, persistence, start=0.0):
    """'passive' or 'C_a = 0.3, F_a = 0.75, τ_p = 1' (and the switch-on strain if any)."""
    if fraction == 0 or force == 0:
        return "passive"
    label = f"$C_a$ = {fraction:g}, $F_a$ = {force:g}, $\\tau_p$ = {persistence:g}"
    return label + (f", on at $\\gamma$ = {start:g}" if start > 0 else "")
