"""phi_J, beta and the joint divergence of F_a^m and eta_r^m on data with known answers."""
import numpy as np
import pytest

from densa_paper.divergence import fit_divergence, fit_joint_divergence

PHI = np.array([0.45, 0.48, 0.50, 0.52, 0.54, 0.55, 0.56, 0.57])


def noisy(y, rel, rng):
    """y with relative Gaussian noise of size rel, and the error bar rel * y of each point."""
    obs = y * np.exp(rel * rng.standard_normal(len(y)))
    return obs, rel * obs


def test_recovers_phi_j_and_beta_within_their_errors():
    rng = np.random.default_rng(1)
    y, e = noisy(2.0 * (0.585 - PHI) ** -2.3, 0.05, rng)
    fit = fit_divergence(PHI, y, e)
    assert fit.ok and not fit.at_bound
    assert abs(fit.phi_j.value - 0.585) < 3 * fit.phi_j.err
    assert abs(fit.exponent.value - 2.3) < 3 * fit.exponent.err
    assert 0 < fit.phi_j.err < 0.01


def test_noise_free_data_give_the_exact_answer():
    fit = fit_divergence(PHI, 2.0 * (0.585 - PHI) ** -2.3, 0.01 * 2.0 * (0.585 - PHI) ** -2.3)
    assert fit.phi_j.value == pytest.approx(0.585, abs=1e-7)
    assert fit.exponent.value == pytest.approx(2.3, abs=1e-5)
    assert fit.amplitude.value == pytest.approx(2.0, rel=1e-5)
    assert fit.chi2 == pytest.approx(0.0, abs=1e-8)


def test_fixed_exponent_recovers_phi_j_and_reports_no_exponent_error():
    rng = np.random.default_rng(2)
    y, e = noisy(5.0 * (0.60 - PHI) ** -2.0, 0.05, rng)
    fit = fit_divergence(PHI, y, e, exponent=2.0)
    assert fit.exponent_fixed and fit.exponent.value == 2.0 and fit.exponent.err == 0.0
    assert fit.dof == len(PHI) - 2
    assert abs(fit.phi_j.value - 0.60) < 3 * fit.phi_j.err


def test_error_bars_cover_the_truth_about_68_percent_of_the_time():
    rng = np.random.default_rng(3)
    inside_phi, inside_beta, trials = 0, 0, 300
    for _ in range(trials):
        y, e = noisy(2.0 * (0.585 - PHI) ** -2.3, 0.05, rng)
        fit = fit_divergence(PHI, y, e)
        inside_phi += abs(fit.phi_j.value - 0.585) < fit.phi_j.err
        inside_beta += abs(fit.exponent.value - 2.3) < fit.exponent.err
    # A Gaussian 1-sigma interval holds 68 %; the fit's errors are linearised, so allow
    # 0.58-0.85 (the binomial spread of 300 trials alone is +-0.03).
    assert 0.58 < inside_phi / trials < 0.85
    assert 0.58 < inside_beta / trials < 0.85


def test_errors_grow_when_the_scatter_exceeds_the_error_bars():
    rng = np.random.default_rng(4)
    y, _ = noisy(2.0 * (0.585 - PHI) ** -2.3, 0.15, rng)
    honest = fit_divergence(PHI, y, 0.15 * y)
    understated = fit_divergence(PHI, y, 0.015 * y)
    assert understated.chi2 / understated.dof > 10
    assert understated.phi_j.err == pytest.approx(honest.phi_j.err, rel=0.05)


def test_too_few_points_and_missing_values_give_no_fit():
    fit = fit_divergence([0.5, 0.55, np.nan], [10.0, 30.0, 50.0], [1.0, 3.0, 5.0])
    assert not fit.ok and "2 points" in fit.reason
    assert fit.to_json()["phi_J"]["value"] is None


def test_joint_fit_shares_phi_j_between_force_and_viscosity():
    rng = np.random.default_rng(5)
    phi = np.array([0.54, 0.56, 0.57, 0.58, 0.59, 0.60, 0.61, 0.62])
    force, force_err = noisy(0.01 * (0.636 - phi) ** -2.04, 0.08, rng)
    eta, eta_err = noisy(0.02 * (0.636 - phi) ** -2.64, 0.05, rng)
    fit = fit_joint_divergence(phi, force, force_err, eta, eta_err)
    assert fit.ok and fit.dof == 11
    assert abs(fit.phi_j.value - 0.636) < 3 * fit.phi_j.err
    assert abs(fit.alpha.value - 2.04) < 3 * fit.alpha.err
    assert abs(fit.beta.value - 2.64) < 3 * fit.beta.err
    scaled = fit.force_scale(phi)
    assert np.allclose(force / scaled, 1.0, atol=0.4)
