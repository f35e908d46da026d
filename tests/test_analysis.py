"""Statistics: blocking on AR(1) and white noise, MSER on a known transient, replicas, z."""

import math

import numpy as np
import pytest
from scipy.signal import lfilter

from granular1d.stats.analysis import (
    NotEquilibratedError,
    block_average,
    blocking_levels,
    equilibration_index,
    mser_curve,
    replica_mean,
    z_score,
)

PHI = 0.9


def ar1(n, phi, rng):
    """Stationary AR(1) x_t = phi x_{t-1} + e_t, unit-variance e (started in equilibrium)."""
    x0 = rng.standard_normal() / math.sqrt(1.0 - phi**2)
    y, _ = lfilter([1.0], [1.0, -phi], rng.standard_normal(n), zi=[phi * x0])
    return y


def exact_err_of_mean(n, phi):
    """sqrt(var of the mean) of stationary AR(1): sigma^2/n [1 + 2 sum_k (1 - k/n) phi^k]."""
    k = np.arange(1, n)
    var = 1.0 / (1.0 - phi**2)
    return math.sqrt(var / n * (1.0 + 2.0 * np.sum((1.0 - k / n) * phi**k)))


def test_blocking_ar1_matches_exact_error_and_tau():
    n = 2**17
    res = block_average(ar1(n, PHI, np.random.default_rng(1)))
    exact = exact_err_of_mean(n, PHI)
    assert res["plateau"]
    assert abs(res["err"] / exact - 1.0) < 0.15
    tau_exact = (1 + PHI) / (2 * (1 - PHI))  # 9.5
    assert abs(res["tau_int_est"] / tau_exact - 1.0) < 0.3
    assert res["n_blocks"] >= 16 and res["block_size"] > 2 * tau_exact


def test_blocking_ar1_several_seeds_unbiased_within_10_percent():
    n = 2**15
    exact = exact_err_of_mean(n, PHI)
    ratios = [block_average(ar1(n, PHI, np.random.default_rng(s)))["err"] / exact
              for s in range(10)]
    assert abs(np.mean(ratios) - 1.0) < 0.10
    assert all(abs(r - 1.0) < 0.25 for r in ratios)


def test_growth_rule_also_within_15_percent():
    n = 2**17
    res = block_average(ar1(n, PHI, np.random.default_rng(2)), rule="growth")
    assert abs(res["err"] / exact_err_of_mean(n, PHI) - 1.0) < 0.15


def test_white_noise_error_is_std_over_sqrt_n():
    n = 50_000
    x = np.random.default_rng(3).normal(2.0, 3.0, n)
    res = block_average(x)
    naive = x.std(ddof=1) / math.sqrt(n)
    assert res["level"] <= 3
    assert abs(res["err"] / naive - 1.0) < 0.1
    assert abs(res["mean"] - 2.0) < 4 * res["err"]
    assert abs(res["tau_int_est"] - 0.5) < 0.1


def test_blocking_table_structure():
    tab = blocking_levels(np.random.default_rng(4).standard_normal(1000))
    assert list(tab["block_size"][:3]) == [1, 2, 4]
    assert list(tab["n_blocks"][:4]) == [1000, 500, 250, 125]
    assert tab["n_blocks"][-1] >= 2
    assert np.all(tab["err_err"] > 0)
    np.testing.assert_allclose(tab["err_err"], tab["err"] / np.sqrt(2 * (tab["n_blocks"] - 1)))


def test_short_correlated_series_has_no_plateau():
    res = block_average(ar1(200, 0.99, np.random.default_rng(5)))
    assert not res["plateau"]


def test_mser_finds_exponential_transient():
    """x = noise + 5 exp(-t / 200): cut where the remaining bias is below the noise.

    Tolerance: the index lies in [1.5, 5] tau (the bias 5 e^{-t/tau} is 1.1 at 1.5 tau,
    0.03 at 5 tau), and the kept mean is within 4 standard errors of the true 0.
    """
    n, tau = 20_000, 200.0
    t = np.arange(n)
    for seed in range(5):
        x = np.random.default_rng(seed).standard_normal(n) + 5.0 * np.exp(-t / tau)
        i = equilibration_index(x)
        assert 1.5 * tau <= i <= 5 * tau
        assert i % 5 == 0
        assert abs(x[i:].mean()) < 4.0 / math.sqrt(n - i)


def test_mser_stationary_series_truncates_little():
    x = np.random.default_rng(6).standard_normal(10_000)
    assert equilibration_index(x) < 1000


def test_mser_flags_transient_beyond_half():
    n = 10_000
    x = np.random.default_rng(7).standard_normal(n)
    x[: int(0.7 * n)] += 2.0
    with pytest.raises(NotEquilibratedError):
        equilibration_index(x)


def test_mser_curve_matches_direct_formula():
    x = np.random.default_rng(8).standard_normal(103)
    z = x[:100].reshape(20, 5).mean(axis=1)
    c = mser_curve(x)
    for d in (0, 7, 18):
        kept = z[d:]
        assert math.isclose(c[d], np.sum((kept - kept.mean()) ** 2) / kept.size**2,
                            rel_tol=1e-9, abs_tol=1e-15)


def test_replica_mean():
    m, sem, n = replica_mean([1.0, 2.0, 3.0, 4.0])
    assert (m, n) == (2.5, 4)
    assert math.isclose(sem, np.std([1, 2, 3, 4], ddof=1) / 2.0)
    m, sem, n = replica_mean([5.0])
    assert m == 5.0 and n == 1 and math.isnan(sem)
    m, sem, n = replica_mean([1.0, np.nan, 3.0])
    assert (m, n) == (2.0, 2) and math.isclose(sem, 1.0)


def test_z_score():
    assert math.isclose(z_score(1.0, 0.3, 0.5, 0.4), 1.0)
    assert math.isclose(z_score(1.0, 0.5, 0.5, None), 1.0)
    with np.errstate(all="raise"):
        assert math.isnan(z_score(1.0, 0.0, 1.0, 0.0))
    np.testing.assert_allclose(z_score(np.array([1.0, 2.0]), 1.0, 0.0, 0.0), [1.0, 2.0])


def test_mtest_chi2_quantile_is_scipy_stats_to_the_bit():
    from scipy import stats

    from granular1d.stats.analysis import _chi2_quantile

    for q in (0.5, 0.9, 0.95, 0.99, 0.6827):
        for df in range(1, 40):
            assert _chi2_quantile(q, df) == stats.chi2.ppf(q, df=df)
