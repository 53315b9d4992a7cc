"""python3 -m densa_paper {plot,fit,panels,estimate}: see docs/paper.md."""
import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from . import style
from .panels import PANELS, select, sweep_file
from .sweepfile import read_sweep
from .table import read_table

# One 1-thread N = 1000 run beside another on two cores (docs/sweeps.md, "How many processes,
# how many threads").
PARTICLE_STEPS_PER_SECOND = 6.0e6


class InputError(Exception):
    """Bad input: the message names it; exit code 2."""


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m densa_paper", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    plot = sub.add_parser("plot", help="draw the panels of TARGET from a collected table")
    fit = sub.add_parser("fit", help="print (and --json FILE write) the fits of TARGET")
    for p in (plot, fit):
        p.add_argument("target", help="a panel (fig2b), a sweep (fig1fg) or a figure (fig3)")
        p.add_argument("table", help="a CSV written by densa collect")
        p.add_argument("--sweep", help="the sweep file of the table (default: the panel's, "
                                       "_reduced when the table's name ends so)")
        p.add_argument("--runs", help="the sweep's directory, where each run's thermo.csv is "
                                      "(Fig. 4(b) only)")
    plot.add_argument("--out", required=True, help="directory for PANEL.png and PANEL.pdf")
    fit.add_argument("--json", help="write the fits to this file")
    panels = sub.add_parser("panels", help="list 'panel sweep runs|table' of a target (for "
                                           "reproduce.sh: whether it reads the runs' thermo.csv)")
    panels.add_argument("target", nargs="?", default="all")
    estimate = sub.add_parser("estimate", help="runs and time of sweep files")
    estimate.add_argument("sweeps", nargs="+")
    estimate.add_argument("--jobs", type=int, default=2, help="processes side by side")
    estimate.add_argument("--rate", type=float, default=PARTICLE_STEPS_PER_SECOND,
                          help="particle-steps/s of one process")
    args = parser.parse_args(argv)
    try:
        if args.command == "panels":
            for p in select(args.target):
                print(p.name, p.sweep, "runs" if p.needs_runs else "table")
        elif args.command == "estimate":
            run_estimate(args)
        else:
            run_panels(args)
    except (InputError, KeyError, ValueError, FileNotFoundError) as e:
        message = e.args[0] if isinstance(e, KeyError) and e.args else str(e)
        print(f"densa_paper: error: {message}", file=sys.stderr)
        return 2
    return 0


def run_estimate(args):
    for name in args.sweeps:
        path = Path(name)
        if not path.is_file():
            raise InputError(f"{path}: no such sweep file")
        sweep = read_sweep(path)
        steps = sweep.particle_steps()
        minutes = steps / (args.jobs * args.rate) / 60
        print(f"{path}: {len(sweep.state_points())} state points, {len(sweep.runs())} runs, "
              f"{steps:.3g} particle-steps, ~{minutes:.0f} min with {args.jobs} one-thread "
              f"processes at {args.rate:.3g} particle-steps/s each "
              f"({steps / args.rate / 3600:.1f} CPU-hours)")


def run_panels(args):
    try:
        chosen = select(args.target)
    except KeyError as e:
        raise InputError(e.args[0]) from None
    if len({p.sweep for p in chosen}) > 1:
        raise InputError(f"'{args.target}' spans the sweeps "
                         f"{', '.join(sorted({p.sweep for p in chosen}))}: give one table per "
                         "sweep (examples/paper/reproduce.sh does)")
    table_path = Path(args.table)
    if not table_path.is_file():
        raise InputError(f"{table_path}: no such table")
    table = read_table(table_path, shared_config(chosen[0].sweep, table_path, args.sweep))
    if table.note():
        print(table.note(), file=sys.stderr)
    if table.states.empty:
        raise InputError(f"{table_path}: no finished run to draw")
    results, done = {}, {}
    for panel in chosen:
        kwargs = {"runs_root": args.runs} if panel.needs_runs else {}
        if args.command == "plot":
            fig = panel.plot(table, **kwargs)
            for path in style.save(fig, args.out, panel.name):
                print(path)
        elif panel.fit is not None and panel.fit in done:
            print(f"{panel.name}: {panel.caption}: the fits of {done[panel.fit]}")
            results[panel.name] = results[done[panel.fit]]
        elif panel.fit is not None:
            done[panel.fit] = panel.name
            data, lines = panel.fit(table, **kwargs)
            print(f"{panel.name}: {panel.caption}")
            for line in lines:
                print(f"  {line}")
            results[panel.name] = data
        else:
            print(f"{panel.name}: {panel.caption}: no fit (a plot of the data only)")
    if args.command == "fit" and args.json:
        out = Path(args.json)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(to_json(results), indent=1, allow_nan=False) + "\n")
        print(out)


def shared_config(sweep, table_path, explicit=None):
    """The base config and [sweep.set] of the table's sweep file."""
    if explicit:
        path = Path(explicit)
        if not path.is_file():
            raise InputError(f"{path}: no such sweep file")
    else:
        reduced = table_path.stem.endswith("_reduced")
        path = sweep_file(sweep, reduced)
        if not path.is_file():
            path = sweep_file(sweep)
    return read_sweep(path).shared_config()


def to_json(value):
    """Plain JSON: NaN and infinities as null (no data is not a number)."""
    if isinstance(value, dict):
        return {str(k): to_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_json(v) for v in value]
    if isinstance(value, (np.floating, float)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.ndarray):
        return to_json(value.tolist())
    return value


__all__ = ["main", "PANELS"]
