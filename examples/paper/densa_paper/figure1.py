"""Fig. 1: eta_r against C_a, F_a and tau_p at three phi; the F_a x tau_p maps; T_eff collapse."""
import math

import numpy as np
from matplotlib.colors import LogNorm

from . import style
from .collapse import collapse_cost, fit_collapse_exponent
from .estimate import format_pm
from .scan_minimum import scan_minimum
from .table import is_passive

REFERENCE_PHI = 0.56   # the paper's black dotted line: the passive suspension at phi = 0.56


def passive_reference(table, phi=REFERENCE_PHI):
    """(eta_r, err) of the passive state at phi, or None."""
    s = table.states
    rows = s[is_passive(s) & style.same(s["system.phi"], phi)]
    if rows.empty:
        return None
    mean, err = table.value("eta_r", rows)
    return float(mean[0]), float(err[0])


def draw_reference(ax, table, phi=REFERENCE_PHI):
    ref = passive_reference(table, phi)
    if ref is not None and math.isfinite(ref[0]):
        ax.axhline(ref[0], color="black", linestyle=":", linewidth=1.0,
                   label=f"passive, $\\phi$ = {phi:g}")


def scans(table, key, rows=None, quantity="eta_r"):
    """{phi: (x, mean, err)} of the active states, sorted along `key`."""
    s = table.states if rows is None else rows
    s = s[~is_passive(s)]
    out = {}
    for phi in sorted(s["system.phi"].unique()):
        r = s[style.same(s["system.phi"], phi)].sort_values(key)
        mean, err = table.value(quantity, r)
        out[float(phi)] = (r[key].to_numpy(float), mean, err)
    return out


def _scan_panel(table, key):
    """eta_r along `key` per phi, with the fitted minimum (a parabola in log-log around the
    lowest points, a green dotted line at its position) in the legend."""
    fig, ax = style.figure()
    data = scans(table, key)
    col = style.colours(data)
    sym = "F_a" if key == "active.force" else "\\tau_p"
    for phi, (x, y, e) in data.items():
        m = scan_minimum(x, y, e)
        label = f"$\\phi$ = {phi:g}"
        if m.ok:
            label += f": ${sym}^m$ = {format_pm(m.x.value, m.x.err)}"
        style.points(ax, x, y, e, color=col[phi], label=label, linestyle="-", linewidth=0.8)
        if m.ok:
            ax.axvline(m.x.value, color="green", linestyle=":", linewidth=0.9)
            xs = np.geomspace(*m.window, 50)
            ax.plot(xs, m.parabola(xs), color=col[phi], linewidth=2.0, alpha=0.35)
    draw_reference(ax, table)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(style.LABELS[key])
    ax.set_ylabel(style.LABELS["eta_r"])
    ax.legend(loc="best")
    if not data:
        style.empty_note(ax, f"no active states in {table.path.name}")
    return fig


def _minima(table, key):
    symbol = "F_a" if key == "active.force" else "tau_p"
    lines, results = [], {}
    ref = passive_reference(table)
    for phi, (x, y, e) in scans(table, key).items():
        m = scan_minimum(x, y, e)
        entry = {"minimum": m.to_json()}
        passive = passive_reference(table, phi)
        text = (f"phi = {phi:g}: {symbol}^m = {format_pm(m.x.value, m.x.err)}, "
                f"eta_r^m = {format_pm(m.y.value, m.y.err)}")
        if passive is not None and m.ok:
            entry["passive_eta_r"] = {"value": passive[0], "err": passive[1]}
            entry["reduction"] = passive[0] / m.y.value
            text += f", passive eta_r = {format_pm(*passive)} ({passive[0] / m.y.value:.3g}x)"
        if not m.ok:
            text += f" ({m.reason}; lowest point {symbol} = {m.lowest_x:g}, eta_r = "
            text += f"{m.lowest_y:.4g})"
        lines.append(text)
        results[f"phi={phi:g}"] = entry
    if ref is not None:
        results["passive_reference"] = {"phi": REFERENCE_PHI, "eta_r": ref[0], "err": ref[1]}
    return results, lines


# ---- (a) --------------------------------------------------------------------------------
def plot_a(table):
    fig, ax = style.figure()
    s = table.states
    col = style.colours(s["system.phi"].unique())
    for phi in sorted(s["system.phi"].unique()):
        r = s[style.same(s["system.phi"], phi)].sort_values("active.fraction")
        y, e = table.value("eta_r", r)
        style.points(ax, r["active.fraction"], y, e, color=col[phi], linestyle="-",
                     linewidth=0.8, label=f"$\\phi$ = {phi:g}")
    draw_reference(ax, table)
    ax.set_yscale("log")
    ax.set_xlabel(style.LABELS["active.fraction"])
    ax.set_ylabel(style.LABELS["eta_r"])
    ax.legend(loc="best")
    return fig


