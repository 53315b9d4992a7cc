"""The T_eff collapse exponent k on data that collapse exactly in F_a^k tau_p."""
import numpy as np
import pytest

from densa_paper.collapse import collapse_cost, fit_collapse_exponent

FA, TAU = (a.ravel() for a in np.meshgrid(np.logspace(-1, 1, 7), np.logspace(-1, 1, 5)))


def master(temperature):
    """A plateau at low T_eff falling to a floor (a tanh in ln T)."""
    return np.exp(5.0 - 1.2 * np.tanh(0.35 * (np.log(temperature) + 1.0)))


def observed(k, rel, rng, fa=FA, tau=TAU):
    y = master(fa ** k * tau) * np.exp(rel * rng.standard_normal(len(fa)))
    return y, rel * y


def test_recovers_k_of_data_that_collapse_in_fa_to_the_k_times_tau():
    rng = np.random.default_rng(20)
    for k in (2.0, 4.0):
        y, e = observed(k, 0.05, rng)
        fit = fit_collapse_exponent(FA, TAU, y, e)
        assert fit.ok and not fit.at_edge
        assert abs(fit.k.value - k) < 3 * fit.k.err, (k, fit.k)
        assert 0 < fit.k.err < 0.5
        assert fit.cost < 3.0


def test_the_right_k_collapses_within_the_error_bars_and_the_wrong_one_does_not():
    rng = np.random.default_rng(21)
    y, e = observed(4.0, 0.05, rng)
    good, pairs = collapse_cost(4.0, FA, TAU, y, e)
    bad, _ = collapse_cost(2.0, FA, TAU, y, e)
    assert pairs > len(FA)
    assert good < 2.0 < 10.0 < bad


def test_error_bars_cover_the_truth_about_68_percent_of_the_time():
    rng = np.random.default_rng(22)
    hits, trials = 0, 40
    for _ in range(trials):
        y, e = observed(4.0, 0.05, rng)
        fit = fit_collapse_exponent(FA, TAU, y, e, k_range=(2.0, 6.0), resamples=50)
        hits += abs(fit.k.value - 4.0) < fit.k.err
    # 40 trials: the binomial spread of the fraction alone is +-0.07 (150 trials of 100
    # resamples each gave 0.65 for k = 4 and 0.71 for k = 2).
    assert 0.45 < hits / trials < 0.90


def test_points_on_lines_of_constant_fa2_tau_as_in_the_fig1fg_sweep():
    t2 = np.repeat([0.1, 1.0, 10.0], 4)
    tau = np.tile([0.1, 0.5, 2.5, 12.5], 3)
    fa = np.sqrt(t2 / tau)
    rng = np.random.default_rng(23)
    y, e = observed(4.0, 0.03, rng, fa, tau)
    fit = fit_collapse_exponent(fa, tau, y, e)
    assert abs(fit.k.value - 4.0) < 3 * fit.k.err


def test_k_is_not_determined_without_scans_at_two_persistence_times():
    y = master(FA ** 4)
    fit = fit_collapse_exponent(FA, np.ones_like(FA), y, 0.05 * y)
    assert not fit.ok and "two tau_p" in fit.reason
    assert fit.to_json()["k"]["value"] is None


def test_bootstrap_is_deterministic():
    rng = np.random.default_rng(24)
    y, e = observed(4.0, 0.05, rng)
    a = fit_collapse_exponent(FA, TAU, y, e, resamples=30)
    b = fit_collapse_exponent(FA, TAU, y, e, resamples=30)
    assert a.k == b.k
    assert a.k.value == pytest.approx(4.0, abs=3 * a.k.err)
