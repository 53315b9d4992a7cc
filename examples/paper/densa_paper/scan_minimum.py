"""The minimum of a scan eta_r(F_a) or eta_r(tau_p): F_a^m and eta_r^m (docs/paper.md, "Fits").

A weighted least-squares parabola in (u, v) = (log10 x, ln y),

    v = c0 + c1 (u - u0) + c2 (u - u0)^2,

through the lowest point and `half_width` neighbours on each side (u0 the lowest point's u;
weights 1/sigma_v^2 with sigma_v = err / y). Its vertex is the minimum,

    u_m = u0 - c1 / (2 c2),   v_m = c0 - c1^2 / (4 c2),

with the uncertainties of (c0, c1, c2) propagated to first order (the gradient of u_m and v_m),
the covariance scaled by the reduced chi^2 when it exceeds 1. The scan must bracket its
minimum: a lowest point at either end, a parabola that opens downwards or a vertex outside
the points fitted gives no minimum (NaN), with the reason.
"""
import math
from dataclasses import dataclass

import numpy as np

from .estimate import NAN, Estimate


@dataclass
class ScanMinimum:
    x: Estimate            # F_a^m (or tau_p^m), the error from that of log10 x
    y: Estimate            # eta_r^m
    log10_x: Estimate
    points: int
    chi2: float
    dof: int
    reason: str = ""
    lowest_x: float = math.nan   # the lowest point itself, whatever the fit
    lowest_y: float = math.nan
    window: tuple = (math.nan, math.nan)
    coefficients: tuple = ()     # (u0, c0, c1, c2) of the parabola

    @property
    def ok(self):
        return self.x.ok

    def parabola(self, x):
        """The fitted y at x, drawn over the window only (NaN outside)."""
        u0, c0, c1, c2 = self.coefficients
        x = np.asarray(x, dtype=float)
        du = np.log10(x) - u0
        inside = (x >= self.window[0]) & (x <= self.window[1])
        return np.where(inside, np.exp(c0 + c1 * du + c2 * du ** 2), np.nan)

    def to_json(self):
        return {"x": self.x.to_json(), "y": self.y.to_json(), "log10_x": self.log10_x.to_json(),
                "points": self.points, "chi2": self.chi2 if math.isfinite(self.chi2) else None,
                "dof": self.dof, "reason": self.reason,
                "lowest": {"x": _num(self.lowest_x), "y": _num(self.lowest_y)}}


def _num(x):
    return float(x) if math.isfinite(x) else None


def _none(reason, n, lowest=(math.nan, math.nan)):
    return ScanMinimum(NAN, NAN, NAN, n, math.nan, 0, reason, lowest[0], lowest[1])


def scan_minimum(x, y, yerr, half_width=2):
    """Minimum of y(x) over a scan in x > 0 (see the module's docstring)."""
    x, y, yerr = (np.asarray(a, dtype=float) for a in (x, y, yerr))
    keep = np.isfinite(x) & np.isfinite(y) & np.isfinite(yerr) & (x > 0) & (y > 0) & (yerr > 0)
    x, y, yerr = x[keep], y[keep], yerr[keep]
    order = np.argsort(x)
    x, y, yerr = x[order], y[order], yerr[order]
    n = len(x)
    if n < 3:
        return _none(f"{n} points: a minimum needs at least 3", n)
    i0 = int(np.argmin(y))
    lowest = (float(x[i0]), float(y[i0]))
    if i0 == 0 or i0 == n - 1:
        end = "first" if i0 == 0 else "last"
        return _none(f"the lowest point is the scan's {end}: the minimum is not bracketed", n,
                     lowest)
    lo, hi = max(0, i0 - half_width), min(n, i0 + half_width + 1)
    u = np.log10(x[lo:hi])
    u0 = math.log10(x[i0])
    du = u - u0
    v = np.log(y[lo:hi])
    s = yerr[lo:hi] / y[lo:hi]
    a = np.vstack([np.ones_like(du), du, du ** 2]).T
    w = 1.0 / s
    coef, *_ = np.linalg.lstsq(a * w[:, None], v * w, rcond=None)
    c0, c1, c2 = coef
    chi2 = float(np.sum(((v - a @ coef) * w) ** 2))
    dof = len(u) - 3
    cov = np.linalg.inv((a * w[:, None] ** 2).T @ a)
    if dof > 0:
        cov *= max(1.0, chi2 / dof)
    if c2 <= 0:
        return _none("the fitted parabola has no minimum (it opens downwards)", n, lowest)
    um = u0 - c1 / (2 * c2)
    vm = c0 - c1 ** 2 / (4 * c2)
    if not (u[0] <= um <= u[-1]):
        return _none("the fitted minimum lies outside the points fitted", n, lowest)
    gu = np.array([0.0, -1.0 / (2 * c2), c1 / (2 * c2 ** 2)])
    gv = np.array([1.0, -c1 / (2 * c2), c1 ** 2 / (4 * c2 ** 2)])
    su = math.sqrt(gu @ cov @ gu)
    sv = math.sqrt(gv @ cov @ gv)
    xm, ym = 10.0 ** um, math.exp(vm)
    return ScanMinimum(x=Estimate(xm, xm * math.log(10) * su), y=Estimate(ym, ym * sv),
                       log10_x=Estimate(um, su), points=len(u), chi2=chi2, dof=dof,
                       lowest_x=lowest[0], lowest_y=lowest[1],
                       window=(float(x[lo]), float(x[hi - 1])), coefficients=(u0, c0, c1, c2))
