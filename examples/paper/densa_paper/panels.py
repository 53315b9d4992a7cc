"""Every panel of the paper: the sweep whose runs it draws, its plot and its fits."""
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

from . import figure1, figure2, figure3, figure4

SWEEPS_DIR = Path(__file__).resolve().parent.parent / "sweeps"


@dataclass(frozen=True)
class Panel:
    name: str
    sweep: str                       # examples/paper/sweeps/<sweep>[_reduced].toml
    caption: str
    plot: Callable
    fit: Optional[Callable] = None
    needs_runs: bool = False         # reads each run's thermo.csv, not only the table


PANELS = {p.name: p for p in [
    Panel("fig1a", "fig1a", "eta_r against C_a at three phi (F_a = 0.75, tau_p = 1)",
          figure1.plot_a, figure1.fit_a),
    Panel("fig1b", "fig1b", "eta_r against F_a at three phi (C_a = 0.3, tau_p = 1)",
          figure1.plot_b, figure1.fit_b),
    Panel("fig1c", "fig1c", "eta_r against tau_p at three phi (C_a = 0.3, F_a = 0.75)",
          figure1.plot_c, figure1.fit_c),
    Panel("fig1d", "fig1d", "colour map of eta_r over F_a x tau_p, phi = 0.56, C_a = 0.3",
          figure1.plot_map, figure1.fit_map),
    Panel("fig1e", "fig1e", "colour map of eta_r over F_a x tau_p, phi = 0.53, C_a = 0.3",
          figure1.plot_map, figure1.fit_map),
    Panel("fig1f", "fig1fg", "eta_r against F_a^2 tau_p (phi = 0.56, C_a = 0.3)",
          figure1.plot_f, figure1.fit_collapse),
    Panel("fig1g", "fig1fg", "eta_r against F_a^4 tau_p (phi = 0.56, C_a = 0.3)",
          figure1.plot_g, figure1.fit_collapse),
    Panel("fig2a", "fig2", "eta_r against F_a across phi_J (C_a = 1, tau_p = 1)",
          figure2.plot_a, figure2.fit_a),
    Panel("fig2b", "fig2", "divergence of F_a^m and eta_r^m; inset: the scaled collapse",
          figure2.plot_b, figure2.fit_b),
    Panel("fig3a", "fig3", "n_fc against F_a (tau_p = 1) and tau_p (F_a = 0.75), phi = 0.56",
          figure3.plot_a, figure3.fit_a),
    Panel("fig3b", "fig3", "eta_r^c and eta_r^h against F_a and tau_p, phi = 0.56",
          figure3.plot_b, figure3.fit_b),
    Panel("fig3c", "fig3", "velocity correlation length xi against F_a, phi = 0.56",
          figure3.plot_c, figure3.fit_c),
    Panel("fig4a_mu1", "fig4_mu1", "eta_r against phi per activity, mu_p = 1; phi_J fits",
          figure4.plot_a, figure4.fit_a),
    Panel("fig4a_mu0", "fig4_mu0", "eta_r against phi per activity, mu_p = 0; phi_J fits",
          figure4.plot_a, figure4.fit_a),
    Panel("fig4b", "fig4b", "eta_r against strain at phi = 0.58, activity switched on at 1.4",
          figure4.plot_b, figure4.fit_b, needs_runs=True),
    Panel("fig4c", "fig4_mu1", "mu against J per activity, mu_p = 1", figure4.plot_c),
    Panel("fig4d", "fig4_mu1", "Theta_s against J per activity, mu_p = 1", figure4.plot_d),
    Panel("fig4e", "fig4_mu1", "mu^x Theta_s / gamma against J: the constitutive law",
          figure4.plot_e, figure4.fit_e),
]}


def sweeps():
    """Sweep names in the paper's order."""
    out = []
    for p in PANELS.values():
        if p.sweep not in out:
            out.append(p.sweep)
    return out


FIGURES = ("fig1", "fig2", "fig3", "fig4", "fig4a")


def select(target):
    """Panels named by a target: 'all'; a sweep ('fig1fg', 'fig4_mu1': every panel drawn from
    its runs); a panel ('fig2b'); a figure ('fig1', 'fig4a': its panels). Raises KeyError
    naming the valid targets. A comma-separated list selects the union."""
    if "," in target:
        chosen = {}
        for t in target.split(","):
            chosen.update({p.name: p for p in select(t)})
        return list(chosen.values())
    if target == "all":
        return list(PANELS.values())
    chosen = [p for p in PANELS.values() if p.sweep == target]
    if not chosen and target in PANELS:
        chosen = [PANELS[target]]
    if not chosen and target in FIGURES:
        chosen = [p for p in PANELS.values() if p.name.startswith(target)]
    if not chosen:
        names = ", ".join(dict.fromkeys(["all", *FIGURES, *sweeps(), *PANELS]))
        raise KeyError(f"unknown panel, sweep or figure '{target}' (one of: {names})")
    return chosen


def sweep_file(sweep, reduced=False):
    return SWEEPS_DIR / f"{sweep}{'_reduced' if reduced else ''}.toml"
