"""Window dependence of cooling exponents and the no-steady-state decay (granular1d.paper.windows),
on curves whose answers are known in closed form."""
import math

import numpy as np
import pytest

from granular1d.paper.windows import (alpha_window_grid, inverse_log_decay,
                                      inverse_log_decay_replicas, slope_crossing, t_quantile_err)


def haff(t, C=1.0):
    """T = (1 + C t)^-2: local slope 2 C t / (1 + C t), rising through 1.5 at C t = 3."""
    return (1.0 + C * t) ** -2


def test_slope_crossing_finds_where_the_haff_slope_equals_the_target():
    t = np.geomspace(1e-2, 1e3, 4000)
    gamma = 0.1  # crossing at t = 3, i.e. gamma t = 0.3
    out = slope_crossing(t, haff(t), gamma, 1.5)
    assert out["reached"]
    assert out["gt_cross"] == pytest.approx(0.3, rel=0.05)


def test_slope_crossing_reports_the_maximum_when_never_reached():
    t = np.geomspace(1e-2, 10.0, 2000)
    out = slope_crossing(t, haff(t), 1.0, 1.95)
    assert not out["reached"] and math.isnan(out["gt_cross"])
    g = out["gt_at_max"]  # the last local slope (the ends lose half a smoothing window)
    assert 3.0 < g < 10.0 and out["slope_max"] == pytest.approx(2 * g / (1 + g), abs=0.03)
    assert out["gt_end"] == pytest.approx(10.0)


def test_window_grid_recovers_a_power_law_and_marks_uncovered_windows(rng):
    t = np.geomspace(1e-1, 1e3, 3000)
    curves = [(t, t**-1.4 * np.exp(0.01 * rng.standard_normal(t.size))) for _ in range(8)]
    grid = alpha_window_grid(curves, 0.01, [(0.01, 0.1), (1, 3), (10, 30)])
    covered = grid[grid.covered]
    assert len(covered) == 2 and not grid.covered.iloc[2]  # gamma t 30 > 0.01 * 1e3
    assert np.all(np.abs(covered.alpha - 1.4) < 4 * covered.alpha_err)
    assert np.all(covered.alpha_ci68 > covered.alpha_err)  # t-quantile wider than 1 s.e.


def test_t_quantile_err_widens_with_few_replicas():
    assert t_quantile_err(1.0, 4) == pytest.approx(1.197, abs=1e-3)
    assert t_quantile_err(1.0, 1000) == pytest.approx(1.0, abs=2e-3)
    assert math.isnan(t_quantile_err(1.0, 1))


def test_inverse_log_decay_solves_for_the_target_time():
    t = np.geomspace(1.0, 1e4, 500)
    a, b = 2.0, 0.5
    out = inverse_log_decay(t, 1.0 / (a + b * np.log(t)), 0.15, 10.0)
    assert out["a"] == pytest.approx(a) and out["b"] == pytest.approx(b)
    assert out["t_target"] == pytest.approx(math.exp((1 / 0.15 - a) / b), rel=1e-6)
    assert not out["observed"]  # T at t = 1e4 is 1 / 6.6 > 0.15


def test_inverse_log_decay_errors_come_from_the_replicas(rng):
    t = np.linspace(1.0, 2000.0, 4000)
    bs = 0.5 + 0.05 * rng.standard_normal(16)
    curves = [(t, 1.0 / (2.0 + b * np.log(t))) for b in bs]
    out = inverse_log_decay_replicas(curves, 0.15, 10.0)
    assert out["n_replicas"] == 16
    assert out["b_err"] == pytest.approx(bs.std(ddof=1) / 4, rel=0.05)


def test_a_least_squares_slope_is_a_positively_weighted_mean_of_the_secant_slopes():
    """The identity behind "no fit window exceeds the local slope's peak": for any samples
    (uneven spacing, noisy f) the fitted slope equals sum w_j s_j with w_j >= 0, sum 1."""
    from granular1d.paper.windows import secant_weights
    rng = np.random.default_rng(3)
    u = np.sort(rng.uniform(0, 5, 60))
    f = np.sin(u) + 0.3 * rng.standard_normal(u.size)
    w = secant_weights(u)
    s = np.diff(f) / np.diff(u)
    assert np.all(w >= 0) and w.sum() == pytest.approx(1.0, rel=1e-12)
    assert np.sum(w * s) == pytest.approx(np.polyfit(u, f, 1)[0], rel=1e-10)


def test_no_window_gives_an_alpha_above_the_local_slope_peak():
    """A curve whose local slope rises to 1.8 and falls (T = t^-a(t)): the largest alpha
    over every window stays below the peak, and an exact power law gives its exponent."""
    from granular1d.paper.windows import max_window_alpha
    t = np.geomspace(1e-1, 1e3, 3000)
    lt = np.log(t)
    slope = 1.0 + 0.8 * np.exp(-((lt - 2.0) ** 2) / 2.0)  # peak 1.8 at ln t = 2
    lnT = -np.concatenate([[0.0], np.cumsum(0.5 * (slope[1:] + slope[:-1]) * np.diff(lt))])
    best = max_window_alpha(t, np.exp(lnT))
    assert 1.6 < best["alpha"] <= 1.8 and best["t_min"] < math.exp(2.0) < best["t_max"]
    assert max_window_alpha(t, t**-1.3)["alpha"] == pytest.approx(1.3, rel=1e-9)


def test_master_slope_collapses_curves_of_f_of_gamma_t_and_finds_every_crossing():
    """T = (1 + gamma t)^-2 at two gammas is one curve of gamma t: the master curve has no
    spread between them, the local slope 2x/(1+x) crosses 1.5 once, rising, at x = 3;
    the crossing's error is the band over the steepness (delta method)."""
    from granular1d.paper.windows import crossings, master_slope
    rng = np.random.default_rng(0)
    cases = {}
    for g in (0.01, 0.1):
        t = np.geomspace(1e-1, 100.0 / g, 3000)
        cases[g] = [(t, haff(g * t) * np.exp(0.002 * rng.standard_normal(t.size)))
                    for _ in range(4)]
    m = master_slope(cases)
    allc = m[m.curve == "all"]
    both = allc[allc.n_gamma == 2]
    assert len(both) > 5 and (both.gamma_spread < 0.02).all()
    x = allc.gamma_t.to_numpy()
    assert np.allclose(allc.slope, 2 * x / (1 + x), atol=0.03)
    hits = crossings(allc.gamma_t, allc.slope, allc.slope_err, 1.5)
    assert len(hits) == 1 and hits[0]["direction"] == "rising"
    assert hits[0]["gt_cross"] == pytest.approx(3.0, rel=0.05)
    # synthetic: a peak crossed twice, error = band / |slope|
    gt = np.geomspace(1, 1e3, 31)
    s = 2.0 - 0.1 * (np.log(gt) - np.log(30.0)) ** 2
    two = crossings(gt, s, np.full(gt.size, 0.01), 1.9)
    assert [h["direction"] for h in two] == ["rising", "falling"]
    assert two[0]["gt_cross"] == pytest.approx(30.0 / math.e, rel=0.02)
    assert two[0]["ln_gt_err"] == pytest.approx(0.01 / 0.2, rel=0.1)
