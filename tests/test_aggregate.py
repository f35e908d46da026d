"""Aggregation functions behind the tables: Table I averaging rules, Table II window policy,
the Eq. (17) / Haff rates, the replica-mean curve and the slope spread. Synthetic inputs with
known answers and fixed seeds; tolerances are stated standard errors."""
import math

import numpy as np
import pytest

from granular1d.stats.analysis import mean_curve
from granular1d.pipeline.collect import velocity_snapshots
from granular1d.paper.cooling import alpha_fit, eq17_rate, haff_rate, table2
from granular1d.stats.fit import slope_spread
from granular1d.paper.temperatures import rigid_average, soft_average, table1, unit_speed_fraction

ALPHA = 1.5


def power_law_curve(seed, n=600, noise=0.01, t0=0.1, t1=1e3):
    rng = np.random.default_rng(seed)
    t = np.logspace(math.log10(t0), math.log10(t1), n)
    return t, t**-ALPHA * np.exp(noise * rng.standard_normal(n))


def runs_of(curves, **params):
    return [({"t": t, "T": T}, {"wall_s": 1.0, "sim_time": t[-1]}, params) for t, T in curves]


# ----------------------------------------------------------------------------- cooling
@pytest.mark.parametrize("e", [0.0, 0.005, 0.1, 0.5])
def test_haff_rate_is_sqrt2_1_minus_e_times_eq17_for_a_maxwellian_start(e):
    T0, rho = 0.7, 100.0
    U0 = math.sqrt(2 * T0 / math.pi)  # mean speed of a Maxwellian at T0
    assert haff_rate(rho, e, T0) == pytest.approx(math.sqrt(2) * (1 - e) * eq17_rate(rho, e, U0),
                                                  rel=1e-14)


def test_alpha_fit_window_policy():
    curves = [power_law_curve(k) for k in range(4)]
    gamma = 0.01
    fixed = alpha_fit(curves, gamma, {"window_gamma_t": [0.1, 5.0]})
    assert (fixed["t_min"], fixed["t_max"]) == (10.0, 500.0)
    assert fixed["window_source"] == "config window_gamma_t"
    auto = alpha_fit(curves, gamma, {})
    assert auto["window_source"] == "automatic flat local slope"
    for res in (fixed, auto):
        assert abs(res["alpha"] - ALPHA) < 4 * res["alpha_err"], res
    # no power law anywhere (T = exp(-t/30)): automatic rule fails, fallback fits the last decade
    t = np.logspace(0, 3, 300)
    decaying = [(t, np.exp(-t / 30.0))] * 4
    with pytest.raises(ValueError, match="no power-law window"):
        alpha_fit(decaying, gamma, {})
    last = alpha_fit(decaying, gamma, {"fallback": "last_decade"})
    assert last["window_source"].startswith("last decade")
    assert (last["t_min"], last["t_max"]) == pytest.approx((100.0, 1000.0))


def test_table2_rows_and_paper_reference():
    runs = {"rho0.2_gamma0.01": runs_of([power_law_curve(k) for k in range(4)], rho=0.2,
                                        gamma=0.01)}
    paper = [{"rho": 0.2, "gamma": 0.01, "alpha": 1.4}]
    row = table2(runs, paper, {"window_gamma_t": [0.01, 5.0]}).iloc[0]
    assert row.paper_alpha == 1.4 and row.n_replicas == 4
    assert abs(row.alpha - ALPHA) < 4 * row.alpha_err
    assert row.fit_gt_min == pytest.approx(0.01) and row.fit_gt_max == pytest.approx(5.0)
    assert row.z == pytest.approx((row.alpha - 1.4) / np.hypot(row.alpha_err, row.alpha_sys))
    assert row.slope_spread < 0.05  # one power law: the local slope is flat


def test_slope_spread_measures_a_drifting_slope():
    t = np.logspace(0, 4, 2000)
    assert slope_spread(t, t**-ALPHA, 10.0, 1000.0) < 1e-9
    # ln T = -a ln t - b (ln t)^2 / 2: local slope a + b ln t drifts by b ln(100) over 2 decades
    b = 0.05
    drifting = np.exp(-ALPHA * np.log(t) - 0.5 * b * np.log(t) ** 2)
    tc_lo, tc_hi = 10.0, 1000.0
    spread = slope_spread(t, drifting, tc_lo, tc_hi)
    assert spread == pytest.approx(b * math.log(tc_hi / tc_lo), rel=0.05)


