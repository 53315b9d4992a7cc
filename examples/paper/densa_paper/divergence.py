"""Power-law divergences at a critical volume fraction (docs/paper.md, "Fits").

    y(phi) = A (phi_J - phi)^(-beta)

is fitted as ln y = ln A - beta ln(phi_J - phi) by weighted least squares, each point weighted
by the standard error of ln y, sigma_ln = err / y. In log space the residuals of a quantity
whose block errors are a roughly constant fraction of its value (eta_r, F_a^m) are
homoscedastic, the fit is not dominated by the largest values near phi_J, and sigma_ln is the
first-order error of ln y. The covariance is that of the weighted fit, scaled by the reduced
chi^2 when it exceeds 1 (the scatter then says more about the errors than the error bars do).
The same model gives phi_J from eta_r(phi) (Fig. 4(a)) and the divergence of F_a^m and eta_r^m
(Fig. 2(b)), where one phi_J may be shared between the two.
"""
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from .estimate import NAN, Estimate


@dataclass
class DivergenceFit:
    phi_j: Estimate
    exponent: Estimate          # beta (alpha for F_a^m); err 0 when held fixed
    amplitude: Estimate         # A
    chi2: float
    dof: int
    n: int
    exponent_fixed: bool
    at_bound: bool = False      # phi_J ended on a bound: its error bar means nothing
    reason: str = ""
    covariance: np.ndarray = field(default=None, repr=False)   # of (ln A, exponent, phi_J)

    @property
    def ok(self):
        return self.phi_j.ok

    def curve(self, phi):
        """The fitted y at phi (NaN at and above phi_J)."""
        phi = np.asarray(phi, dtype=float)
        gap = self.phi_j.value - phi
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(gap > 0, self.amplitude.value * gap ** -self.exponent.value, np.nan)

    def to_json(self):
        return {"phi_J": self.phi_j.to_json(), "exponent": self.exponent.to_json(),
                "amplitude": self.amplitude.to_json(), "exponent_fixed": self.exponent_fixed,
                "chi2": _num(self.chi2), "dof": self.dof, "points": self.n,
                "phi_J_at_bound": self.at_bound, "reason": self.reason}


def _num(x):
    return float(x) if math.isfinite(x) else None


def _clean(phi, y, yerr):
    phi, y, yerr = (np.asarray(a, dtype=float) for a in (phi, y, yerr))
    keep = np.isfinite(phi) & np.isfinite(y) & np.isfinite(yerr) & (y > 0) & (yerr > 0)
    return phi[keep], np.log(y[keep]), yerr[keep] / y[keep]


def _scale(chi2, dof):
    return max(1.0, chi2 / dof) if dof > 0 else 1.0


def _start_phi_j(phi, lny, s, exponent, phi_j_max):
    """The best phi_J on a grid above the largest phi, with ln A (and beta) solved linearly."""
    top = phi.max()
    gaps = np.geomspace(1e-4, max(phi_j_max - top, 2e-4), 60)
    best = (math.inf, top + gaps[0], 1.0 if exponent is None else exponent)
    w = 1.0 / s ** 2
    for g in gaps:
        t = -np.log(top + g - phi)
        if exponent is None:
            a = np.vstack([np.ones_like(t), t]).T
            coef = np.linalg.lstsq(a * np.sqrt(w)[:, None], lny * np.sqrt(w), rcond=None)[0]
            res = lny - a @ coef
            b = coef[1]
        else:
            lna = np.sum(w * (lny - exponent * t)) / np.sum(w)
            res = lny - lna - exponent * t
            b = exponent
        chi2 = float(np.sum(w * res ** 2))
        if chi2 < best[0] and b > 0:
            best = (chi2, top + g, b)
    return best[1], best[2]


def fit_divergence(phi, y, yerr, exponent=None, phi_j_max=1.0):
    """Fit y = A (phi_J - phi)^(-exponent); exponent=None fits it, a number holds it fixed."""
    phi, lny, s = _clean(phi, y, yerr)
    free = exponent is None
    npar = 3 if free else 2
    n = len(phi)
    if n < npar:
        return DivergenceFit(NAN, NAN, NAN, math.nan, 0, n, not free,
                             reason=f"{n} points for {npar} parameters")
    phi_j0, b0 = _start_phi_j(phi, lny, s, exponent, phi_j_max)
    lo_phi_j = phi.max() + 1e-6

    def unpack(p):
        return (p[0], p[1], p[2]) if free else (p[0], exponent, p[1])

    def residuals(p):
        lna, b, pj = unpack(p)
        return (lny - (lna - b * np.log(pj - phi))) / s

    lna0 = float(np.mean(lny + b0 * np.log(phi_j0 - phi)))
    p0 = [lna0, b0, phi_j0] if free else [lna0, phi_j0]
    lower = [-np.inf, 0.0, lo_phi_j] if free else [-np.inf, lo_phi_j]
    upper = [np.inf, np.inf, phi_j_max] if free else [np.inf, phi_j_max]
    p0[-1] = min(max(p0[-1], lo_phi_j + 1e-9), phi_j_max - 1e-9)
    sol = least_squares(residuals, p0, bounds=(lower, upper), x_scale="jac", method="trf")
    chi2 = float(np.sum(sol.fun ** 2))
    dof = n - npar
    cov = _covariance(sol.jac) * _scale(chi2, dof)
    errs = np.sqrt(np.diag(cov))
    lna, b, pj = unpack(sol.x)
    at_bound = bool(pj - lo_phi_j < 1e-6 or phi_j_max - pj < 1e-6)
    full_cov = np.zeros((3, 3))
    idx = [0, 1, 2] if free else [0, 2]
    full_cov[np.ix_(idx, idx)] = cov
    amp = math.exp(lna)
    return DivergenceFit(
        phi_j=Estimate(pj, errs[-1]),
        exponent=Estimate(b, errs[1] if free else 0.0),
        amplitude=Estimate(amp, amp * errs[0]),
        chi2=chi2, dof=dof, n=n, exponent_fixed=not free, at_bound=at_bound,
        reason="phi_J on a bound of the fit" if at_bound else "", covariance=full_cov)


