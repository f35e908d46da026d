"""Error against cost (granular1d.stats.convergence, granular1d.paper.claim_errors) on series with
known statistics."""
import math

import numpy as np
import pytest
from scipy import signal

from granular1d.paper import claim_errors
from granular1d.stats.convergence import (compare, drift_rate, error_vs_replicas, fit_error_slope,
                                          fit_levels, jackknife, subwindow_errors)


def ar1(phi, n, rng):
    """x_k = phi x_{k-1} + noise, stationary start, unit variance."""
    noise = rng.standard_normal(n) * math.sqrt(1 - phi**2)
    noise[0] = rng.standard_normal()
    return signal.lfilter([1.0], [1.0, -phi], noise)


def test_subwindow_errors_follow_inverse_sqrt_with_known_tau():
    """AR(1), phi = 0.9: tau_int = (1 + phi) / (2 (1 - phi)) = 9.5 samples, so the error of
    the mean of R replicas of b samples is sqrt(2 tau_int / (b R)) (1 - O(tau / b)). Fixed
    seed; tolerances: every window >= 40 tau_int with >= 64 windows within 25 % of the exact
    value (a standard deviation of >= 64 values is uncertain by <= 9 %); the fitted slope
    over the fit's levels within 0.1 of -1/2 and its 95 % interval covering -1/2."""
    phi, R, n = 0.9, 8, 2**14
    rng = np.random.default_rng(9)
    series = [ar1(phi, n, rng) for _ in range(R)]
    tau = (1 + phi) / (2 * (1 - phi))
    rows = subwindow_errors(series)
    assert rows[0]["n_samples"] == n and rows[0]["n_windows"] == R
    exact = {r["n_samples"]: math.sqrt(2 * tau / (r["n_samples"] * R)) for r in rows}
    for r in rows:
        if r["n_samples"] >= 40 * tau and r["n_windows"] >= 64:
            assert r["err"] == pytest.approx(exact[r["n_samples"]], rel=0.25), r
    mask, asymptotic = fit_levels([r["n_over_tau"] for r in rows])
    assert asymptotic and mask.sum() >= 3
    x = np.array([r["n_samples"] * R for r in rows])[mask]
    fit = fit_error_slope(x, np.array([r["err"] for r in rows])[mask],
                          np.array([r["err_rel_unc"] for r in rows])[mask])
    assert fit["slope"] == pytest.approx(-0.5, abs=0.1)
    assert fit["ci_lo"] <= -0.5 <= fit["ci_hi"]
    # tau_int by blocking (M-test level) is ~25 % low on 2^14 samples of this series
    assert rows[0]["n_over_tau"] == pytest.approx(n / tau, rel=0.35)


def test_slope_interval_covers_minus_half_at_about_its_level():
    """40 AR(1) data sets (phi = 0.8, 4 replicas of 4096): the 95 % interval of the fitted
    slope covers -1/2 in at least 32 (measured at 93 % with 100 sets of 8 x 16384; 32 of
    40 fails with probability < 2 % at a true 93 %)."""
    covered = 0
    for seed in range(40):
        rng = np.random.default_rng(100 + seed)
        rows = subwindow_errors([ar1(0.8, 4096, rng) for _ in range(4)])
        mask, _ = fit_levels([r["n_over_tau"] for r in rows])
        fit = fit_error_slope(np.array([r["n_samples"] for r in rows])[mask],
                              np.array([r["err"] for r in rows])[mask],
                              np.array([r["err_rel_unc"] for r in rows])[mask])
        covered += fit["ci_lo"] <= -0.5 <= fit["ci_hi"]
    assert covered >= 32, covered


def test_whole_window_level_is_the_replica_standard_error():
    rng = np.random.default_rng(3)
    series = [rng.normal(1.0, 0.1, 512) for _ in range(6)]
    top = subwindow_errors(series)[0]
    means = [s.mean() for s in series]
    assert top["err"] == pytest.approx(np.std(means, ddof=1) / math.sqrt(6), rel=1e-12)


def test_ratio_windows_are_sums_over_sums():
    num = [np.array([1.0, 3.0, 2.0, 6.0])]
    den = [np.array([1.0, 1.0, 2.0, 2.0])]
    rows = subwindow_errors(num, den, smallest=1)
    assert [r["n_samples"] for r in rows] == [2, 1]
    assert rows[0]["mean"] == pytest.approx(np.mean([4 / 2, 8 / 4]))


