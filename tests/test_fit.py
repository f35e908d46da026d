"""Fits on synthetic data with known parameters (fixed seeds)."""

import math

import numpy as np
import pytest

from granular1d.stats.fit import (
    fit_cooling_law,
    fit_cooling_law_free,
    fit_exponential_profile,
    fit_power_law,
    fit_power_law_replicas,
    local_slope,
    power_law_window,
)

ALPHA = 1.5
FLOOR = 1e-7


def synth(seed, sigma=0.1, n=1000):
    """T = (1 + t^{2 alpha})^{-1/2} * lognormal noise + noise floor, t in [1e-2, 1e6].

    Transient: local slope alpha t^3 / (1 + t^3), more than 10 % low for t < 2.1.
    Floor: slope alpha T / (T + F), more than 10 % low for t > 1.1e4.
    """
    rng = np.random.default_rng(seed)
    t = np.logspace(-2, 6, n)
    T = (1.0 + t ** (2 * ALPHA)) ** -0.5 * np.exp(sigma * rng.standard_normal(n))
    return t, T + FLOOR * np.exp(0.3 * rng.standard_normal(n))


def test_local_slope_of_exact_power_law():
    t = np.logspace(0, 4, 400)
    tc, s = local_slope(t, 3.0 * t**-1.2)
    np.testing.assert_allclose(s, 1.2, atol=1e-10)
    assert tc.min() > 1.0 and tc.max() < 1e4


def test_auto_window_excludes_transient_and_floor_and_recovers_alpha():
    """alpha within 3 standard errors; window inside [2.1, 1.1e4] and >= 1 decade."""
    r = fit_power_law(*synth(0))
    assert r["window_source"] == "auto"
    assert 2.1 < r["t_min"] and r["t_max"] < 1.1e4
    assert math.log10(r["t_max"] / r["t_min"]) >= 1.0
    assert abs(r["alpha"] - ALPHA) < 3 * r["alpha_err"]
    assert r["n_points"] > 100 and 0 <= r["slope_spread"] < 0.15


def test_auto_window_over_seeds():
    """Over 10 seeds: every |z| < 4 and the mean z within +-1.5 (bias below the error)."""
    z = []
    for seed in range(10):
        r = fit_power_law(*synth(seed))
        assert 2.1 < r["t_min"] and r["t_max"] < 1.1e4
        z.append((r["alpha"] - ALPHA) / r["alpha_err"])
    assert max(abs(v) for v in z) < 4 and abs(np.mean(z)) < 1.5


def test_given_window_is_used_and_written():
    r = fit_power_law(*synth(1), window=(10.0, 1000.0))
    assert (r["t_min"], r["t_max"], r["window_source"]) == (10.0, 1000.0, "given")
    assert abs(r["alpha"] - ALPHA) < 3 * r["alpha_err"]


def test_no_power_law_raises():
    t = np.logspace(0, 3, 300)
    with pytest.raises(ValueError, match="no power-law window"):
        power_law_window(t, np.exp(-t / 30.0))  # slope t/30 never flat


def test_replicas_error_matches_spread():
    """8 replicas: one common window, alpha_err = std(alpha_i)/sqrt(8), consistent with the
    per-replica regression errors (white noise, so those are right) within a factor 2.

    alpha within 3 alpha_err + 0.005: the 5 % flatness rule lets the window reach where the
    local slope is a few % low, a bias measured at -0.002 +- 0.001 on this curve; with 8
    replicas alpha_err (~0.0007) is below it, so the check allows for it explicitly."""
    curves = [synth(100 + k) for k in range(8)]
    r = fit_power_law_replicas(curves)
    alphas = np.array(r["alphas"])
    assert r["n_replicas"] == 8 and r["err_method"] == "replica_sem"
    assert math.isclose(r["alpha_err"], alphas.std(ddof=1) / math.sqrt(8))
    single = np.mean([fit_power_law(t, T, window=(r["t_min"], r["t_max"]))["alpha_err"]
                      for t, T in curves])
    assert 0.5 < r["alpha_err"] / (single / math.sqrt(8)) < 2.0
    assert abs(r["alpha"] - ALPHA) < 3 * r["alpha_err"] + 0.005
    assert 2.1 < r["t_min"] and r["t_max"] < 1.1e4
    assert np.isfinite(r["alpha_sys"]) and r["window_source"].startswith("auto")


def test_block_bootstrap_sees_correlated_noise():
    """One curve with AR(1) log-noise (phi = 0.95, tau_int = 19.5 samples): the block
    bootstrap error exceeds linregress's independent-residual error by > 2x."""
    from scipy.signal import lfilter

    rng = np.random.default_rng(13)
    n, phi = 2000, 0.95
    t = np.logspace(0, 4, n)
    e = lfilter([1.0], [1.0, -phi], rng.standard_normal(n)) * 0.1 * math.sqrt(1 - phi**2)
    T = t**-ALPHA * np.exp(e)
    naive = fit_power_law(t, T, window=(1.0, 1e4))["alpha_err"]
    r = fit_power_law_replicas([(t, T)], window=(1.0, 1e4))
    assert r["err_method"] == "block_bootstrap" and r["alpha_err"] > 2 * naive
    assert abs(r["alpha"] - ALPHA) < 3 * r["alpha_err"]