def fit_a(table):
    """Whether eta_r falls monotonically with C_a: rises by more than twice their combined
    error between neighbouring C_a, and eta_r(C_a = 0) / eta_r(largest C_a), per phi."""
    s = table.states
    lines, results = [], {}
    for phi in sorted(s["system.phi"].unique()):
        r = s[style.same(s["system.phi"], phi)].sort_values("active.fraction")
        y, e = table.value("eta_r", r)
        ca = r["active.fraction"].to_numpy(float)
        ok = np.isfinite(y)
        ca, y, e = ca[ok], y[ok], e[ok]
        rises = [(float(ca[i]), float(ca[i + 1])) for i in range(len(y) - 1)
                 if y[i + 1] - y[i] > 2 * math.hypot(e[i], e[i + 1])]
        ratio = float(y[0] / y[-1]) if len(y) > 1 else math.nan
        results[f"phi={phi:g}"] = {"C_a": ca.tolist(), "rises_beyond_2_sigma": rises,
                                   "eta_r_first_over_last": ratio}
        lines.append(f"phi = {phi:g}: eta_r {'falls monotonically' if not rises else 'rises'}"
                     f" with C_a{'' if not rises else ' between ' + str(rises)}; "
                     f"eta_r(C_a = {ca[0]:g}) / eta_r(C_a = {ca[-1]:g}) = {ratio:.3g}"
                     if len(ca) else f"phi = {phi:g}: no data")
    return results, lines


# ---- (b), (c) ---------------------------------------------------------------------------
def plot_b(table):
    return _scan_panel(table, "active.force")


def fit_b(table):
    return _minima(table, "active.force")


def plot_c(table):
    return _scan_panel(table, "active.persistence")


def fit_c(table):
    return _minima(table, "active.persistence")


# ---- (d), (e) ---------------------------------------------------------------------------
def _edges(values):
    """Cell edges for log-spaced centres (geometric midpoints)."""
    v = np.log10(np.asarray(values, float))
    if len(v) == 1:
        return 10.0 ** np.array([v[0] - 0.5, v[0] + 0.5])
    mid = 0.5 * (v[1:] + v[:-1])
    return 10.0 ** np.r_[2 * v[0] - mid[0], mid, 2 * v[-1] - mid[-1]]


def locus(table):
    """Per F_a, the tau_p of the lowest eta_r: the fitted minimum along tau_p, else the lowest
    grid point (then `fitted` is False)."""
    s = table.states[~is_passive(table.states)]
    out = []
    for fa in sorted(s["active.force"].unique()):
        r = s[style.same(s["active.force"], fa)].sort_values("active.persistence")
        y, e = table.value("eta_r", r)
        tau = r["active.persistence"].to_numpy(float)
        if not np.any(np.isfinite(y)):
            continue
        m = scan_minimum(tau, y, e)
        if m.ok:
            out.append({"F_a": float(fa), "tau_p": m.x.value, "tau_p_err": m.x.err,
                        "eta_r": m.y.value, "eta_r_err": m.y.err, "fitted": True})
        else:
            i = int(np.nanargmin(y))
            out.append({"F_a": float(fa), "tau_p": float(tau[i]), "tau_p_err": math.nan,
                        "eta_r": float(y[i]), "eta_r_err": float(e[i]), "fitted": False,
                        "reason": m.reason})
    return out


def plot_map(table):
    fig, ax = style.figure(3.9, 3.0)
    s = table.states[~is_passive(table.states)]
    fa = np.sort(s["active.force"].unique())
    tau = np.sort(s["active.persistence"].unique())
    z = np.full((len(tau), len(fa)), np.nan)
    for _, row in s.iterrows():
        i = int(np.argmin(np.abs(np.log(tau / row["active.persistence"]))))
        j = int(np.argmin(np.abs(np.log(fa / row["active.force"]))))
        z[i, j] = row.get("eta_r_mean", np.nan)
    if np.any(np.isfinite(z) & (z > 0)):
        finite = z[np.isfinite(z) & (z > 0)]
        mesh = ax.pcolormesh(_edges(fa), _edges(tau), np.ma.masked_invalid(z), cmap="viridis",
                             norm=LogNorm(vmin=finite.min(), vmax=finite.max()))
        fig.colorbar(mesh, ax=ax, label=style.LABELS["eta_r"])
        path = locus(table)
        if path:
            x = [p["F_a"] for p in path]
            y = [p["tau_p"] for p in path]
            ax.plot(x, y, color="lime", linestyle=":", linewidth=1.5, marker="o",
                    markerfacecolor="none", label=r"lowest $\eta_r$ at each $F_a$")
            ax.legend(loc="upper right", labelcolor="white")
    else:
        style.empty_note(ax, f"no eta_r in {table.path.name}")
    phi = s["system.phi"].iloc[0] if len(s) else math.nan
    ax.set_title(f"$\\phi$ = {phi:g}, $C_a$ = {s['active.fraction'].iloc[0]:g}"
                 if len(s) else "", fontsize=9)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(style.LABELS["active.force"])
    ax.set_ylabel(style.LABELS["active.persistence"])
    return fig


