"""Steady state of segmented runs: the detection rule on synthetic series, profiles that
agree with the temperature series, boundary counts over the energies' interval, and the
energy balance of the inelastic steady state (boundary input = dissipation + dE/dt)."""
import numpy as np
import pytest

from granular1d.engine import segments, soft
from granular1d.paper.steady import boundary_rates, energy_balance, steady_profiles, steady_window

OBS = ["temperature", "energy", "profiles", "boundary_energy", "dissipation"]


def ar1(n, phi, sigma, rng):
    """AR(1) noise with lag-1 correlation phi and stationary standard deviation sigma."""
    e = rng.standard_normal(n) * sigma * np.sqrt(1 - phi**2)
    out = np.empty(n)
    out[0] = rng.standard_normal() * sigma
    for i in range(1, n):
        out[i] = phi * out[i - 1] + e[i]
    return out


def grid(n_seg=40, per_seg=500):
    t = np.arange(n_seg * per_seg, dtype=float)
    return t, t[::per_seg].copy()


def test_rule_finds_the_end_of_an_exponential_transient():
    """T = 0.4 + 0.6 exp(-t / 1000) + correlated noise (sd 0.02, tau ~ 20 samples), 2e4
    samples in 40 segments: steady; the window starts after the bias has fallen to the
    noise (1000 ln(0.6 / 0.02) = 3400 +- a factor 2) and its mean is 0.4 within 3 errors."""
    rng = np.random.default_rng(11)
    t, starts = grid()
    T = 0.4 + 0.6 * np.exp(-t / 1000.0) + ar1(t.size, 0.95, 0.02, rng)
    w = steady_window(t, T, starts)
    assert w["steady"], w["reason"]
    assert 1700 <= w["t_steady"] <= 6800
    assert w["t_steady"] in starts  # a segment boundary
    assert abs(w["T_mean"] - 0.4) < 3 * w["T_err"]


def test_rule_rejects_a_slow_drift_and_accepts_a_stationary_series():
    rng = np.random.default_rng(12)
    t, starts = grid()
    noise = ar1(t.size, 0.95, 0.02, rng)
    drifting = steady_window(t, 0.5 - 1e-5 * t + noise, starts)  # falls by 0.2 = 10 sd
    assert not drifting["steady"]
    assert "drift" in drifting["reason"] or "MSER" in drifting["reason"]
    flat = steady_window(t, 0.5 + noise, starts)
    assert flat["steady"], flat["reason"]
    assert flat["t_steady"] <= 0.25 * t[-1]
    assert abs(flat["T_mean"] - 0.5) < 3 * flat["T_err"]


def test_rule_marks_a_run_still_in_its_transient():
    rng = np.random.default_rng(13)
    t, starts = grid()
    T = 0.3 + 0.7 * np.exp(-t / 2e4) + ar1(t.size, 0.9, 0.01, rng)  # tau = the run length
    w = steady_window(t, T, starts)
    assert not w["steady"] and w["reason"]
    assert w["t_steady"] == pytest.approx(t[-1] / 2, rel=0.05)  # the fallback: second half


def segmented(thermostat, seed, directory):
    p = {"N": 50, "rho": 0.2, "gamma": 0.1, "T0": 1.0, "thermostat": thermostat,
         "n_steps": 2_000_000, "sample_every": 100}
    return segments.run(soft.simulate, p, OBS, np.random.default_rng(seed), 40, directory,
                        log=lambda *_: None)


@pytest.fixture(scope="module")
def stochastic_run(tmp_path_factory):
    return segmented("stochastic", 5, tmp_path_factory.mktemp("ck"))


def test_profiles_are_normalised_and_agree_with_the_temperature_series(stochastic_run):
    """mean over bins of rho(X)/rho-bar = 1, and the density-weighted profile temperature
    equals the mean of the T samples of the same window (two recorders of the kernel)."""
    s = stochastic_run["series"]
    first = 10
    prof = steady_profiles(s, first, 50)
    assert prof["rho"].mean() == pytest.approx(1.0, rel=1e-12)
    keep = s["t"] >= s["segment_t_start"][first]
    T_weighted = np.nansum(prof["rho"] * prof["T"]) / prof["rho"].size
    assert T_weighted == pytest.approx(s["T"][keep].mean(), rel=1e-10)
    assert np.all(prof["rho_err"] > 0)


@pytest.mark.parametrize("thermostat", ["stochastic", "wall_particle_nh"])
def test_energy_balance_in_the_inelastic_steady_state(thermostat, stochastic_run, tmp_path):
    """Boundary input - dissipation - dE/dt = 0 within 4 errors (sampling error of the
    dissipation), and within 3 % of the dissipation rate; N = 50, rho = 0.2, gamma = 0.1,
    t = 4000 in 40 segments, over the window the steady-state rule picks (fixed seeds; the
    balance is energy conservation and holds whether or not the rule calls it steady)."""
    run = stochastic_run if thermostat == "stochastic" else segmented(thermostat, 6, tmp_path)
    s = run["series"]
    w = steady_window(s["t"], s["T"], s["segment_t_start"])
    b = energy_balance(s, w["first_segment"])
    assert abs(b["z"]) < 4, b
    assert abs(b["residual"]) < 0.03 * b["dissipation"], b
    assert b["input"] > 0 and b["dissipation"] > 0