def _covariance(jac):
    jtj = jac.T @ jac
    try:
        return np.linalg.inv(jtj)
    except np.linalg.LinAlgError:
        return np.full(jtj.shape, np.nan)


@dataclass
class JointDivergenceFit:
    """F_a^m = A1 (phi_J - phi)^-alpha and eta_r^m = A2 (phi_J - phi)^-beta, one phi_J."""
    phi_j: Estimate
    alpha: Estimate
    beta: Estimate
    amplitude_force: Estimate
    amplitude_viscosity: Estimate
    chi2: float
    dof: int
    n: int
    at_bound: bool = False
    reason: str = ""

    @property
    def ok(self):
        return self.phi_j.ok

    def force_scale(self, phi):
        """F_1(phi) = A1 (phi_J - phi)^-alpha."""
        gap = self.phi_j.value - np.asarray(phi)
        return self.amplitude_force.value * gap ** -self.alpha.value

    def viscosity_scale(self, phi):
        """F_2(phi) = A2 (phi_J - phi)^-beta."""
        gap = self.phi_j.value - np.asarray(phi)
        return self.amplitude_viscosity.value * gap ** -self.beta.value

    def to_json(self):
        return {"phi_J": self.phi_j.to_json(), "alpha": self.alpha.to_json(),
                "beta": self.beta.to_json(), "A_force": self.amplitude_force.to_json(),
                "A_viscosity": self.amplitude_viscosity.to_json(), "chi2": _num(self.chi2),
                "dof": self.dof, "points": self.n, "phi_J_at_bound": self.at_bound,
                "reason": self.reason}


def fit_joint_divergence(phi, force, force_err, eta, eta_err, phi_j_max=1.0):
    """Fit F_a^m(phi) and eta_r^m(phi) together with one phi_J (Fig. 2(b))."""
    p1, l1, s1 = _clean(phi, force, force_err)
    p2, l2, s2 = _clean(phi, eta, eta_err)
    n = len(p1) + len(p2)
    if len(p1) < 2 or len(p2) < 2 or n < 6:
        return JointDivergenceFit(NAN, NAN, NAN, NAN, NAN, math.nan, 0, n,
                                  reason=f"{len(p1)} minima of F_a and {len(p2)} of eta_r")
    f1 = fit_divergence(np.r_[p1], np.exp(l1), np.exp(l1) * s1, phi_j_max=phi_j_max)
    f2 = fit_divergence(np.r_[p2], np.exp(l2), np.exp(l2) * s2, phi_j_max=phi_j_max)
    lo_phi_j = max(p1.max(), p2.max()) + 1e-6
    starts = [f.phi_j.value for f in (f1, f2) if f.ok] or [lo_phi_j + 0.01]
    pj0 = min(max(float(np.mean(starts)), lo_phi_j + 1e-9), phi_j_max - 1e-9)
    a0 = f1.exponent.value if f1.ok else 2.0
    b0 = f2.exponent.value if f2.ok else 2.0

    def residuals(p):
        la1, a, la2, b, pj = p
        return np.r_[(l1 - (la1 - a * np.log(pj - p1))) / s1,
                     (l2 - (la2 - b * np.log(pj - p2))) / s2]

    p0 = [float(np.mean(l1 + a0 * np.log(pj0 - p1))), a0,
          float(np.mean(l2 + b0 * np.log(pj0 - p2))), b0, pj0]
    sol = least_squares(residuals, p0, method="trf", x_scale="jac",
                        bounds=([-np.inf, 0, -np.inf, 0, lo_phi_j],
                                [np.inf, np.inf, np.inf, np.inf, phi_j_max]))
    chi2 = float(np.sum(sol.fun ** 2))
    dof = n - 5
    errs = np.sqrt(np.diag(_covariance(sol.jac) * _scale(chi2, dof)))
    la1, a, la2, b, pj = sol.x
    at_bound = bool(pj - lo_phi_j < 1e-6 or phi_j_max - pj < 1e-6)
    return JointDivergenceFit(
        phi_j=Estimate(pj, errs[4]), alpha=Estimate(a, errs[1]), beta=Estimate(b, errs[3]),
        amplitude_force=Estimate(math.exp(la1), math.exp(la1) * errs[0]),
        amplitude_viscosity=Estimate(math.exp(la2), math.exp(la2) * errs[2]),
        chi2=chi2, dof=dof, n=n, at_bound=at_bound,
        reason="phi_J on a bound of the fit" if at_bound else "")
