"""The exponent x and gamma_passive/gamma_active of mu^x Theta_s = gamma F(J), known answers."""
import numpy as np
import pytest

from densa_paper.constitutive import fit_constitutive

J = np.logspace(-4, -1, 8)


def master(j):
    """A smooth, not polynomial, F(J)."""
    return 0.4 * j ** 0.6 / (1.0 + (j / 0.01) ** 0.3)


def states(x, ratio, rel, rng, groups=(0.0, 0.3, 0.6, 1.0)):
    """Passive (group 0) and active states: mu differs between groups at one J."""
    rows = []
    for g, c in enumerate(groups):
        mu = (0.3 + 0.7 * J ** 0.35) * (1.0 + c)
        gamma = ratio if g == 0 else 1.0
        theta = gamma * master(J) / mu ** x
        for q in (mu, theta):
            q *= np.exp(rel * rng.standard_normal(len(J)))
        rows.append((J.copy(), mu, theta, np.full(len(J), g == 0)))
    j, mu, theta, passive = (np.concatenate(c) for c in zip(*rows))
    return j, rel * j, mu, rel * mu, theta, rel * theta, passive


def test_recovers_the_exponent_and_the_ratio_of_gammas_within_their_errors():
    rng = np.random.default_rng(30)
    fit = fit_constitutive(*states(1.65, 2.0, 0.03, rng))
    assert fit.ok and fit.n == 32 and fit.n_passive == 8
    assert abs(fit.x.value - 1.65) < 3 * fit.x.err
    assert abs(fit.ratio.value - 2.0) < 3 * fit.ratio.err
    assert fit.x.err < 0.3 and fit.ratio.err < 0.5


def test_noise_free_states_collapse_onto_the_master_curve():
    args = states(1.65, 2.0, 0.0, np.random.default_rng(31))
    j, _, mu, _, theta, _, passive = args
    e = [0.01 * a for a in (j, mu, theta)]
    fit = fit_constitutive(j, e[0], mu, e[1], theta, e[2], passive)
    assert fit.x.value == pytest.approx(1.65, abs=0.02)
    assert fit.ratio.value == pytest.approx(2.0, rel=0.02)
    collapsed = fit.scaled(mu, theta, passive) / fit.master_curve(j)
    assert np.allclose(collapsed, 1.0, atol=0.03)


def test_error_bars_cover_the_truth_about_68_percent_of_the_time():
    rng = np.random.default_rng(32)
    hits_x = hits_r = 0
    trials = 200
    for _ in range(trials):
        fit = fit_constitutive(*states(1.65, 2.0, 0.03, rng))
        hits_x += abs(fit.x.value - 1.65) < fit.x.err
        hits_r += abs(fit.ratio.value - 2.0) < fit.ratio.err
    assert 0.55 < hits_x / trials < 0.85
    assert 0.55 < hits_r / trials < 0.85


def test_without_passive_states_there_is_no_ratio():
    j, je, mu, me, th, te, passive = states(1.65, 2.0, 0.03, np.random.default_rng(33))
    a = ~passive
    fit = fit_constitutive(j[a], je[a], mu[a], me[a], th[a], te[a], passive[a])
    assert fit.ok and not fit.ratio.ok and "passive and active" in fit.reason
    assert abs(fit.x.value - 1.65) < 3 * fit.x.err


def test_one_activity_alone_does_not_determine_the_exponent():
    j, je, mu, me, th, te, passive = states(1.65, 2.0, 0.03, np.random.default_rng(34))
    p = passive
    alone = fit_constitutive(j[p], je[p], mu[p], me[p], th[p], te[p], passive[p])
    every = fit_constitutive(j, je, mu, me, th, te, passive)
    assert alone.x.err > 5 * every.x.err
    flat = np.full(p.sum(), 0.5)
    degenerate = fit_constitutive(j[p], je[p], flat, 0.01 * flat, th[p], te[p], passive[p])
    assert not degenerate.ok and "function of J alone" in degenerate.reason


def test_ordinary_least_squares_biases_the_exponent_where_odr_does_not():
    """Why the fit is ODR: mu carries noise, and a least-squares fit of ln Theta_s on a noisy
    ln mu (x's column) attenuates x. Over 200 data sets the least-squares x falls short of the
    truth by more than its spread allows; the ODR x does not."""
    rng = np.random.default_rng(35)
    ols, odr = [], []
    for _ in range(200):
        j, je, mu, me, th, te, passive = states(1.65, 2.0, 0.03, rng)
        odr.append(fit_constitutive(j, je, mu, me, th, te, passive).x.value)
        z = np.log(j) - np.log(j).mean()
        a = np.column_stack([-np.log(mu), passive.astype(float), np.vander(z, 4)])
        s = np.hypot(te / th, me / mu)
        ols.append(np.linalg.lstsq(a / s[:, None], np.log(th) / s, rcond=None)[0][0])
    spread = np.std(odr) / np.sqrt(len(odr))
    assert np.mean(ols) < 1.65 - 5 * spread
    assert abs(np.mean(odr) - 1.65) < 3 * spread