def test_boundary_counts_cover_the_same_steps_as_the_energy():
    """With eq_steps = n the hits and energy are those of the second half alone: equal to a
    continuation run over exactly those steps (same random stream)."""
    base = {"N": 30, "rho": 0.5, "gamma": 0.05, "T0": 1.0, "sample_every": 100}
    for thermostat, count, old in (("stochastic", "boundary_wall_hits", "wall_hits_left"),
                                   ("wall_particle_nh", "boundary_contact_steps",
                                    "wall_particle_contact_steps")):
        p = dict(base, thermostat=thermostat)
        whole = soft.simulate(dict(p, n_steps=40000, eq_steps=20000), OBS,
                              np.random.default_rng(8))
        rng = np.random.default_rng(8)
        first = soft.simulate(dict(p, n_steps=20000), OBS, rng, return_state=True)
        second = soft.simulate(dict(p, n_steps=20000), OBS, rng, state=first["state"])
        assert whole["counts"]["boundary_steps"] == 20000
        assert whole["counts"][count] == second["counts"][count] > 0
        # the older counters run from step 0
        assert whole["counts"][old] == first["counts"][old] + second["counts"][old]
        assert whole["attrs"]["boundary_energy_total"] == second["attrs"][
            "boundary_energy_total"]
        rates = boundary_rates(
            segments.combine([dict(second, t_span=(0.0, 40.0))] * 2, p | {"n_steps": 40000},
                             2)["series"], 0)
        key = "per_hit" if thermostat == "stochastic" else "per_contact_step"
        assert rates[key] == pytest.approx(second["attrs"]["boundary_energy_total"]
                                           / second["counts"][count], rel=1e-12)


def test_loading_ratios_propagate_errors_and_read_the_claim_per_event():
    import pandas as pd

    from granular1d.paper.steady import loading_ratios

    def row(thermostat, per_event, err):
        return {"gamma": 0.01, "thermostat": thermostat, "steady": True,
                "input_per_time": 2.0, "input_per_time_err": 0.2,
                "input_per_time_balance": 2.0, "input_per_time_balance_err": 0.1,
                "per_event": per_event, "per_event_err": err,
                "per_contact": 0.5, "per_contact_err": 0.05}
    table = pd.DataFrame([row("stochastic", 3.0, 0.3), row("wall_particle_nh", 0.01, 0.001)])
    out = loading_ratios(table, {"claim": "orders of magnitude", "min_ratio": 100}).iloc[0]
    assert out.ratio_per_event == pytest.approx(300.0)
    assert out.ratio_per_event_err == pytest.approx(300.0 * np.hypot(0.1, 0.1))
    assert out.ratio_per_time == pytest.approx(1.0) and out.log10_ratio_per_event == \
        pytest.approx(np.log10(300.0))
    assert out.ratio_hit_per_contact == pytest.approx(6.0)
    assert out.per_event_meets_claim and out.steady_both
    table.loc[0, "per_event"] = 0.5  # 50x: below the claim's factor 100
    assert not loading_ratios(table, {"claim": "", "min_ratio": 100}).iloc[0].per_event_meets_claim


def fake_replica(rng, T_level, shape, n_seg=20, per_seg=200, nb=50, N=1000):
    """A segmented run's series: T(t) stationary AR(1) noise about T_level, the density
    profile `shape` (nb bins, mean 1) with Poisson counts, T(X) = T_level everywhere."""
    t, starts = grid(n_seg, per_seg)
    T = T_level + ar1(t.size, 0.5, 0.01, rng)
    counts = rng.poisson(shape * N * per_seg / nb, size=(n_seg, nb)).astype(float)
    return ({"t": t, "T": T, "segment_t_start": starts, "segment_t_end": starts + per_seg,
             "segment_profile_counts": counts,
             "segment_profile_T": np.full((n_seg, nb), T_level),
             "segment_count_n_samples": np.full(n_seg, per_seg),
             "segment_profile_x": np.tile((np.arange(nb) + 0.5) / nb, (n_seg, 1))},
            {}, {"N": N, "T_wall": 1.0})


