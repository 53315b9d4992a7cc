"""Fig. 4: eta_r(phi) and phi_J per activity (mu_p = 1 and 0), the switch-on curves at
phi = 0.58, mu-J, Theta_s-J and the constitutive law mu^x Theta_s = gamma F(J)."""
import math
from pathlib import Path

import numpy as np
import pandas as pd

from . import style
from .constitutive import fit_constitutive
from .divergence import fit_divergence
from .estimate import NAN, Estimate, format_pm
from .table import activity_label, is_passive

ACTIVITY_KEYS = ["active.fraction", "active.force", "active.persistence", "active.start_strain"]
SWITCH_ON = 1.4          # the paper's switch-on strain in Fig. 4(b)
PAPER_X, PAPER_RATIO = 1.65, 2.0


def activities(states):
    """[(label, rows)] per activity, passive first, then by C_a, F_a, tau_p, start strain."""
    groups = []
    for values, rows in states.groupby(ACTIVITY_KEYS, sort=True):
        fraction, force, persistence, start = values
        passive = fraction == 0 or force == 0
        groups.append(((not passive, fraction, force, persistence, start),
                       activity_label(fraction, force, persistence, start), rows))
    merged = {}
    for key, label, rows in sorted(groups, key=lambda g: g[0]):
        if label in merged:   # every passive state is one activity, whatever its tau_p
            merged[label] = pd.concat([merged[label], rows])
        else:
            merged[label] = rows
    return list(merged.items())


def plain(label):
    """A legend label without its TeX, for the console."""
    return label.replace("$", "").replace("\\", "")


def activity_colours(labels):
    cm = style.plt.get_cmap("plasma")
    active = [lab for lab in labels if lab != "passive"]
    out = {"passive": "black"}
    for i, lab in enumerate(active):
        out[lab] = cm(0.85 * i / max(len(active) - 1, 1))
    return out


def _unjammed(table, rows):
    y, _ = table.value("eta_r", rows)
    return np.isfinite(y) & (y <= style.ETA_JAMMED)


# ---- (a) --------------------------------------------------------------------------------
def phi_j_fits(table):
    """{label: (fit with beta free, fit with beta = 2, rows used)} per activity."""
    out = {}
    for label, rows in activities(table.states):
        rows = rows.sort_values("system.phi")
        keep = _unjammed(table, rows)
        y, e = table.value("eta_r", rows[keep])
        phi = rows[keep]["system.phi"].to_numpy(float)
        out[label] = (fit_divergence(phi, y, e), fit_divergence(phi, y, e, exponent=2.0), rows)
    return out


