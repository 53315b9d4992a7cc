"""The constitutive law mu^x Theta_s = gamma F(J) of Fig. 4(e) (docs/paper.md, "Fits").

In logs the law is linear in its unknowns,

    ln Theta_s = -x ln mu + [passive] ln r + sum_j c_j (ln J - m)^j,   j = 0..degree,

with r = gamma_passive / gamma_active (gamma_active = 1) and F(J) = exp(sum_j c_j (ln J - m)^j)
a polynomial master curve in ln J (m centres it). mu and J are measured with errors as
Theta_s is, and an ordinary fit of ln Theta_s against an error-laden ln mu biases x towards 0;
so x, ln r and the c_j come from orthogonal distance regression (scipy.odr, ODRPACK) with the
errors s_q = err_q / q of ln Theta_s, ln mu and ln J, started from the weighted linear
least-squares solution. The covariance is scaled by the reduced chi^2 when it exceeds 1.
mu, J and Theta_s all divide by the pressure, so their errors are correlated; that correlation
is not in the weights. x needs states where mu is not a function of J alone (several
activities at one J); r needs passive and active states.
"""
import math
from dataclasses import dataclass, field

import numpy as np
from scipy import odr

from .estimate import NAN, Estimate


@dataclass
class ConstitutiveFit:
    x: Estimate
    ratio: Estimate          # gamma_passive / gamma_active
    chi2: float
    dof: int
    n: int
    n_passive: int
    degree: int
    reason: str = ""
    master: tuple = field(default=(), repr=False)   # (coefficients, centre)

    @property
    def ok(self):
        return self.x.ok

    def master_curve(self, j):
        """F(J), the master curve (gamma_active = 1)."""
        coef, centre = self.master
        return np.exp(np.polyval(coef, np.log(np.asarray(j, dtype=float)) - centre))

    def scaled(self, mu, theta, passive):
        """mu^x Theta_s / gamma: every state on F(J) when the law holds."""
        gamma = np.where(passive, self.ratio.value if self.ratio.ok else 1.0, 1.0)
        return np.asarray(mu) ** self.x.value * np.asarray(theta) / gamma

    def to_json(self):
        return {"x": self.x.to_json(), "gamma_passive_over_active": self.ratio.to_json(),
                "chi2": self.chi2 if math.isfinite(self.chi2) else None, "dof": self.dof,
                "points": self.n, "passive_points": self.n_passive, "degree": self.degree,
                "reason": self.reason}


def fit_constitutive(j, j_err, mu, mu_err, theta, theta_err, passive, degree=3, iterations=20):
    """Fit x, gamma_passive/gamma_active and F(J) (see the module's docstring)."""
    arrays = [np.asarray(a, dtype=float) for a in (j, j_err, mu, mu_err, theta, theta_err)]
    passive = np.asarray(passive, dtype=bool)
    keep = np.all([np.isfinite(a) for a in arrays], axis=0)
    keep &= (arrays[0] > 0) & (arrays[2] > 0) & (arrays[4] > 0)
    j, j_err, mu, mu_err, theta, theta_err = (a[keep] for a in arrays)
    passive = passive[keep]
    n, n_passive = len(j), int(passive.sum())
    both = 0 < n_passive < n
    npar = degree + 2 + (1 if both else 0)
    if n - npar < 1:
        return ConstitutiveFit(NAN, NAN, math.nan, 0, n, n_passive, degree,
                               reason=f"{n} points for {npar} parameters")
    lj, lm, lt = np.log(j), np.log(mu), np.log(theta)
    sj, sm, st = j_err / j, mu_err / mu, theta_err / theta
    centre = float(np.mean(lj))
    z = lj - centre
    poly = np.vander(z, degree + 1)
    columns = [-lm[:, None]] + ([passive[:, None].astype(float)] if both else []) + [poly]
    a = np.hstack(columns)
    sigma = np.sqrt(st ** 2 + sm ** 2)
    aw = a / sigma[:, None]
    if np.linalg.cond(aw) > 1e10:
        return ConstitutiveFit(NAN, NAN, math.nan, n - npar, n, n_passive, degree,
                               reason="x is not determined: mu is a function of J alone here")
    start, *_ = np.linalg.lstsq(aw, lt / sigma, rcond=None)
    group = passive.astype(float)

    def law(beta, inputs):
        lmu, zj = inputs
        value = -beta[0] * lmu + np.polyval(beta[-(degree + 1):], zj)
        return value + beta[1] * group if both else value

    data = odr.RealData(np.vstack([lm, z]), lt, sx=np.vstack([sm, sj]), sy=st)
    out = odr.ODR(data, odr.Model(law), beta0=start, maxit=200).run()
    coef = out.beta
    chi2 = float(out.sum_square)
    dof = n - npar
    cov = out.cov_beta * max(1.0, chi2 / dof)
    errs = np.sqrt(np.diag(cov))
    if both:
        r = math.exp(coef[1])
        ratio = Estimate(r, r * errs[1])
        reason = ""
    else:
        ratio = NAN
        reason = "gamma_passive / gamma_active needs passive and active states"
    return ConstitutiveFit(Estimate(float(coef[0]), float(errs[0])), ratio, chi2, dof, n,
                           n_passive, degree, reason, master=(coef[-(degree + 1):], centre))
