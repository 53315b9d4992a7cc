"""Fig. 2: eta_r(F_a) across phi_J, the divergence of F_a^m and eta_r^m, the scaled collapse."""
import numpy as np

from . import style
from .divergence import fit_joint_divergence
from .estimate import format_pm
from .figure1 import scans
from .scan_minimum import scan_minimum

PAPER = {"alpha": 2.04, "beta": 2.64, "phi_J": 0.636}


def minima(table):
    """{phi: ScanMinimum} of eta_r along F_a."""
    return {phi: scan_minimum(x, y, e) for phi, (x, y, e) in scans(table, "active.force").items()}


def divergence(table):
    m = {phi: v for phi, v in minima(table).items() if v.ok}
    phi = np.array(list(m))
    return fit_joint_divergence(phi, [v.x.value for v in m.values()],
                                [v.x.err for v in m.values()],
                                [v.y.value for v in m.values()],
                                [v.y.err for v in m.values()]), m


def plot_a(table):
    fig, ax = style.figure(3.6, 3.8)
    data = scans(table, "active.force")
    col = style.colours(data)
    for phi, (x, y, e) in data.items():
        style.points(ax, x, y, e, color=col[phi], linestyle="-", linewidth=0.8,
                     label=f"$\\phi$ = {phi:g}")
        m = scan_minimum(x, y, e)
        if m.ok:
            style.points(ax, [m.x.value], [m.y.value], [m.y.err], xerr=[m.x.err], marker="*",
                         color=col[phi], markersize=8, markeredgecolor="black",
                         markeredgewidth=0.4)
    ax.plot([], [], "*", color="grey", markeredgecolor="black", markeredgewidth=0.4,
            label=r"($F_a^m$, $\eta_r^m$)")
    stopped = table.stopped
    if stopped is not None and len(stopped):
        for phi in sorted(stopped["system.phi"].unique()):
            rows = stopped[style.same(stopped["system.phi"], phi)]
            style.stopped_marks(ax, rows["active.force"], col.get(float(phi), "grey"))
        ax.plot([], [], "x", color="grey", label=style.STOPPED_LABEL)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(style.LABELS["active.force"])
    ax.set_ylabel(style.LABELS["eta_r"])
    style.legend_below(ax, ncol=2)
    if not data:
        style.empty_note(ax, f"no active states in {table.path.name}")
    return fig


def plot_b(table):
    fig, ax = style.figure(3.8, 3.0)
    fit, m = divergence(table)
    phi = np.array(list(m))
    right = ax.twinx()
    if len(phi):
        style.points(ax, phi, [v.x.value for v in m.values()], [v.x.err for v in m.values()],
                     color="green", label=r"$F_a^m$")
        style.points(right, phi, [v.y.value for v in m.values()], [v.y.err for v in m.values()],
                     color="red", marker="s", open_marker=True, label=r"$\eta_r^m$")
    ax.set_zorder(right.get_zorder() + 1)   # F_a^m in front of eta_r^m
    ax.patch.set_visible(False)
    if fit.ok:
        grid = np.linspace(phi.min() - 0.01, min(phi.max() + 0.01, fit.phi_j.value - 1e-3), 200)
        alpha = format_pm(fit.alpha.value, fit.alpha.err)
        ax.plot(grid, fit.force_scale(grid), color="green",
                label=f"$\\mathcal{{F}}_1$: $\\alpha$ = {alpha}")
        right.plot(grid, fit.viscosity_scale(grid), color="red",
                   label=f"$\\mathcal{{F}}_2$: $\\beta$ = {format_pm(fit.beta.value, fit.beta.err)}"
                         f", $\\phi_J$ = {format_pm(fit.phi_j.value, fit.phi_j.err)}")
        _inset(ax, table, fit)
    else:
        ax.plot([], [], " ", label=f"no fit: {fit.reason}")
    for a, label, colour in ((ax, r"$F_a^m$", "green"), (right, r"$\eta_r^m$", "red")):
        a.set_yscale("log")
        a.set_ylabel(label, color=colour)
    right.tick_params(axis="y", which="both", direction="in")
    ax.yaxis.set_ticks_position("left")
    ax.set_xlabel(style.LABELS["system.phi"])
    handles = ax.get_legend_handles_labels()
    more = right.get_legend_handles_labels()
    ax.legend(handles[0] + more[0], handles[1] + more[1], loc="upper left")
    return fig


def _inset(ax, table, fit):
    """Inset: eta_r / F_2(phi) against F_a / F_1(phi)."""
    inset = ax.inset_axes([0.6, 0.1, 0.36, 0.34])
    data = scans(table, "active.force")
    col = style.colours(data)
    for phi, (x, y, e) in data.items():
        if phi >= fit.phi_j.value:
            continue
        f1, f2 = fit.force_scale(phi), fit.viscosity_scale(phi)
        inset.plot(x / f1, y / f2, marker="o", markersize=2, linewidth=0.6, color=col[phi])
    inset.set_xscale("log")
    inset.set_yscale("log")
    inset.set_xlabel(r"$F_a/\mathcal{F}_1$", fontsize=6, labelpad=1)
    inset.set_ylabel(r"$\eta_r/\mathcal{F}_2$", fontsize=6, labelpad=1)
    inset.tick_params(labelsize=5)


def fit_b(table):
    fit, m = divergence(table)
    lines = [f"phi = {phi:g}: F_a^m = {v.x}, eta_r^m = {v.y}" for phi, v in m.items()]
    for phi, v in minima(table).items():
        if not v.ok:
            lines.append(f"phi = {phi:g}: no minimum ({v.reason})")
    lines += stopped_lines(table)
    lines.append(f"joint divergence: phi_J = {fit.phi_j}, alpha = {fit.alpha}, beta = {fit.beta}"
                 f" (chi2 = {fit.chi2:.3g}, dof = {fit.dof}; paper: alpha = {PAPER['alpha']}, "
                 f"beta = {PAPER['beta']}, phi_J = {PAPER['phi_J']})"
                 f"{'; ' + fit.reason if fit.reason else ''}")
    return {"minima": {f"phi={phi:g}": v.to_json() for phi, v in minima(table).items()},
            "divergence": fit.to_json(), "paper": PAPER}, lines


def fit_a(table):
    lines, results = [], {}
    for phi, v in minima(table).items():
        results[f"phi={phi:g}"] = v.to_json()
        lines.append(f"phi = {phi:g}: F_a^m = {v.x}, eta_r^m = {v.y}"
                     if v.ok else f"phi = {phi:g}: no minimum ({v.reason})")
    lines += stopped_lines(table)
    if not lines:
        lines.append("no scans")
    return results, lines


def stopped_lines(table):
    """One line per phi with runs the health check stopped (jammed)."""
    stopped = table.stopped
    if stopped is None or not len(stopped):
        return []
    out = []
    for phi in sorted(stopped["system.phi"].unique()):
        rows = stopped[style.same(stopped["system.phi"], phi)].sort_values("active.force")
        at = ", ".join(f"{f:.3g} (at strain {g:.3g})"
                       for f, g in zip(rows["active.force"], rows["strain"]))
        out.append(f"phi = {phi:g}: jammed, stopped at the overlap limit, at F_a = {at}")
    return out