def test_mean_curve_on_common_and_on_different_grids():
    t = np.logspace(-1, 2, 50)
    same = mean_curve([(t, t**-1.0), (t, 3 * t**-1.0)])
    np.testing.assert_allclose(same[1], 2 * t**-1.0, rtol=1e-15)
    # different grids: log-log interpolation is exact for power laws, on the common range
    t2 = np.logspace(-0.5, 2.5, 37)
    grid, T = mean_curve([(t, t**-1.0), (t2, 3 * t2**-1.0)])
    assert grid[0] >= t2[0] and grid[-1] <= t[-1]
    np.testing.assert_allclose(T, 2 * grid**-1.0, rtol=1e-12)


# ----------------------------------------------------------------------------- Table I
def transient_series(seed, n=4000, tau=200, T_inf=0.8):
    """AR(1) noise (tau_int ~ 10 samples) around T_inf plus an exponential start-up."""
    rng = np.random.default_rng(seed)
    noise = np.zeros(n)
    for i in range(1, n):
        noise[i] = 0.9 * noise[i - 1] + 0.02 * rng.standard_normal()
    k = np.arange(n)
    return {"t": k * 0.2, "T": T_inf + noise + np.exp(-k / tau)}


def test_soft_average_cuts_the_transient_and_finds_the_mean():
    series = transient_series(0)
    res = soft_average(series, {"sample_every": 100}, average_steps=300_000)
    assert res["equilibrated"] and res["avg_from_t"] > 0.2 * 200  # beyond one decay time
    assert res["avg_steps"] == 300_000
    assert abs(res["mean"] - 0.8) < 4 * res["block_err"]
    naive = series["T"].mean()
    assert naive - 0.8 > 5 * res["block_err"]  # the transient would bias the plain mean


def test_rigid_average_and_unit_speeds():
    series = transient_series(1)
    res = rigid_average(series, {"t_eq": 400.0})
    assert res["avg_from_t"] == 400.0
    assert res["mean"] == pytest.approx(series["T"][series["t"] >= 400.0].mean())
    v = np.array([1.0, -1.0, 1.0 + 1e-15, 0.5])
    assert unit_speed_fraction({"v_final": v}, {"thermostat": "constant", "T_wall": 1.0}) == 0.75
    assert np.isnan(unit_speed_fraction({"v_final": v}, {"thermostat": "gaussian",
                                                        "T_wall": 1.0}))


def test_table1_replica_mean_and_z():
    paper = {"rigid": {"stochastic": {"value": 1.0, "err": 0.1}},
             "soft": {"stochastic": {"value": 0.8, "err": 0.01}}}
    rigid = {"stochastic": [(transient_series(s, T_inf=1.0), {"wall_s": 1.0, "sim_time": 800.0,
                                                              "scene": "table1_rigid"},
                             {"t_eq": 400.0, "thermostat": "stochastic"}) for s in range(4)]}
    soft = {"stochastic": [(transient_series(10 + s), {"wall_s": 2.0, "sim_time": 800.0,
                                                     "scene": "table1_soft"},
                            {"sample_every": 100, "thermostat": "stochastic"})
                           for s in range(4)]}
    table = table1(rigid, soft, paper, 500_000)
    assert list(table.system) == ["rigid", "soft"]
    means = [rigid_average(s, p)["mean"] for s, _, p in rigid["stochastic"]]
    row = table.iloc[0]
    assert row.ours == pytest.approx(np.mean(means))
    assert row.ours_err == pytest.approx(np.std(means, ddof=1) / 2)
    assert row.z == pytest.approx((row.ours - 1.0) / np.hypot(row.ours_err, 0.1))
    assert row.wall_s == 4.0 and table.iloc[1].wall_s == 8.0
    assert abs(table.iloc[1].ours - 0.8) < 4 * table.iloc[1].ours_err
    # every row names its runs; T_max is the largest sample of any replica, and when
    assert list(table.scene) == ["table1_rigid", "table1_soft"]
    assert list(table.case) == ["stochastic", "stochastic"]
    s = max((s for s, _, _ in rigid["stochastic"]), key=lambda s: s["T"].max())
    assert table.iloc[0].T_max == s["T"].max() > 1.9  # the start-up
    assert table.iloc[0].t_at_T_max == s["t"][np.argmax(s["T"])] < 10.0
    full = np.sqrt(np.mean([np.var(s["T"]) for s, _, _ in rigid["stochastic"]]))
    assert table.iloc[0].rms_whole_run == pytest.approx(full) and full > table.iloc[0].rms


