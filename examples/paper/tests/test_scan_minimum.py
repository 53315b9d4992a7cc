"""F_a^m and eta_r^m of a scan, on data with a known minimum."""
import numpy as np
import pytest

from densa_paper.scan_minimum import scan_minimum

FA = np.logspace(-2, 1, 16)   # 0.2 decades, as in the full-resolution sweeps


def log_parabola(x, xm, ym, curvature):
    return ym * np.exp(curvature * (np.log10(x) - np.log10(xm)) ** 2)


def plateau_dip_rise(x):
    """A passive plateau of 450, a dip to ~45 near F_a ~ 0.7, a rise beyond (Fig. 1(b))."""
    return 450.0 / (1.0 + (x / 0.15) ** 2) + 40.0 * (1.0 + (x / 1.5) ** 1.5)


def test_recovers_a_known_minimum_within_its_errors():
    rng = np.random.default_rng(10)
    y = log_parabola(FA, 0.7, 45.0, 2.0) * np.exp(0.05 * rng.standard_normal(len(FA)))
    m = scan_minimum(FA, y, 0.05 * y)
    assert m.ok and m.points == 5 and m.dof == 2
    assert abs(m.log10_x.value - np.log10(0.7)) < 3 * m.log10_x.err
    assert abs(m.y.value - 45.0) < 3 * m.y.err
    assert m.x.err == pytest.approx(m.x.value * np.log(10) * m.log10_x.err)


def test_error_bars_cover_the_truth_about_68_percent_of_the_time():
    rng = np.random.default_rng(11)
    hits_x = hits_y = 0
    trials = 400
    for _ in range(trials):
        y = log_parabola(FA, 0.7, 45.0, 2.0) * np.exp(0.05 * rng.standard_normal(len(FA)))
        m = scan_minimum(FA, y, 0.05 * y)
        hits_x += abs(m.log10_x.value - np.log10(0.7)) < m.log10_x.err
        hits_y += abs(m.y.value - 45.0) < m.y.err
    assert 0.58 < hits_x / trials < 0.85
    assert 0.58 < hits_y / trials < 0.85


def test_finds_the_minimum_of_a_plateau_dip_rise_curve():
    fine = np.logspace(-2, 1, 3001)
    truth = fine[np.argmin(plateau_dip_rise(fine))]
    y = plateau_dip_rise(FA)
    m = scan_minimum(FA, y, 0.03 * y)
    # The parabola is not the curve: the vertex is within 0.05 decades of the true minimum
    # and its depth within 5 %.
    assert abs(m.log10_x.value - np.log10(truth)) < 0.05
    assert m.y.value == pytest.approx(plateau_dip_rise(truth), rel=0.05)
    assert m.parabola(np.array([truth]))[0] == pytest.approx(m.y.value, rel=0.05)


def test_unbracketed_minimum_gives_no_value_and_says_why():
    y = 100.0 / (1 + FA)   # falls all the way: the lowest point is the last
    m = scan_minimum(FA, y, 0.05 * y)
    assert not m.ok and "last" in m.reason
    assert m.lowest_x == FA[-1]
    assert m.to_json()["x"]["value"] is None


def test_order_and_missing_values_do_not_change_the_minimum():
    y = log_parabola(FA, 0.7, 45.0, 2.0)
    shuffled = np.random.default_rng(12).permutation(len(FA))
    a = scan_minimum(FA[shuffled], y[shuffled], 0.05 * y[shuffled])
    b = scan_minimum(np.r_[FA, np.nan], np.r_[y, 3.0], np.r_[0.05 * y, 0.1])
    assert a.x.value == pytest.approx(0.7) and b.x.value == pytest.approx(0.7)
    assert a.y.value == pytest.approx(45.0) and b.y.value == pytest.approx(45.0)


def test_a_parabola_that_opens_downwards_gives_no_minimum():
    x = [1, 10, 100, 1000, 10000]
    m = scan_minimum(x, [1.01, 1.0, 1.6, 1.65, 1.7], [0.01] * 5)
    assert not m.ok and "downwards" in m.reason
    assert m.lowest_x == 10 and m.lowest_y == 1.0
