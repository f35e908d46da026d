"""Error against cost (granular1d.convergence) on series with known statistics."""
import math

import numpy as np
import pytest

from granular1d import convergence
from granular1d.convergence import drift_rate, error_vs_length, error_vs_replicas


def ar1(phi, n, rng):
    """x_k = phi x_{k-1} + noise, stationary start, unit variance."""
    noise = rng.standard_normal(n) * math.sqrt(1 - phi**2)
    x = np.empty(n)
    x[0] = rng.standard_normal()
    for k in range(1, n):
        x[k] = phi * x[k - 1] + noise[k]
    return x


def test_error_vs_length_follows_inverse_sqrt_with_known_tau():
    """AR(1), phi = 0.9: tau_int = (1 + phi) / (2 (1 - phi)) = 9.5 samples, so the error of
    the mean of R replicas of n samples is sqrt(2 tau_int / (n R)). Fixed seed; tolerances:
    slope -0.5 +- 0.08 over prefixes n >= 400 tau_int, and the error at every such prefix
    within 15 % of the exact value (blocking's own relative error there is <= ~5 %, its
    bias ~ -7 %; at n ~ 100 tau_int blocking underestimates by ~25 %, which the n_over_tau
    column of the table makes visible)."""
    phi, R, n = 0.9, 8, 2**16
    rng = np.random.default_rng(9)
    series = [ar1(phi, n, rng) for _ in range(R)]
    tau = (1 + phi) / (2 * (1 - phi))
    rows = [r for r in error_vs_length(series) if r["n_samples"] >= 400 * tau]
    n_s = np.array([r["n_samples"] for r in rows])
    err = np.array([r["err_block"] for r in rows])
    exact = np.sqrt(2 * tau / (n_s * R))
    assert np.polyfit(np.log(n_s), np.log(err), 1)[0] == pytest.approx(-0.5, abs=0.08)
    assert np.all(np.abs(err / exact - 1) < 0.15), err / exact
    assert rows[-1]["n_over_tau"] == pytest.approx(n / tau, rel=0.15)
    assert all(r["plateau"] for r in rows[-3:])


def test_error_vs_replicas_is_the_spread_of_group_means():
    rng = np.random.default_rng(4)
    values = rng.normal(2.0, 0.1, size=64)
    rows = error_vs_replicas(values)
    assert [r["n_replicas"] for r in rows] == [1, 2, 4, 8, 16, 32]
    for r in rows[:4]:  # >= 8 groups: the spread within 40 % of 0.1 / sqrt(n)
        assert r["err_groups"] == pytest.approx(0.1 / math.sqrt(r["n_replicas"]), rel=0.4)


def test_drift_rate_recovers_a_known_drift():
    rng = np.random.default_rng(2)
    t = np.linspace(0, 1000, 4001)
    E = 1.0 + 3e-5 * t + 1e-3 * rng.standard_normal(t.size)
    slope, err = drift_rate(t, E)
    assert abs(slope - 3e-5) < 3 * err and err < 3e-6


def test_stationary_rows_error_falls_with_length_and_cost_is_pro_rata():
    """White-noise replicas of T = 1 +- 0.1: the error of the longest prefix is near
    0.1 / sqrt(all samples) (within 30 %), below the shortest's; cpu_s of the full length
    is every replica's cpu_s."""
    rng = np.random.default_rng(11)
    t = np.arange(4096) * 0.5
    reps = [({"t": t, "T": 1.0 + 0.1 * rng.standard_normal(t.size)}, {"cpu_s": 2.0},
             {"t_end": t[-1] + 0.5, "h": 0.01}) for _ in range(4)]
    rows = convergence.stationary_rows("T", reps, 0)
    first, last = rows[0], rows[-1]
    assert last["err"] < first["err"]
    assert last["err"] == pytest.approx(0.1 / np.sqrt(4 * t.size), rel=0.3)
    assert abs(last["value"] - 1.0) < 4 * last["err"]
    assert last["cpu_s"] == pytest.approx(8.0) and last["sim_time"] == pytest.approx(4 * 2048)