def test_velocity_snapshots_of_one_run_and_of_a_run_in_segments():
    """A run's final velocities, and the state at each segment's end of a run in segments
    that kept them per segment (segment_v_final, as before main@bdbc8a3: the velocity
    distribution step read v_final only and failed on such runs)."""
    v = np.arange(3.0)
    assert [(t, list(u)) for t, u in velocity_snapshots({"v_final": v}, {"t_end": 5.0})] == \
        [(5.0, [0.0, 1.0, 2.0])]
    seg = {"segment_v_final": np.stack([v, 2 * v]), "segment_t_end": np.array([2.5, 5.0])}
    snaps = velocity_snapshots(seg, {"t_end": 5.0})
    assert [t for t, _ in snaps] == [2.5, 5.0] and list(snaps[-1][1]) == [0.0, 2.0, 4.0]


# ----------------------------------------------------------------------------- Fig. 2
def test_per_particle_temperatures_and_their_replica_means():
    """2 KE_i of three replicas of four particles: the system mean T and the wall particle's
    T_1 are replica means of the per-replica values with their standard errors."""
    from granular1d.paper.temperatures import per_particle_summary, per_particle_T
    ke = [np.array([0.1, 0.3, 0.3, 0.3]), np.array([0.2, 0.3, 0.4, 0.3]),
          np.array([0.15, 0.35, 0.3, 0.4])]
    per_particle = per_particle_T([({"particle_ke": k}, {}, {}) for k in ke])
    np.testing.assert_array_equal(per_particle, 2 * np.array(ke))
    row = per_particle_summary(per_particle, [True, True, False])
    system = [0.5, 0.6, 0.6]  # 2 x the mean KE of each replica
    assert row["mean_T"] == pytest.approx(np.mean(system))
    assert row["mean_T_err"] == pytest.approx(np.std(system, ddof=1) / math.sqrt(3))
    assert row["first_T"] == pytest.approx(0.3)
    assert row["first_T_err"] == pytest.approx(0.1 / math.sqrt(3))
    assert (row["n_replicas"], row["N"], row["equilibrated_by_mser"]) == (3, 4, False)


def test_transient_ended_reads_mser_against_eq_steps(rng):
    """T(t) relaxing from 3 to 1 within the first 100 samples, then white noise: MSER ends
    the transient near sample 100 (step 1e4 at sample_every 100), so eq_steps 2e4 holds
    and 5e3 does not; a series still falling at its end has no end of transient."""
    from granular1d.paper.temperatures import transient_ended
    k = np.arange(2000)
    relaxing = {"T": 1 + 2 * np.exp(-k / 20.0) + 0.01 * rng.standard_normal(k.size)}
    assert transient_ended(relaxing, {"sample_every": 100, "eq_steps": 20000})
    assert not transient_ended(relaxing, {"sample_every": 100, "eq_steps": 5000})
    falling = {"T": 3 - k / 1000.0 + 0.01 * rng.standard_normal(k.size)}
    assert not transient_ended(falling, {"sample_every": 100, "eq_steps": 10**9})


def test_boundary_energy_is_the_replica_mean_per_case():
    from granular1d.paper.temperatures import boundary_energy
    runs = {"stochastic": [({}, {"boundary_energy_per_step": e, "boundary_energy_abs_per_step":
                                 2 * e}, {}) for e in (1.0, 2.0, 4.0)],
            "gaussian": [({}, {"boundary_energy_per_step": -0.5,
                               "boundary_energy_abs_per_step": 0.5}, {})]}
    rows = boundary_energy(runs)
    assert [r["thermostat"] for r in rows] == ["stochastic", "gaussian"]
    assert rows[0]["boundary_energy_per_step"] == pytest.approx(7 / 3)
    assert rows[0]["boundary_energy_abs_per_step"] == pytest.approx(14 / 3)
    assert (rows[0]["n_replicas"], rows[1]["n_replicas"]) == (3, 1)
    assert rows[1]["boundary_energy_per_step"] == -0.5
