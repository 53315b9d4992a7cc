"""Fig. 3: frictional contacts, the contact/hydrodynamic split of eta_r, and the velocity
correlation length, along a scan of F_a (tau_p = 1) and one of tau_p (F_a = 0.75)."""
import math

import numpy as np

from . import style
from .estimate import format_pm
from .scan_minimum import scan_minimum
from .table import is_passive

TAU_OF_FORCE_SCAN = 1.0      # the paper's Fig. 3(a): F_a scan at tau_p = 1
FORCE_OF_TAU_SCAN = 0.75     # and tau_p scan at F_a = 0.75


def force_scan(table):
    s = table.states[~is_passive(table.states)]
    return s[style.same(s["active.persistence"], TAU_OF_FORCE_SCAN)].sort_values("active.force")


def tau_scan(table):
    s = table.states[~is_passive(table.states)]
    return s[style.same(s["active.force"], FORCE_OF_TAU_SCAN)].sort_values("active.persistence")


def passive_value(table, quantity):
    s = table.states[is_passive(table.states)]
    if s.empty:
        return None
    mean, err = table.value(quantity, s)
    return float(mean[0]), float(err[0])


def _twin(table, quantities, ylabel, log_y):
    """F_a along the bottom (red), tau_p along the top (green); solid then open markers."""
    fig, ax = style.figure(3.6, 4.0)
    top = ax.twiny()
    fs, ts = force_scan(table), tau_scan(table)
    for (q, open_marker, name), dash in zip(quantities, (":", "-.")):
        y, e = table.value(q, fs)
        style.points(ax, fs["active.force"], y, e, color="red", open_marker=open_marker,
                     linestyle="-", linewidth=0.8, label=f"{name} vs $F_a$")
        y, e = table.value(q, ts)
        style.points(top, ts["active.persistence"], y, e, color="green", marker="s",
                     open_marker=open_marker, linestyle="-", linewidth=0.8,
                     label=f"{name} vs $\\tau_p$")
        ref = passive_value(table, q)
        if ref is not None and math.isfinite(ref[0]):
            ax.axhline(ref[0], color="black", linestyle=dash, linewidth=0.9,
                       label=f"{name}, passive")
    # Log axes only over data: a log axis without a positive value fails when the figure is
    # drawn (a table of a sweep still running may hold one scan, or none).
    if not fs.empty:
        ax.set_xscale("log")
    if not ts.empty:
        top.set_xscale("log")
    if log_y and not fs.empty:
        ax.set_yscale("log")
    ax.set_xlabel(f"{style.LABELS['active.force']} ($\\tau_p$ = {TAU_OF_FORCE_SCAN:g})",
                  color="red")
    top.set_xlabel(f"{style.LABELS['active.persistence']} ($F_a$ = {FORCE_OF_TAU_SCAN:g})",
                   color="green")
    ax.set_ylabel(ylabel)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = top.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2,
              fontsize=6)
    if fs.empty and ts.empty:
        style.empty_note(ax, f"no scans in {table.path.name}")
    return fig


def plot_a(table):
    return _twin(table, [("n_fc", False, "$n_{fc}$")], style.LABELS["n_fc"], False)


def plot_b(table):
    return _twin(table, [("eta_r_contact", False, style.LABELS["eta_r_contact"]),
                         ("eta_r_hydro", True, style.LABELS["eta_r_hydro"])],
                 r"$\eta_r^c$, $\eta_r^h$", True)


def plot_c(table):
    fig, ax = style.figure()
    fs = force_scan(table)
    y, e = table.value("xi", fs)
    x = fs["active.force"].to_numpy(float)
    style.points(ax, x, y, e, color="red", label=r"$\xi$")
    ok = np.isfinite(y)
    if ok.sum() >= 2:
        ax.plot(x[ok], y[ok], color="black", linestyle=":", linewidth=0.9, label="interpolation")
    ref = passive_value(table, "xi")
    if ref is not None and math.isfinite(ref[0]):
        ax.axhline(ref[0], color="grey", linestyle="--", linewidth=0.8, label="passive")
    if not fs.empty:
        ax.set_xscale("log")
    ax.set_xlabel(f"{style.LABELS['active.force']} ($\\tau_p$ = {TAU_OF_FORCE_SCAN:g})")
    ax.set_ylabel(style.LABELS["xi"])
    ax.legend(loc="best")
    if fs.empty:
        style.empty_note(ax, f"no F_a scan in {table.path.name}")
    return fig


def fit_a(table):
    """The minimum of n_fc along each scan, against the passive n_fc."""
    results, lines = {}, []
    ref = passive_value(table, "n_fc")
    for name, rows, key in (("F_a", force_scan(table), "active.force"),
                            ("tau_p", tau_scan(table), "active.persistence")):
        y, e = table.value("n_fc", rows)
        m = scan_minimum(rows[key].to_numpy(float), y, e)
        results[name] = m.to_json()
        lines.append(f"n_fc along {name}: minimum {format_pm(m.y.value, m.y.err)} at {name} = "
                     f"{format_pm(m.x.value, m.x.err)}" if m.ok else
                     f"n_fc along {name}: no minimum ({m.reason})")
    if ref is not None:
        results["passive_n_fc"] = {"value": ref[0], "err": ref[1]}
        lines.append(f"passive n_fc = {format_pm(*ref)}")
    return results, lines


def fit_b(table):
    results, lines = {}, []
    for q in ("eta_r_contact", "eta_r_hydro"):
        ref = passive_value(table, q)
        fs = force_scan(table)
        y, e = table.value(q, fs)
        results[q] = {"F_a": fs["active.force"].tolist(), "mean": y.tolist(), "err": e.tolist(),
                      "passive": None if ref is None else {"value": ref[0], "err": ref[1]}}
        if ref is not None and np.any(np.isfinite(y)):
            i = int(np.nanargmin(y)) if q == "eta_r_contact" else int(np.nanargmax(y))
            lines.append(f"{q}: passive {format_pm(*ref)}; along F_a its "
                         f"{'lowest' if q == 'eta_r_contact' else 'highest'} "
                         f"{format_pm(y[i], e[i])} at F_a = {fs['active.force'].iloc[i]:g}")
    return results, lines


def fit_c(table):
    fs = force_scan(table)
    y, e = table.value("xi", fs)
    ref = passive_value(table, "xi")
    lines = [f"F_a = {f:g}: xi = {format_pm(v, d)}" for f, v, d in zip(fs["active.force"], y, e)]
    if ref is not None:
        lines.append(f"passive: xi = {format_pm(*ref)}")
    return {"F_a": fs["active.force"].tolist(), "xi": y.tolist(), "xi_err": e.tolist(),
            "passive": None if ref is None else ref[0]}, lines