def test_few_replicas_use_bootstrap_and_say_so():
    curves = [synth(200 + k) for k in range(2)]
    r = fit_power_law_replicas(curves, window=(5.0, 5000.0))
    assert r["n_replicas"] == 2 and r["window_source"] == "given"
    assert r["err_method"] in ("replica_sem", "block_bootstrap")
    assert r["alpha_err"] == max(r["alpha_sem"], r["alpha_boot_err"])
    single = np.mean([fit_power_law(t, T, window=(5.0, 5000.0))["alpha_err"] for t, T in curves])
    assert 0.5 < r["alpha_boot_err"] / (single / math.sqrt(2)) < 2.0
    one = fit_power_law_replicas(curves[:1], window=(5.0, 5000.0))
    assert one["err_method"] == "block_bootstrap" and math.isnan(one["alpha_sem"])
    assert np.isfinite(one["alpha_err"]) and one["alpha_err"] > 0


def test_exponential_profile_recovers_length():
    """T0 = 2, l = 15 on X = 0..99, 2 % relative errors: l within 3 l_err and 5 %."""
    rng = np.random.default_rng(11)
    X = np.arange(100.0)
    T_true = 2.0 * np.exp(-X / 15.0)
    T_err = 0.02 * T_true
    T = T_true + T_err * rng.standard_normal(X.size)
    r = fit_exponential_profile(X, T, T_err=T_err)
    assert abs(r["l"] - 15.0) < 3 * r["l_err"] and abs(r["l"] / 15.0 - 1) < 0.05
    assert abs(r["T0"] - 2.0) < 3 * r["T0_err"]
    assert 0.5 < r["chi2_red"] < 1.5
    r2 = fit_exponential_profile(X, T, x_range=(10, 60))
    assert (r2["x_min"], r2["x_max"], r2["n_points"]) == (10.0, 60.0, 51)
    assert abs(r2["l"] - 15.0) < 3 * r2["l_err"]


def test_cooling_law_recovers_haff_parameters():
    """T0 = 1.3, C = 0.02, 3 % multiplicative noise over 1e4 (T falls by 4e4): C within
    3 C_err and 2 %."""
    rng = np.random.default_rng(12)
    t = np.linspace(0.0, 1e4, 2000)
    T = 1.3 / (1.0 + 0.02 * t) ** 2 * np.exp(0.03 * rng.standard_normal(t.size))
    r = fit_cooling_law(t, T)
    assert abs(r["C"] - 0.02) < 3 * r["C_err"] and abs(r["C"] / 0.02 - 1) < 0.02
    assert abs(r["T0"] - 1.3) < 3 * r["T0_err"]
    assert (r["t_min"], r["t_max"]) == (0.0, 1e4)
    # Its late-time power law is alpha = 2.
    assert abs(fit_power_law(t, T, window=(1e3, 1e4))["alpha"] - 2.0) < 0.05


def test_local_slope_regression_is_linregress_to_the_bit():
    """local_slope's inlined regression (no per-call argument checks) gives the very floats
    of scipy.stats.linregress, constant windows (NaN r) included."""
    from scipy import stats

    from granular1d.stats.fit import _slope_stderr

    rng = np.random.default_rng(11)
    for k in range(300):
        n = int(rng.integers(3, 25))
        x = np.sort(rng.normal(size=n)) * rng.uniform(0.1, 10.0)
        y = x * rng.normal() + rng.normal(size=n) * rng.uniform(0.0, 5.0)
        if k % 10 == 0:
            y = np.full(n, 2.0)
        ref = stats.linregress(x, y)
        slope, stderr = _slope_stderr(x, y)
        assert np.array_equal(slope, ref.slope, equal_nan=True)
        assert np.array_equal(stderr, ref.stderr, equal_nan=True)


def test_fit_without_diagnostics_is_the_same_fit():
    t, T = synth(3)
    full = fit_power_law(t, T, window=(10.0, 1000.0))
    bare = fit_power_law(t, T, window=(10.0, 1000.0), diagnostics=False)
    assert set(full) - set(bare) == {"alpha_sys", "slope_spread"}
    assert all(bare[k] == full[k] for k in bare)
    assert abs(bare["alpha"] - ALPHA) < 0.05


def test_cooling_law_with_tau_free_recovers_alpha_within_its_error():
    """T = 1.3 / (1 + t / 0.7)^1.9 with 2 % multiplicative noise on a log grid t in
    [1e-2, 1e5] (200 points a decade), fitted over t >= 0.7 with tau started 30 % off:
    alpha, tau and T0 within 3 of their stated errors, and the stated error honest (the
    spread of alpha over 20 seeds is 0.6-1.5 times the mean stated error). A slope of
    ln T on ln(1 + t / tau) with that wrong tau misses alpha by many errors."""
    t = np.logspace(-2, 5, 1401)
    alphas, errs = [], []
    for seed in range(20):
        rng = np.random.default_rng(100 + seed)
        T = 1.3 / (1.0 + t / 0.7) ** 1.9 * np.exp(0.02 * rng.standard_normal(t.size))
        r = fit_cooling_law_free(t, T, t_range=(0.7, math.inf), tau0=0.7 * 1.3)
        alphas.append(r["alpha"])
        errs.append(r["alpha_err"])
        if seed == 0:
            assert abs(r["alpha"] - 1.9) < 3 * r["alpha_err"] < 0.01
            assert abs(r["tau"] - 0.7) < 3 * r["tau_err"]
            assert abs(r["T0"] - 1.3) < 3 * r["T0_err"]
            assert r["t_min"] >= 0.7 and r["t_max"] == 1e5 and 0.8 < r["chi2_red"] / 0.02**2 < 1.2
            late = (t >= 0.7) & (t <= 1e3)
            fixed = -np.polyfit(np.log1p(t[late] / (0.7 * 1.3)), np.log(T[late]), 1)[0]
            assert abs(fixed - 1.9) > 10 * r["alpha_err"]
    assert 0.6 < np.std(alphas, ddof=1) / np.mean(errs) < 1.5
