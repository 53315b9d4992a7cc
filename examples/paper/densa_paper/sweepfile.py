"""Reads a sweep file (docs/sweeps.md) to list its state points and estimate its cost.

`densa sweep` is what runs a sweep file; this reader only expands it the same way, to count
runs and particle-steps before running (`python3 -m densa_paper estimate SWEEP.toml`), and to
know the values a table's runs share (the base config and [sweep.set]), which a collected table
holds no column for. Values of [sweep.grid] are lists or ranges:
{ from, to, step } (inclusive), { from, to, num } and { from, to, num, log = true }.
"""
import itertools
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

# The default time step for the paper's parameters (README, "Time step").
DEFAULT_DT = 2.0e-3


@dataclass
class Sweep:
    path: Path
    base: Path
    replicas: int
    fixed: dict            # [sweep.set]
    grid: dict             # key -> list of values
    points: list           # explicit state points
    start_from: str = ""   # the optional `from` run

    def state_points(self):
        """Every state point: the grid's product, the explicit points, or each point times the
        grid when both are given."""
        keys = list(self.grid)
        product = [dict(zip(keys, values))
                   for values in itertools.product(*(self.grid[k] for k in keys))]
        if self.points and keys:
            return [{**p, **g} for p in self.points for g in product]
        return [dict(p) for p in self.points] if self.points else product

    def base_config(self):
        """The base config as {"section.key": value}."""
        with open(self.base, "rb") as f:
            return flatten(tomllib.load(f))

    def shared_config(self):
        """What every run of the sweep shares: the base config overridden by [sweep.set]."""
        return {**self.base_config(), **self.fixed}

    def runs(self):
        """The config overrides of every run, replicas included (seeds 1..replicas)."""
        return [{**point, "system.seed": seed} for point in self.state_points()
                for seed in range(1, self.replicas + 1)]

    def particle_steps(self):
        """Sum over the runs of N x steps (steps = strain / (rate dt))."""
        shared = self.shared_config()
        total = 0.0
        for run in self.runs():
            c = {**shared, **run}
            dt = c.get("run.dt", 0.0) or DEFAULT_DT
            rate = c.get("shear.rate", 1e-3)
            strain = c.get("shear.strain", 5.0)
            total += c.get("system.n", 1000) * strain / (rate * dt)
        return total


def flatten(config, prefix=""):
    out = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


def expand(value):
    """A grid entry as its list of values."""
    if isinstance(value, list):
        return list(value)
    if not isinstance(value, dict) or "from" not in value or "to" not in value:
        raise ValueError(f"a grid value must be a list or a range {{from, to, ...}}: {value!r}")
    lo, hi = float(value["from"]), float(value["to"])
    if "step" in value:
        step = float(value["step"])
        count = int(math.floor((hi - lo) / step + 1e-9)) + 1
        return [round(lo + i * step, 12) for i in range(count)]
    num = int(value["num"])
    if value.get("log", False):
        return [float(v) for v in np.geomspace(lo, hi, num)]
    return [float(v) for v in np.linspace(lo, hi, num)]


def read_sweep(path):
    path = Path(path)
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    sweep = doc.get("sweep")
    if not isinstance(sweep, dict) or "base" not in sweep:
        raise ValueError(f"{path}: no [sweep] table with a base")
    grid = {k: expand(v) for k, v in sweep.get("grid", {}).items()}
    return Sweep(path=path, base=(path.parent / sweep["base"]).resolve(),
                 replicas=int(sweep.get("replicas", 1)), fixed=dict(sweep.get("set", {})),
                 grid=grid, points=list(sweep.get("point", [])),
                 start_from=str(sweep.get("from", "")))