def plot_a(table):
    fig, ax = style.figure(3.8, 4.2)
    fits = phi_j_fits(table)
    col = activity_colours(list(fits))
    top = 0.0
    for label, (free, _, rows) in fits.items():
        y, e = table.value("eta_r", rows)
        phi = rows["system.phi"].to_numpy(float)
        keep = _unjammed(table, rows)
        c = col[label]
        text = label
        lo, hi = jamming_bracket(rows[keep]["system.phi"].tolist(),
                                 rows[~keep]["system.phi"].tolist() + _stopped_phi(table, label))
        trusted = (free.ok and not free.at_bound
                   and not (math.isfinite(hi) and free.phi_j.value > hi))
        if trusted:
            text += (f": $\\phi_J$ = {format_pm(free.phi_j.value, free.phi_j.err)}, "
                     f"$\\beta$ = {format_pm(free.exponent.value, free.exponent.err)}")
        elif math.isfinite(lo) and math.isfinite(hi):
            text += f": {lo:g} < $\\phi_J$ ≤ {hi:g}"
        style.points(ax, phi[keep], y[keep], e[keep], color=c, label=text)
        if (~keep).any():
            style.points(ax, phi[~keep], y[~keep], e[~keep], color=c, open_marker=True)
        if np.any(np.isfinite(y)):
            top = max(top, float(np.nanmax(y)))
        if trusted:
            grid = np.linspace(phi[keep].min(), free.phi_j.value, 400)[:-1]
            curve = free.curve(grid)
            shown = curve <= 3 * max(top, style.ETA_JAMMED)
            ax.plot(grid[shown], curve[shown], color=c, linewidth=0.8)
    stopped = table.stopped
    if stopped is not None and len(stopped):
        for label, rows in activities(stopped):
            style.stopped_marks(ax, rows["system.phi"], col.get(label, "grey"))
        ax.plot([], [], "x", color="grey", label=style.STOPPED_LABEL)
    ax.set_yscale("log")
    hi = 3 * max(top, style.ETA_JAMMED)
    ax.axhspan(style.ETA_JAMMED, hi, color="grey", alpha=0.15, linewidth=0)
    ax.set_ylim(top=hi)
    ax.set_xlabel(style.LABELS["system.phi"])
    ax.set_ylabel(style.LABELS["eta_r"])
    mu_p = table.states["contact.friction"].iloc[0] if len(table.states) else math.nan
    ax.set_title(f"$\\mu_p$ = {mu_p:g} (open: $\\eta_r$ > {style.ETA_JAMMED:g}, jammed)",
                 fontsize=8)
    style.legend_below(ax)
    return fig


def fit_a(table):
    results, lines = {}, []
    for label, (free, fixed, rows) in phi_j_fits(table).items():
        jammed = rows[~_unjammed(table, rows)]["system.phi"].tolist()
        results[label] = {"beta_free": free.to_json(), "beta_2": fixed.to_json(),
                          "jammed_phi": jammed}
        text = (f"{plain(label)}: phi_J = {free.phi_j}, beta = {free.exponent} ({free.n} "
                f"states); with beta = 2: phi_J = {fixed.phi_j}")
        if jammed:
            text += f"; jammed (eta_r > {style.ETA_JAMMED:g}) at phi = {jammed}"
        stop = _stopped_phi(table, label)
        if stop:
            results[label]["stopped_phi"] = stop
            text += f"; stopped at the overlap limit (jammed) at phi = {stop}"
        flowing = rows[_unjammed(table, rows)]["system.phi"].tolist()
        lo, hi = jamming_bracket(flowing, jammed + stop)
        results[label]["phi_J_bracket"] = [lo, hi]
        if math.isfinite(hi):
            text += f"; bracket from the grid: {lo:g} < phi_J <= {hi:g}"
        elif math.isfinite(lo):
            text += f"; bracket from the grid: phi_J > {lo:g} (no state of the grid jams)"
        beyond = [name for name, f in (("beta free", free), ("beta = 2", fixed))
                  if f.ok and math.isfinite(hi) and f.phi_j.value > hi]
        if beyond:
            results[label]["fits_beyond_bracket"] = beyond
            text += f" (the fit with {' and '.join(beyond)} puts phi_J beyond a jammed state)"
        lines.append(text + (f"; {free.reason}" if free.reason else ""))
    return results, lines


def jamming_bracket(flowing, jammed):
    """(lo, hi): the densest phi that flows and the least dense that jams above it, the grid's
    own bound on phi_J with no model of the divergence; NaN where the grid has none."""
    lo = max(flowing) if len(flowing) else math.nan
    above = [p for p in jammed if not math.isfinite(lo) or p > lo]
    hi = min(above) if above else math.nan
    return float(lo), float(hi)


def _stopped_phi(table, label):
    """The phi of the runs of an activity that the health check stopped."""
    stopped = table.stopped
    if stopped is None or not len(stopped):
        return []
    return [float(p) for lab, rows in activities(stopped) if lab == label
            for p in sorted(rows["system.phi"])]