def test_panel_statistics_over_replicas_and_the_claim_rules():
    """Four replicas about 0.5: the steady rule holds, T_err is the Student-t half-width of
    the replica means (1.20 sem for 4); a flat profile is uniform and no clump; 0.4 of the
    particles in the right-most tenth is a wall clump and not uniform."""
    from granular1d.paper.panels import panel_stats, tenths
    from granular1d.paper.windows import t_quantile_err
    rng = np.random.default_rng(1)
    flat = np.ones(50)
    reps = [fake_replica(rng, 0.5, flat) for _ in range(4)]
    st = panel_stats(reps, late_fraction=0.25)
    assert st["window"]["steady"] and st["n_replicas"] == 4
    keep = reps[0][0]["t"] >= st["window"]["t_steady"]
    means = [r[0]["T"][keep].mean() for r in reps]
    sem = np.std(means, ddof=1) / 2
    assert st["T_mean"] == pytest.approx(np.mean(means))
    assert st["T_err"] == pytest.approx(t_quantile_err(sem, 4)) and st["T_err"] > 1.19 * sem
    assert st["flat"] and abs(st["T_drop"]) < 1e-12
    assert st["late_uniform"] and not st["late_clump"]
    clumped = np.concatenate([np.full(45, 0.6 / 0.9), np.full(5, 4.0)])  # 0.4 in the last tenth
    assert tenths(clumped)[-1] == pytest.approx(0.4)
    st = panel_stats([fake_replica(rng, 0.5, clumped) for _ in range(4)], late_fraction=0.25)
    assert st["late_clump"] and not st["late_uniform"]
    assert st["late_frac_right"] == pytest.approx(0.4, abs=0.01)


def test_replica_loading_rows_combine_into_means_with_the_larger_error():
    from granular1d.paper.steady import combine_loading_rows
    from granular1d.paper.windows import t_quantile_err
    rows = [{"case": "x", "steady": True, "rate": r, "rate_err": 0.01, "n_hits": 10}
            for r in (1.0, 1.2, 1.1, 1.3)]
    out = combine_loading_rows(rows)
    assert out["rate"] == pytest.approx(1.15) and out["n_hits"] == 40 and out["n_replicas"] == 4
    spread = t_quantile_err(np.std([1.0, 1.2, 1.1, 1.3], ddof=1) / 2, 4)
    assert out["rate_err"] == pytest.approx(max(spread, 0.01 / 2))


def test_replica_drift_test_allows_slow_fluctuations_and_catches_a_common_drift():
    """Four stationary replicas with a correlation time of ~1/20 of the run: their halves
    differ by chance in each replica, which the replicas' spread measures; a drift shared
    by every replica (30 % over the run) is still rejected."""
    rng = np.random.default_rng(4)
    t, starts = grid(40, 500)
    reps = np.array([1.0 + ar1(t.size, 0.999, 0.03, rng) for _ in range(4)])
    w = steady_window(t, reps.mean(axis=0), starts, T_replicas=reps)
    assert abs(w["drift_z"]) < 3.0
    drifting = reps - 0.3 * t / t[-1]
    w = steady_window(t, drifting.mean(axis=0), starts, T_replicas=drifting)
    assert not w["steady"] and w["drift_z"] < -3.0 and "replicas" in w["reason"]


def test_fig6_decay_length_of_an_exact_exponential_profile():
    """T(X) = 2 exp(-X / (0.3 L)) with 1 % errors, fitted on the left half: l = 0.3 L,
    slope -1/0.3, T0 = 2, chi^2 zero (so the scaled error is the plain one); a profile
    rising with X has no decay length, and says why."""
    from granular1d.paper.panels import decay_length
    x = (np.arange(50) + 0.5) / 50
    T = 2.0 * np.exp(-x / 0.3)
    cols, fit = decay_length(x, T, 0.01 * T, (0.0, 0.5), L=500.0)
    assert cols["l"] == pytest.approx(0.3, rel=1e-9) and cols["T0"] == pytest.approx(2.0)
    assert cols["slope"] == pytest.approx(-1 / 0.3, rel=1e-9)
    assert cols["slope_err"] == pytest.approx(cols["l_err"] / 0.09, rel=1e-9)
    assert cols["l_abs"] == pytest.approx(150.0) and cols["l_abs_err"] == pytest.approx(
        500.0 * cols["l_err"])
    assert cols["n_points"] == 25 and cols["chi2_red"] < 1e-12
    assert cols["l_err_scaled"] == cols["l_err"] > 0 and cols["fit_error"] == ""
    assert fit["l"] == cols["l"]
    cols, fit = decay_length(x, 1 + x, 0.01 * (1 + x), (0.0, 0.5), L=500.0)
    assert fit is None and np.isnan(cols["l"]) and "does not decay" in cols["fit_error"]


def test_fig6_profiles_start_at_the_segment_of_t_steady():
    from granular1d.paper.panels import profiles_from, replica_profiles
    rng = np.random.default_rng(2)
    reps = [fake_replica(rng, 0.5, np.ones(50)) for _ in range(2)]
    starts = reps[0][0]["segment_t_start"]
    prof = profiles_from(reps, starts[5] * (1 + 1e-14))  # round-off in fig5.csv's t_steady
    ref = replica_profiles(reps, 5, 1000)
    for name in ("rho", "T", "rho_err", "T_err"):
        np.testing.assert_array_equal(prof[name], ref[name])
    assert not np.array_equal(prof["rho"], replica_profiles(reps, 6, 1000)["rho"])
    # Poisson counts about rho = 1: the mean over bins within 5 sd (6e-4) of 1
    assert np.mean(prof["rho"]) == pytest.approx(1.0, abs=3e-3) and np.allclose(prof["T"], 0.5)
