"""The effective-temperature collapse: eta_r as one function of F_a^k tau_p (Fig. 1(f)-(g)).

For a trial exponent k every state point maps to t = ln(F_a^k tau_p) = k ln F_a + ln tau_p and
v = ln eta_r (error sigma = err / eta_r). The points fall into scans of F_a at one tau_p each.
The collapse cost is the Houdayer-Hartmann measure (Phys. Rev. B 70, 014418 (2004)): every
point is compared with the straight-line interpolation, in (t, v), of every other scan whose
range of t holds it,

    S(k) = (1 / M) sum_(i, scan h) (v_i - Y_h(t_i))^2 / (sigma_i^2 + dY_h(t_i)^2),

M the number of such pairs and dY_h the interpolation's error from its two end points. S is ~1
when the scans fall on one curve within their error bars and grows as they separate; it needs
no model of the master curve. The best k minimises S over `k_range` (a scan at `step`, at
least `min_pairs` pairs); its uncertainty is the standard deviation of the best k over a
parametric bootstrap (each eta_r redrawn from its error bar, `resamples` times, fixed seed).
"""
import math
from dataclasses import dataclass, field

import numpy as np

from .estimate import NAN, Estimate


def _clean(fa, tau, y, yerr):
    fa, tau, y, yerr = (np.asarray(a, dtype=float) for a in (fa, tau, y, yerr))
    keep = (np.isfinite(fa) & np.isfinite(tau) & np.isfinite(y) & np.isfinite(yerr)
            & (fa > 0) & (tau > 0) & (y > 0) & (yerr > 0))
    return np.log(fa[keep]), np.log(tau[keep]), np.log(y[keep]), yerr[keep] / y[keep]


def _scans(lt):
    """Index arrays of the points sharing one tau_p (to 1e-9 in ln tau_p)."""
    key = np.round(lt, 9)
    return [np.flatnonzero(key == u) for u in np.unique(key)]


class _Cost:
    """S(k) for a vector of k at once (the scans' ordering in t is that of F_a for k > 0)."""

    def __init__(self, lf, lt, s):
        self.lf, self.lt, self.s = lf, lt, s
        self.scans = []
        for h in _scans(lt):
            if len(h) < 2:
                continue
            h = h[np.argsort(lf[h])]
            others = np.setdiff1d(np.arange(len(lf)), h)
            self.scans.append((h, others))

    def __call__(self, ks, v):
        ks = np.atleast_1d(np.asarray(ks, dtype=float))
        total = np.zeros(len(ks))
        pairs = np.zeros(len(ks))
        for h, others in self.scans:
            th = ks[None, :] * self.lf[h][:, None] + self.lt[h][:, None]          # (m, K)
            ti = ks[None, :] * self.lf[others][:, None] + self.lt[others][:, None]  # (o, K)
            inside = (ti >= th[0]) & (ti <= th[-1])
            j = np.clip((th[None, :, :] <= ti[:, None, :]).sum(axis=1), 1, len(h) - 1)
            cols = np.arange(len(ks))[None, :]
            t0, t1 = th[j - 1, cols], th[j, cols]
            span = np.where(t1 > t0, t1 - t0, 1.0)
            w = np.where(t1 > t0, (ti - t0) / span, 0.5)
            vh, sh = v[h], self.s[h]
            y = (1 - w) * vh[j - 1] + w * vh[j]
            dy2 = (1 - w) ** 2 * sh[j - 1] ** 2 + w ** 2 * sh[j] ** 2
            r2 = (v[others][:, None] - y) ** 2 / (self.s[others][:, None] ** 2 + dy2)
            total += np.where(inside, r2, 0.0).sum(axis=0)
            pairs += inside.sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(pairs > 0, total / np.maximum(pairs, 1), np.inf), pairs