# ---- (b) --------------------------------------------------------------------------------
def run_directory(table, run_dir, runs_root=None):
    """The directory of a run named in a table's `dir` column (docs/paper.md, "Data")."""
    name = Path(str(run_dir))
    candidates = [name, table.path.parent / name]
    if runs_root is not None:
        candidates += [Path(runs_root) / name, Path(runs_root) / name.name]
    candidates.append(table.path.parent / table.path.stem / name.name)
    for c in candidates:
        if (c / "thermo.csv").is_file():
            return c
    raise FileNotFoundError(f"no thermo.csv for run '{run_dir}' of {table.path} (looked in "
                            + ", ".join(str(c) for c in candidates) + "; --runs DIR names "
                            "the sweep's directory)")


def strain_curve(table, rows, runs_root=None):
    """(strain, eta_r) averaged over the seeds of one state point (interpolated onto the first
    seed's strains)."""
    curves = []
    for d in rows["dir"]:
        thermo = pd.read_csv(run_directory(table, d, runs_root) / "thermo.csv")
        curves.append((thermo["strain"].to_numpy(float), thermo["eta_r"].to_numpy(float)))
    strain = curves[0][0]
    eta = np.mean([np.interp(strain, s, e, right=np.nan) for s, e in curves], axis=0)
    return strain, eta


def running_mean(strain, y, width=0.1):
    """Mean of y over a window of `width` in strain centred on each point."""
    out = np.empty_like(y)
    for i, s in enumerate(strain):
        m = np.abs(strain - s) <= width / 2
        out[i] = np.nanmean(y[m])
    return out


def _state_runs(table):
    """[(label, runs of the state, start strain)], in the order of activities()."""
    out = []
    for label, rows in activities(table.runs):
        out.append((label, rows, float(rows["active.start_strain"].iloc[0])))
    return out


def plot_b(table, runs_root=None):
    fig, ax = style.figure(3.8, 3.9)
    palette = {"passive": "black"}
    extra = iter(["red", "orange", "green", "blue", "purple", "brown"])
    starts = []
    for label, rows, start in _state_runs(table):
        if "dir" not in rows:
            raise ValueError(f"{table.path}: no dir column, so no thermo.csv to draw")
        strain, eta = strain_curve(table, rows, runs_root)
        c = palette.get(label) or next(extra)
        ax.plot(strain, eta, color=c, linewidth=0.4, alpha=0.35)
        ax.plot(strain, running_mean(strain, eta), color=c, linewidth=1.1, label=label)
        if start > 0:
            starts.append(start)
    ax.set_yscale("log")
    lo, hi = ax.get_ylim()
    left, right = ax.get_xlim()
    ax.axhspan(style.ETA_JAMMED, max(hi, 10 * style.ETA_JAMMED), color="grey", alpha=0.2,
               linewidth=0)
    for s in sorted(set(starts)):
        ax.axvspan(s, right, color="lightgreen", alpha=0.25, linewidth=0)
    ax.set_xlim(left, right)
    ax.set_ylim(lo, max(hi, 10 * style.ETA_JAMMED))
    ax.set_xlabel(style.LABELS["strain"])
    ax.set_ylabel(style.LABELS["eta_r"])
    style.legend_below(ax)
    return fig


def fit_b(table, runs_root=None):
    """Per curve: mean eta_r over [1.0, 1.4] (before the switch-on) and over the last 0.5 of
    strain, from the runs' thermo.csv, and the steady eta_r of the table. A curve ending below
    the jammed level flows."""
    results, lines = {}, []
    states = {label: rows for label, rows in activities(table.states)}
    for label, rows, start in _state_runs(table):
        before = end = math.nan
        if "dir" in rows:
            strain, eta = strain_curve(table, rows, runs_root)
            m = (strain >= 1.0) & (strain <= SWITCH_ON)
            before = float(np.nanmean(eta[m])) if m.any() else math.nan
            end = float(np.nanmean(eta[strain >= strain.max() - 0.5]))
        y, e = table.value("eta_r", states[label])
        steady = Estimate(float(y[0]), float(e[0])) if len(y) else NAN
        last = end if math.isfinite(end) else steady.value
        results[label] = {"start_strain": start, "eta_r_before_switch_on": before,
                          "eta_r_last_half_strain": end, "eta_r_steady": steady.to_json(),
                          "flowing": bool(last <= style.ETA_JAMMED)}
        lines.append(f"{plain(label)}: eta_r over [1.0, 1.4] = {before:.4g}, over the last 0.5 "
                     f"strain = {end:.4g}, steady (table) = {steady} "
                     f"({'flowing' if last <= style.ETA_JAMMED else 'jammed'})")
    return results, lines