def test_error_vs_replicas_is_the_spread_of_group_means():
    rng = np.random.default_rng(4)
    values = rng.normal(2.0, 0.1, size=64)
    rows = error_vs_replicas(values)
    assert [r["n_replicas"] for r in rows] == [1, 2, 4, 8, 16, 32]
    for r in rows[:4]:  # >= 8 groups: the spread within 40 % of 0.1 / sqrt(n)
        assert r["err_groups"] == pytest.approx(0.1 / math.sqrt(r["n_replicas"]), rel=0.4)


def test_fit_error_slope_recovers_an_exact_law_and_widens_on_scatter():
    x = 2.0 ** np.arange(8)  # window lengths: the coarser, the fewer windows
    unc = 0.02 * np.sqrt(x)
    exact = fit_error_slope(x, 3.0 * x ** -0.5, unc)
    assert exact["slope"] == pytest.approx(-0.5, abs=1e-9)
    assert exact["ci_hi"] - exact["ci_lo"] < 0.3
    wiggle = 3.0 * x ** -0.5 * np.exp(0.5 * (-1) ** np.arange(8))
    scattered = fit_error_slope(x, wiggle, unc)
    assert scattered["chi2_red"] > 1
    assert scattered["slope_err"] > 5 * exact["slope_err"]


def test_fit_levels_falls_back_to_the_longest_three_and_says_so():
    mask, asymptotic = fit_levels([40.0, 20.0, 5.0, 2.0, 1.0])
    assert not asymptotic and list(mask) == [True, True, True, False, False]


def test_jackknife_of_a_mean_is_its_standard_error_and_compare_subtracts():
    v = [1.0, 2.0, 4.0, 7.0]
    value, err = jackknife(v, np.mean)
    assert value == pytest.approx(3.5) and err == pytest.approx(np.std(v, ddof=1) / 2)
    row = compare("q", {"h": 0.01, "value": 1.0, "err": 0.3},
                  {"h": 0.005, "value": 1.5, "err": 0.4})
    assert row["diff"] == pytest.approx(0.5) and row["diff_err"] == pytest.approx(0.5)
    assert row["h_a"] == 0.01 and row["z"] == pytest.approx(1.0)


def test_drift_rate_recovers_a_known_drift():
    rng = np.random.default_rng(2)
    t = np.linspace(0, 1000, 4001)
    E = 1.0 + 3e-5 * t + 1e-3 * rng.standard_normal(t.size)
    slope, err = drift_rate(t, E)
    assert abs(slope - 3e-5) < 3 * err and err < 3e-6


def test_stationary_claim_cost_is_pro_rata_and_transient_counts_in_sim_time():
    """White-noise replicas of T = 1 +- 0.1 after a transient of 100: the whole-window
    error near 0.1 / sqrt(all samples); cpu_s of the whole window every replica's cpu_s."""
    rng = np.random.default_rng(11)
    dt, n = 0.5, 4096
    reps = [({"t": np.arange(n + 200) * dt}, {"cpu_s": 2.0},
             {"t_end": (n + 200) * dt, "h": 0.01}) for _ in range(4)]
    parts = [1.0 + 0.1 * rng.standard_normal(n) for _ in reps]
    rows, full = claim_errors.stationary_claim("c", "T", "x", reps, parts, [100.0] * 4, dt)
    top = rows[0]
    assert top["err"] == pytest.approx(0.1 / np.sqrt(4 * n), rel=0.6)
    assert full["err_full"] == pytest.approx(top["err"])
    assert full["cpu_s_full"] == pytest.approx(8.0) and top["sim_time"] == pytest.approx(
        4 * (100 + n * dt))
    assert rows[-1]["err"] > 5 * top["err"]


def test_work_fraction_of_a_cooling_rigid_gas_follows_its_collisions():
    p = {"N": 100, "L": 1.0, "e": 0.005, "T0": 1.0, "thermostat": "reflecting",
         "t_end": 1e5}
    C = claim_errors.haff_rate(100, 0.005, 1.0)
    assert claim_errors.work_fraction({}, p, 1e3) == pytest.approx(
        math.log1p(C * 1e3) / math.log1p(C * 1e5))


def test_time_step_check_refuses_runs_that_differ_in_physics():
    with pytest.raises(ValueError, match=r"rho \(0.2 against 0.83\)"):
        claim_errors.check_same_physics({"rho": 0.2, "h_max": 0.01},
                                        {"rho": 0.83, "h_max": 0.005}, {"h_max"})
