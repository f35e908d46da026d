"""Window dependence of cooling exponents and the no-steady-state decay (granular1d.windows),
on curves whose answers are known in closed form."""
import math

import numpy as np
import pytest

from granular1d.windows import (alpha_window_grid, inverse_log_decay,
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