def _scan(cost, v, lo, hi, step, min_pairs):
    ks = np.arange(lo, hi + 0.5 * step, step)
    c, p = cost(ks, v)
    c = np.where(p >= min_pairs, c, np.inf)
    i = int(np.argmin(c))
    return float(ks[i]), float(c[i])


@dataclass
class CollapseFit:
    k: Estimate
    cost: float                  # S at the best k
    pairs: int
    n: int
    scans: int
    k_range: tuple
    at_edge: bool = False
    reason: str = ""
    profile: tuple = field(default=((), ()), repr=False)   # (k values, S values)

    @property
    def ok(self):
        return self.k.ok

    def to_json(self):
        return {"k": self.k.to_json(), "S": _num(self.cost), "pairs": self.pairs,
                "points": self.n, "scans": self.scans, "k_range": list(self.k_range),
                "k_at_edge_of_range": self.at_edge, "reason": self.reason}


def _num(x):
    return float(x) if math.isfinite(x) else None


def collapse_cost(k, fa, tau, y, yerr):
    """S(k) and the number of pairs compared (see the module's docstring)."""
    lf, lt, v, s = _clean(fa, tau, y, yerr)
    cost, pairs = _Cost(lf, lt, s)([k], v)
    return float(cost[0]), int(pairs[0])


def fit_collapse_exponent(fa, tau, y, yerr, k_range=(0.0, 8.0), step=0.01, min_pairs=3,
                          resamples=200, seed=0):
    """The k that best collapses eta_r against F_a^k tau_p (see the module's docstring)."""
    lf, lt, v, s = _clean(fa, tau, y, yerr)
    n = len(v)
    scans = _scans(lt)
    multi = sum(len(h) >= 2 for h in scans)
    if len(scans) < 2 or multi < 1:
        return CollapseFit(NAN, math.nan, 0, n, len(scans), tuple(k_range),
                           reason=f"{len(scans)} values of tau_p with {multi} scans of F_a: "
                                  "k needs scans at two tau_p or more")
    cost = _Cost(lf, lt, s)

    def best(values, lo, hi):
        """The k of least S in [lo, hi]: a scan at 5 * step, then at step around its best."""
        k, c = _scan(cost, values, lo, hi, 5 * step, min_pairs)
        if np.isfinite(c):
            k, c = _scan(cost, values, max(lo, k - 5 * step), min(hi, k + 5 * step), step,
                         min_pairs)
        return k, c

    k_best, s_best = best(v, *k_range)
    if not np.isfinite(s_best):
        return CollapseFit(NAN, math.nan, 0, n, len(scans), tuple(k_range),
                           reason="no k in the range makes the scans overlap")
    rng = np.random.default_rng(seed)
    # Each resample searches a window around the best k wide enough for its spread (a
    # resample's best k at the window's edge widens the window for the rest).
    half = 1.0
    boot = []
    for _ in range(resamples):
        redrawn = v + s * rng.standard_normal(n)
        lo, hi = max(k_range[0], k_best - half), min(k_range[1], k_best + half)
        kb, _ = best(redrawn, lo, hi)
        if (kb <= lo + step and lo > k_range[0]) or (kb >= hi - step and hi < k_range[1]):
            kb, _ = best(redrawn, *k_range)
            half = max(half, 2 * abs(kb - k_best))
        boot.append(kb)
    at_edge = bool(k_best <= k_range[0] + step or k_best >= k_range[1] - step)
    pairs = int(cost([k_best], v)[1][0])
    ks = np.arange(k_range[0], k_range[1] + 0.5 * step, 5 * step)
    profile = np.where(cost(ks, v)[1] >= min_pairs, cost(ks, v)[0], np.inf)
    return CollapseFit(Estimate(k_best, float(np.std(boot, ddof=1))), float(s_best),
                       pairs, n, len(scans), tuple(k_range), at_edge=at_edge,
                       reason="the best k is at an end of the range scanned" if at_edge else "",
                       profile=(ks, profile))