def fit_map(table):
    path = locus(table)
    lines = []
    for p in path:
        where = format_pm(p["tau_p"], p["tau_p_err"]) if p["fitted"] else f"{p['tau_p']:.3g}"
        text = (f"F_a = {p['F_a']:.3g}: lowest eta_r at tau_p = {where} "
                f"(eta_r = {format_pm(p['eta_r'], p['eta_r_err'])})")
        lines.append(text if p["fitted"] else f"{text} [the grid point: {p['reason']}]")
    s = table.states[~is_passive(table.states)]
    y, _ = table.value("eta_r", s)
    if np.any(np.isfinite(y)):
        i = int(np.nanargmin(y))
        best = s.iloc[i]
        lines.append(f"lowest eta_r of the map: {y[i]:.4g} at F_a = {best['active.force']:.3g}, "
                     f"tau_p = {best['active.persistence']:.3g}")
    return {"locus": path}, lines


# ---- (f), (g) ---------------------------------------------------------------------------
def _collapse_data(table, rows=None):
    s = table.states[~is_passive(table.states)] if rows is None else rows
    y, e = table.value("eta_r", s)
    return (s["active.force"].to_numpy(float), s["active.persistence"].to_numpy(float), y, e)


def _collapse_panel(table, k):
    fig, ax = style.figure()
    fa, tau, y, e = _collapse_data(table)
    col = style.colours(tau, "plasma")
    for t in sorted(col):
        m = style.same(tau, t)
        order = np.argsort(fa[m])
        style.points(ax, (fa[m] ** k * tau[m])[order], y[m][order], e[m][order], color=col[t],
                     linestyle="-", linewidth=0.7, label=f"$\\tau_p$ = {t:.3g}")
    cost, pairs = collapse_cost(k, fa, tau, y, e) if len(fa) else (math.nan, 0)
    best = fit_collapse_exponent(fa, tau, y, e)
    ax.plot([], [], " ", label=f"S(k = {k:g}) = {cost:.3g}")
    ax.plot([], [], " ", label=f"best k = {format_pm(best.k.value, best.k.err)}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    power = "" if k == 1 else f"^{k:g}"
    ax.set_xlabel(f"$F_a{power}\\,\\tau_p$")
    ax.set_ylabel(style.LABELS["eta_r"])
    ax.legend(loc="best", ncol=2)
    return fig


def plot_f(table):
    return _collapse_panel(table, 2)


def plot_g(table):
    return _collapse_panel(table, 4)


def fit_collapse(table):
    """k over all active states and over the lower and upper halves in F_a^2 tau_p (split at
    its median; states within 1 % of the median, as on a line of constant F_a^2 tau_p with F_a
    rounded, in both halves)."""
    fa, tau, y, e = _collapse_data(table)
    results, lines = {}, []
    t2 = fa ** 2 * tau
    median = float(np.median(t2)) if len(t2) else math.nan
    for name, mask in (("all", np.ones(len(fa), bool)),
                       ("small F_a^2 tau_p", t2 <= median * 1.01),
                       ("large F_a^2 tau_p", t2 >= median / 1.01)):
        fit = fit_collapse_exponent(fa[mask], tau[mask], y[mask], e[mask])
        s2 = collapse_cost(2, fa[mask], tau[mask], y[mask], e[mask])[0] if mask.any() else math.nan
        s4 = collapse_cost(4, fa[mask], tau[mask], y[mask], e[mask])[0] if mask.any() else math.nan
        results[name] = {"fit": fit.to_json(), "S_k2": s2, "S_k4": s4}
        lines.append(f"{name} ({int(mask.sum())} states): k = {format_pm(fit.k.value, fit.k.err)}"
                     f" (S = {fit.cost:.3g}); S(k = 2) = {s2:.3g}, S(k = 4) = {s4:.3g}"
                     f"{'; ' + fit.reason if fit.reason else ''}")
    results["median_Fa2_tau"] = median
    return results, lines
