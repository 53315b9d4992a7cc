"""What every panel shares: figure size, markers, error bars, colours, saving as PNG and PDF."""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# A jammed state in the hard-sphere limit: the paper's grey region of Fig. 4(b) (eta_r ~ 4e4).
# States above it are drawn open and left out of the divergence and constitutive fits.
ETA_JAMMED = 1.0e4

LABELS = {
    "eta_r": r"$\eta_r$", "eta_r_contact": r"$\eta_r^c$", "eta_r_hydro": r"$\eta_r^h$",
    "n_fc": r"$n_{fc}$", "xi": r"$\xi$", "mu": r"$\mu$", "J": r"$J$",
    "theta_s": r"$\Theta_s$", "system.phi": r"$\phi$", "active.fraction": r"$C_a$",
    "active.force": r"$F_a$", "active.persistence": r"$\tau_p$", "strain": r"$\gamma$",
}

plt.rcParams.update({
    "font.size": 9, "axes.labelsize": 10, "legend.fontsize": 7, "legend.frameon": False,
    "xtick.direction": "in", "ytick.direction": "in", "xtick.top": True, "ytick.right": True,
    "savefig.dpi": 200, "figure.dpi": 100, "lines.markersize": 4,
})


def figure(width=3.6, height=3.0):
    fig, ax = plt.subplots(figsize=(width, height), constrained_layout=True)
    return fig, ax


def points(ax, x, y, yerr=None, xerr=None, open_marker=False, **kw):
    """Markers with error bars (error bars that would cross zero on a log axis are clipped)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    kw.setdefault("marker", "o")
    kw.setdefault("linestyle", "none")
    kw.setdefault("capsize", 1.5)
    kw.setdefault("elinewidth", 0.8)
    if open_marker:
        kw["markerfacecolor"] = "white"
    yerr = _clip(y, yerr) if yerr is not None else None
    xerr = _clip(x, xerr) if xerr is not None else None
    return ax.errorbar(x, y, yerr=yerr, xerr=xerr, **kw)


def _clip(v, err):
    """Asymmetric bars: the lower one no longer than 99 % of the value (log axes)."""
    err = np.nan_to_num(np.asarray(err, float), nan=0.0)
    return np.vstack([np.minimum(err, 0.99 * np.abs(v)), err])


def stopped_marks(ax, x, color, label=None):
    """Runs stopped by the health check (jammed): crosses along the top of the axes at x."""
    x = np.asarray(x, float)
    if not len(x):
        return
    ax.plot(x, np.full(len(x), 0.96), linestyle="none", marker="x", color=color, markersize=5,
            transform=ax.get_xaxis_transform(), clip_on=False, label=label)


STOPPED_LABEL = "run stopped at the overlap limit (jammed)"


def legend_below(ax, **kw):
    """A legend under the axes, for panels whose labels carry fitted parameters."""
    kw.setdefault("fontsize", 6)
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.2), **kw)


def colours(values, cmap="viridis"):
    """One colour per value, in the order of the sorted values."""
    values = sorted(set(values))
    cm = plt.get_cmap(cmap)
    n = max(len(values) - 1, 1)
    return {v: cm(0.9 * i / n) for i, v in enumerate(values)}


def save(fig, out_dir, name):
    """Write out_dir/name.png and out_dir/name.pdf; returns the two paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{name}.png", out / f"{name}.pdf"]
    for p in paths:
        fig.savefig(p)
    plt.close(fig)
    return paths


def empty_note(ax, text):
    """A panel whose table holds none of its data says so instead of drawing empty axes."""
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=8,
            wrap=True)


def same(a, b):
    """Equality of two config values read back from text (floats to 1e-9 relative)."""
    return np.isclose(np.asarray(a, float), b, rtol=1e-9, atol=1e-12)