# ---- (c), (d), (e) ----------------------------------------------------------------------
def _against_j(table, quantity, ylabel):
    fig, ax = style.figure(3.6, 3.9)
    groups = activities(table.states)
    col = activity_colours([g[0] for g in groups])
    for label, rows in groups:
        keep = _unjammed(table, rows)
        j, je = table.value("J", rows[keep])
        y, e = table.value(quantity, rows[keep])
        style.points(ax, j, y, e, xerr=je, color=col[label], label=label,
                     marker="o" if label == "passive" else "s")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(style.LABELS["J"])
    ax.set_ylabel(ylabel)
    style.legend_below(ax, ncol=2)
    return fig


def plot_c(table):
    return _against_j(table, "mu", style.LABELS["mu"])


def plot_d(table):
    return _against_j(table, "theta_s", style.LABELS["theta_s"])


def constitutive(table):
    s = table.states[_unjammed(table, table.states)]
    args = []
    for q in ("J", "mu", "theta_s"):
        args += list(table.value(q, s))
    return fit_constitutive(*args, passive=is_passive(s).to_numpy()), s


def plot_e(table):
    fig, ax = style.figure(3.6, 4.1)
    fit, s = constitutive(table)
    groups = activities(s)
    col = activity_colours([g[0] for g in groups])
    x = fit.x.value if fit.ok else PAPER_X
    ratio = fit.ratio.value if fit.ratio.ok else 1.0
    for label, rows in groups:
        j, _ = table.value("J", rows)
        mu, mue = table.value("mu", rows)
        th, the = table.value("theta_s", rows)
        gamma = ratio if label == "passive" else 1.0
        y = mu ** x * th / gamma
        err = y * np.sqrt((the / th) ** 2 + (x * mue / mu) ** 2)
        style.points(ax, j, y, err, color=col[label], label=label,
                     marker="o" if label == "passive" else "s")
    if fit.ok:
        j, _ = table.value("J", s)
        grid = np.geomspace(np.nanmin(j), np.nanmax(j), 100)
        ax.plot(grid, fit.master_curve(grid), color="grey", linewidth=1.0,
                label=f"$\\mathcal{{F}}(J)$: x = {format_pm(fit.x.value, fit.x.err)}, "
                      f"$\\gamma_p/\\gamma_a$ = {format_pm(fit.ratio.value, fit.ratio.err)}")
    else:
        ax.plot([], [], " ", label=f"no fit ({fit.reason}); x = {PAPER_X} (paper)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(style.LABELS["J"])
    ax.set_ylabel(f"$\\mu^{{{x:.3g}}}\\,\\Theta_s/\\gamma$")
    style.legend_below(ax, ncol=2)
    return fig


def fit_e(table):
    fit, s = constitutive(table)
    lines = [f"x = {fit.x}, gamma_passive / gamma_active = {fit.ratio} ({fit.n} states, "
             f"{fit.n_passive} passive; chi2 = {fit.chi2:.3g}, dof = {fit.dof}; paper: x = "
             f"{PAPER_X}, ratio = {PAPER_RATIO}){'; ' + fit.reason if fit.reason else ''}"]
    return {"constitutive": fit.to_json(), "paper": {"x": PAPER_X, "ratio": PAPER_RATIO}}, lines
