"""Physics of the rigid engine: exact conservation laws, wall laws, thermostat temperatures;
its State: continued runs equal one run bit for bit."""
import pickle

import numba
import numpy as np
import pytest
from scipy import stats

from granular1d.engine import rigid, walls
from granular1d.errors import CollapseError, ConfigError
from granular1d.stats.fit import late_exponent


def run(rng, observables=("temperature",), **params):
    base = {"N": 100, "t_end": 50.0, "sample_dt": 0.5}
    return rigid.simulate({**base, **params}, list(observables), rng)


@pytest.mark.parametrize("e", [0.0, 0.005, 0.1, 0.25, 0.5])
def test_collision_conserves_momentum_and_dissipates_e_1_minus_e_du2(e, rng):
    ui, uj = rng.normal(size=1000), rng.normal(size=1000)
    vi, vj = np.array([rigid.collide(a, b, e) for a, b in zip(ui, uj)]).T
    np.testing.assert_allclose(vi + vj, ui + uj, rtol=0, atol=1e-14)
    loss = 0.5 * (ui**2 + uj**2 - vi**2 - vj**2)
    np.testing.assert_allclose(loss, e * (1 - e) * (ui - uj) ** 2, rtol=0, atol=1e-14)


@pytest.mark.parametrize("e", [0.0, 0.005, 0.01])
def test_run_energy_balance_reflecting_walls(e, rng):
    """Kinetic energy lost equals the dissipation booked per collision, to round-off."""
    r = run(rng, e=e, thermostat="reflecting", observables=("temperature",))
    ke0 = 0.5 * 100 * r["series"]["T"][0]
    ke1 = 0.5 * 100 * r["attrs"]["T_final"]
    assert abs(ke0 - ke1 - r["attrs"]["dissipated_energy"]) < 1e-12 * ke0
    assert r["counts"]["collisions"] > 1000


def test_elastic_energy_exact_over_a_million_collisions(rng):
    r = run(rng, t_end=200.0, thermostat="reflecting")
    assert r["counts"]["collisions"] > 10**6
    assert abs(r["attrs"]["T_final"] - 1.0) < 1e-12
    assert np.all(np.abs(r["series"]["T"] - 1.0) < 1e-12)


def test_stochastic_wall_emits_flux_weighted_speeds(rng):
    """KS test of emitted speeds against P(v) = v/T exp(-v^2/2T), T_wall = 2."""
    r = run(rng, t_end=200.0, thermostat="stochastic", T_wall=2.0, observables=("wall_speeds",))
    speeds = r["series"]["wall_speeds"]
    assert speeds.size > 2000
    assert stats.kstest(speeds, stats.rayleigh(scale=np.sqrt(2.0)).cdf).pvalue > 0.01
    # The Maxwellian (Gaussian wall) law must be rejected for the same sample.
    assert stats.kstest(speeds, stats.halfnorm(scale=np.sqrt(2.0)).cdf).pvalue < 1e-6


def replica_temperatures(thermostat, n=8, t_end=300.0, t_eq=30.0, **params):
    means = []
    for seed in range(n):
        r = run(np.random.default_rng(seed), t_end=t_end, thermostat=thermostat, **params)
        means.append(r["series"]["T"][r["series"]["t"] >= t_eq].mean())
    return np.mean(means), np.std(means, ddof=1) / np.sqrt(n)


def test_slow_frequency_wall_holds_T_wall():
    """period 2.4299 (Table I's frequency_b), N = 100: the mean over 8 replicas within 4
    replica standard errors of T_wall = 1 (error below 0.05; the law's constant is held
    tightly by test_stochastic_and_frequency_walls_hold_T_wall_to_a_percent)."""
    mean, sem = replica_temperatures("frequency", period=2.4299)
    assert sem < 0.05
    assert abs(mean - 1.0) < 4 * sem


@pytest.mark.parametrize("thermostat", ["stochastic", "frequency"])
def test_stochastic_and_frequency_walls_hold_T_wall_to_a_percent(thermostat):
    """An elastic gas at either wall is in equilibrium at T_wall exactly, whatever N: N = 10,
    t = 50..10^4 (about 5e5 collisions a run), period 0.0243 (Table I's frequency_a), T_wall
    = 1.5. Tolerance: 4 replica standard errors of the mean of 8 fixed seeds, the error
    itself below 0.5 % (measured 0.26 % and 0.29 % at t = 2e4), so the tolerance stays
    below 2 %: the law's temperature off by 5 % fails by more than 10 standard errors."""
    mean, sem = replica_temperatures(thermostat, N=10, t_end=10_000.0, t_eq=50.0,
                                     T_wall=1.5, T0=1.5, period=0.0243)
    assert sem < 0.005 * 1.5
    assert abs(mean / 1.5 - 1.0) < 4 * sem / 1.5, (mean, sem)


@numba.njit  # not cached: a cached caller would keep an edited law's old code
def _emitted(kind, T_wall, rng, n):
    out = np.empty(n)
    for i in range(n):
        out[i] = walls.outgoing_speed(kind, T_wall, rng, -1.0)
    return out


@pytest.mark.parametrize("thermostat,moment", [("gaussian", 1.0), ("stochastic", 2.0)])
def test_wall_laws_emit_speeds_of_their_second_moment(thermostat, moment):
    """The speed law both engines draw from (walls.outgoing_speed) at T_wall = 1.5, 2e5
    draws of a fixed seed: E[v^2] = T_wall (half-normal), 2 T_wall (Rayleigh, the
    flux-weighted Maxwellian). Tolerance 4 standard errors of the mean of v^2, sqrt(var(v^2)
    / n) (relative 0.32 % and 0.22 %), about 1.3 % and 0.9 %: a law 5 % off in its
    temperature fails by more than 15 standard errors. (The constant wall's law is exact:
    test_constant_wall_makes_every_speed_exactly_sqrt_T_wall.)"""
    v2 = _emitted(walls.code(thermostat), 1.5, np.random.default_rng(5), 200_000) ** 2
    se = v2.std(ddof=1) / np.sqrt(v2.size)
    assert se < 0.004 * moment * 1.5
    assert abs(v2.mean() - moment * 1.5) < 4 * se, (v2.mean(), se)


def test_gaussian_wall_cools_the_gas():
    mean, sem = replica_temperatures("gaussian", n=4)
    assert mean < 0.5 and sem < 0.05


def test_constant_wall_makes_every_speed_exactly_sqrt_T_wall(rng):
    """Exact: every particle has left the wall at sqrt(T_wall) (elastic: speeds only
    swap), to rounding; any change of the law's constant fails."""
    r = run(rng, t_end=2000.0, sample_dt=10.0, thermostat="constant", T_wall=1.5,
            observables=("final_state",))
    np.testing.assert_allclose(np.abs(r["series"]["v_final"]), np.sqrt(1.5), rtol=1e-15)
    assert r["attrs"]["T_final"] == pytest.approx(1.5, rel=1e-14)


@pytest.mark.parametrize("thermostat,e", [("stochastic", 0.0), ("stochastic", 0.005),
                                          ("frequency", 0.0), ("reflecting", 0.01)])
def test_particles_keep_their_order_and_stay_in_the_box(thermostat, e):
    for seed, t_end in enumerate(np.linspace(1.0, 40.0, 12)):
        r = run(np.random.default_rng(seed), t_end=float(t_end), thermostat=thermostat, e=e,
                observables=("final_state",))
        x = r["series"]["x_final"]
        assert np.all(np.diff(x) >= -1e-12)
        assert x[0] >= -0.5 - 1e-12 and x[-1] <= 0.5 + 1e-12


def test_collapse_stops_with_a_clear_error(rng):
    with pytest.raises(CollapseError, match=r"e = 0.1, N = 100"):
        run(rng, e=0.1, thermostat="reflecting", t_end=100.0)


@pytest.mark.parametrize("tc", [0.1, 0.3])
def test_tc_rule_makes_a_collision_within_tc_elastic(tc):
    """Three particles on a lattice, only the left one moving (v = sqrt(3)), e = 0.1: it hits
    particle 1 at t1 = 1/(3 sqrt 3), inelastically; particle 1 then hits particle 2 after
    dt = 1/(3 (1 - e) sqrt 3) = 0.214. Within tc of particle 1's previous collision (tc = 0.3)
    that collision is elastic (velocities exchanged), otherwise (tc = 0.1) inelastic; the
    velocities and the booked dissipation follow exactly."""
    e, v = 0.1, np.sqrt(3.0)
    t1 = (1 / 3) / v
    t2 = t1 + (1 / 3) / ((1 - e) * v)
    r = run(np.random.default_rng(0), N=3, e=e, init="lattice_one_moving", thermostat="reflecting",
            collapse="tc", tc=tc, t_end=t2 + 0.01, sample_dt=0.01, observables=("final_state",))
    v0, v1 = e * v, (1 - e) * v  # after the first collision
    loss = e * (1 - e) * v**2
    if tc > t2 - t1:
        expected = [v0, 0.0, v1]
    else:
        expected = [v0, e * v1, (1 - e) * v1]
        loss += e * (1 - e) * v1**2
    assert r["counts"]["collisions"] == 2
    np.testing.assert_allclose(r["series"]["v_final"], expected, rtol=1e-12, atol=1e-15)
    assert r["attrs"]["dissipated_energy"] == pytest.approx(loss, rel=1e-12)


def test_tc_model_runs_through_collapse(rng):
    """Where the plain engine stops (e = 0.1, N = 100: test_collapse_stops_with_a_clear_error)
    the TC model runs on, and the kinetic energy lost equals the dissipation booked."""
    r = run(rng, e=0.1, thermostat="reflecting", t_end=20.0, collapse="tc", tc=1e-6)
    ke0, ke1 = 50.0 * r["series"]["T"][0], 50.0 * r["attrs"]["T_final"]
    assert ke1 < 1e-3 * ke0
    assert abs(ke0 - ke1 - r["attrs"]["dissipated_energy"]) < 1e-12 * ke0


def test_frequency_thermostat_draw_count(rng):
    r = run(rng, thermostat="frequency", period=0.5, t_end=50.0)
    assert r["counts"]["thermostat_events"] == 100  # at t = 0.5, 1.0, ..., 50.0


def test_records_only_what_is_asked(rng):
    r = run(rng, observables=("com",))
    assert set(r["series"]) == {"t", "com"}


def test_log_sample_grid(rng):
    r = run(rng, t_end=100.0, sample_dt=0.01, sample_grid="log", samples_per_decade=10)
    t = r["series"]["t"]
    assert t[0] == 0.0 and np.isclose(t[1], 0.01) and np.isclose(t[-1], 100.0)
    np.testing.assert_allclose(np.diff(np.log10(t[1:])), 0.1)
    assert t.size == r["series"]["T"].size == 42


def test_rigid_cooling_exponent_tends_to_two():
    """Haff law T = T0 / (1 + C t)^2: slope of ln T against ln(1 + C t) over C t in
    [1e3, 1e5], 8 replicas (N = 100, e = 0.005): within 4 standard errors of 2.

    The approach is slow (measured: 1.973 over [10, 100], 1.992 over [100, 1e3]), hence
    the late window."""
    N, e = 100, 0.005
    C = 4 * N * e * (1 - e) / np.sqrt(np.pi)
    alphas = []
    for seed in range(8):
        r = run(np.random.default_rng(seed), N=N, e=e, thermostat="reflecting", t_end=1e5 / C,
                sample_dt=0.01, sample_grid="log", samples_per_decade=50)
        alphas.append(late_exponent(r["series"]["t"], r["series"]["T"], C, 1e3))
    sem = np.std(alphas, ddof=1) / np.sqrt(len(alphas))
    assert sem < 0.005
    assert abs(np.mean(alphas) - 2.0) < 4 * sem


def test_profile_is_normalised_and_uniform_for_an_elastic_gas():
    """Elastic gas, reflecting walls, uniform random start: the quasi-particles move freely,
    so the density is uniform at all times. 16 replicas (t_end = 50, 20 bins): every bin of
    the replica-mean rho(X)/rho within the two-sided t(15) quantile at 1e-3 / 20 (Bonferroni:
    a false alarm once in 1000 runs) of 1, with a standard error below 0.05 (the test can
    see a 15 % deviation); the profile sums to N particles per sample exactly."""
    nb, R = 20, 16
    prof = []
    for seed in range(R):
        r = run(np.random.default_rng(seed), thermostat="reflecting", hist_bins=nb,
                observables=("profiles",))
        s = r["series"]
        assert s["profile_counts"].sum() == 100 * r["counts"]["samples_averaged"]
        assert r["counts"]["samples_averaged"] == 101  # t = 0, 0.5, ..., 50
        assert np.isclose(s["profile_density"].mean(), 1.0, rtol=1e-12)
        prof.append(s["profile_density"])
    mean = np.mean(prof, axis=0)
    sem = np.std(prof, axis=0, ddof=1) / np.sqrt(R)
    assert np.all(sem < 0.05)
    limit = stats.t.ppf(1 - 1e-3 / (2 * nb), R - 1)
    assert np.all(np.abs(mean - 1.0) <= limit * sem), (mean, sem)
    np.testing.assert_allclose(s["profile_x"], np.linspace(-0.475, 0.475, nb))


def test_profile_first_moment_is_the_time_averaged_centre_of_mass(rng):
    """An exact law of the binning: each particle sits within half a bin of its bin centre,
    so the profile's mean X/L and the time average of <x> over the same samples (t >= t_eq)
    differ by at most half a bin width. Checked in the clumped state of Fig. 4(b)
    (e = 0.005, stochastic wall) where <x> is far from 0, with 100 bins."""
    r = run(rng, e=0.005, thermostat="stochastic", t_end=300.0, t_eq=150.0, hist_bins=100,
            observables=("com", "profiles"))
    s = r["series"]
    com = s["com"][s["t"] >= 150.0].mean()
    first_moment = np.sum(s["profile_x"] * s["profile_counts"]) / s["profile_counts"].sum()
    assert abs(first_moment - com) <= 0.5 / 100
    assert com > 0.3


def test_stochastic_wall_e_0005_clumps_at_the_right_wall(rng):
    """Fig. 4(b): N = 100, e = 0.005, stochastic wall at T_wall = 1. After t = 200 the
    majority of the particles sits in the right-most tenth of the box (measured: 99 of
    100 from t ~ 100 on) and the gas is cold (T well below T_wall), while at e = 1e-7 (Fig.
    4(c)) the right-most tenth holds its uniform share 0.1 and T stays near T_wall."""
    fractions, temps = {}, {}
    for e in (0.005, 1e-7):
        r = run(rng, e=e, thermostat="stochastic", t_end=400.0, t_eq=200.0, hist_bins=10,
                observables=("temperature", "profiles"))
        s = r["series"]
        fractions[e] = s["profile_counts"][-1] / s["profile_counts"].sum()
        temps[e] = s["T"][s["t"] >= 200.0].mean()
    assert fractions[0.005] > 0.5 and temps[0.005] < 0.1
    # uniform share: a snapshot's fraction has sd sqrt(0.09 / 100) = 0.03, time averages less
    assert abs(fractions[1e-7] - 0.1) < 0.09 and abs(temps[1e-7] - 1.0) < 0.3


def test_collapse_time_does_not_depend_on_the_detector_tolerance():
    """A true inelastic collapse piles up infinitely many collisions before a finite time,
    so lowering the detector's tolerance 1e4-fold (there the collision-rate backstop fires
    instead) finds it at the same time: N = 600, e = 0.005, cooling, 3 seeds, to 1e-3."""
    for seed in range(3):
        found = []
        for tol in (1e-9, 1e-13):
            with pytest.raises(CollapseError) as info:
                run(np.random.default_rng(seed), N=600, e=0.005, thermostat="reflecting",
                    t_end=1e4, sample_dt=1e4, collapse_tol=tol, observables=())
            found.append(info.value)
        assert found[0].cause == "slow_approach" and found[1].cause == "collision_rate"
        assert abs(found[1].time - found[0].time) < 1e-3 * found[0].time
        assert found[1].counts["collisions"] > found[0].counts["collisions"]


def test_reflecting_walls_mirror_symmetry_is_exact(rng):
    """Reflecting walls treat both sides alike: the mirrored start (x -> -x, v -> -v, order
    reversed) gives <x>(t) -> -<x>(t) to round-off, here for a cooling gas (e = 0.005,
    t = 1000, ~1e5 collisions), so a mean <x> away from 0 in Fig. 4(a) is a fluctuation."""
    x, v = rigid.initial_state({"N": 100, "L": 1.0, "T0": 1.0, "init": "random"}, rng)
    p = {"N": 100, "e": 0.005, "thermostat": "reflecting", "t_end": 1000.0, "sample_dt": 0.5}
    coms = [rigid.simulate(p, ["com"], rng, x_init=a, v_init=b)["series"]["com"]
            for a, b in ((x, v), (-x[::-1], -v[::-1]))]
    assert np.abs(coms[0]).max() > 0.01
    np.testing.assert_allclose(coms[1], -coms[0], rtol=0, atol=1e-12)


def test_given_start_is_checked():
    p = {"N": 3, "t_end": 1.0, "sample_dt": 0.5}
    with pytest.raises(ConfigError, match="x_init: must be sorted"):
        rigid.simulate(p, [], np.random.default_rng(0), x_init=[0.1, 0.0, 0.2])
    with pytest.raises(ConfigError, match="v_init: must be 3 finite numbers"):
        rigid.simulate(p, [], np.random.default_rng(0), v_init=[1.0, 2.0])


# Continuation: a run of T in pieces is the run of T, event for event.
PIECES_OBS = ["temperature", "com", "wall_energy", "final_state", "profiles", "particle_ke"]


def in_pieces(params, n, seed, observables=PIECES_OBS):
    """One run of params and the same run as n continued runs of t_end / n."""
    one = rigid.simulate(params, observables, np.random.default_rng(seed), return_state=True)
    rng = np.random.default_rng(seed)
    piece = {**params, "t_end": params["t_end"] / n}
    state, parts = None, []
    for _ in range(n):
        r = rigid.simulate(piece, observables, rng, state=state, return_state=True)
        state = r["state"]
        parts.append(r)
    return one, parts


@pytest.mark.parametrize("params", [
    {"thermostat": "stochastic", "e": 0.001},
    {"thermostat": "frequency", "period": 0.0243, "e": 0.001},
    {"thermostat": "gaussian", "e": 0.3, "collapse": "tc", "tc": 1e-4},
], ids=["stochastic", "frequency", "tc"])
def test_a_run_in_pieces_equals_one_run_bit_for_bit(params):
    """N = 20, t = 400 in 8 pieces: the sample grid (k sample_dt) goes on across pieces, the
    energy sums are cumulative, counts and averages per piece; the collapse-rate window
    (every 1000 N events), the frequency draws and the TC times carry over."""
    p = {"N": 20, "t_end": 400.0, "sample_dt": 0.5, **params}
    one, parts = in_pieces(p, 8, seed=5)
    for name in ("t", "T", "com", "wall_energy"):
        np.testing.assert_array_equal(np.concatenate([r["series"][name] for r in parts]),
                                      one["series"][name], err_msg=name)
    assert one["series"]["t"].size == 801
    for name in ("x_final", "v_final"):
        np.testing.assert_array_equal(parts[-1]["series"][name], one["series"][name])
    for name in ("dissipated_energy", "wall_energy_total", "T_final", "U0"):
        assert parts[-1]["attrs"][name] == one["attrs"][name], name
    for name, value in one["counts"].items():
        assert sum(r["counts"][name] for r in parts) == value, name
    np.testing.assert_array_equal(sum(r["series"]["profile_counts"] for r in parts),
                                  one["series"]["profile_counts"])
    ke = sum(r["series"]["particle_ke"] * r["counts"]["samples_averaged"] for r in parts)
    np.testing.assert_allclose(ke / one["counts"]["samples_averaged"],
                               one["series"]["particle_ke"], rtol=1e-12)
    s1, s8 = one["state"], parts[-1]["state"]
    assert s8.t == pytest.approx(400.0, rel=1e-15) and s8.k_sample == 801
    for name in ("x", "v", "tl", "t_last", "tree_t", "tree_k"):
        np.testing.assert_array_equal(getattr(s8, name), getattr(s1, name), err_msg=name)
    assert (s8.n_events, s8.next_check, s8.t_check) == (s1.n_events, s1.next_check, s1.t_check)
    if "tc" not in p:
        assert s1.n_events > 3 * 20 * 1000  # the rate check ran, across pieces
    if p["thermostat"] == "frequency":
        assert s8.t_freq == s1.t_freq and one["counts"]["thermostat_events"] == 16460


def test_state_pickles_and_run_leaves_it_alone():
    p = {"N": 10, "t_end": 5.0, "sample_dt": 1.0, "thermostat": "stochastic"}
    state = rigid.init(p, np.random.default_rng(1))
    before = pickle.loads(pickle.dumps(state))
    after, result = rigid.run(state, p, ["temperature"], np.random.default_rng(2))
    for name, value in before._asdict().items():
        np.testing.assert_array_equal(getattr(state, name), value, err_msg=name)
    assert after.t == 5.0 and result["counts"]["collisions"] > 0
    again = pickle.loads(pickle.dumps(after))
    assert isinstance(again, rigid.State) and again.t == 5.0


def test_a_log_grid_does_not_continue():
    p = {"N": 10, "t_end": 5.0, "sample_dt": 0.01, "sample_grid": "log"}
    r = rigid.simulate(p, ["temperature"], np.random.default_rng(1), return_state=True)
    with pytest.raises(ConfigError, match="sample_grid: log cannot continue"):
        rigid.simulate(p, ["temperature"], np.random.default_rng(1), state=r["state"])


def test_the_last_grid_time_is_sampled_when_it_passes_t_end_by_round_off():
    """t_end = 0.3, sample_dt = 0.1: the last grid time 3 x 0.1 = 0.30000000000000004 lies
    past t_end; it is still sampled (elastic, reflecting: T stays T0 = 1)."""
    r = run(np.random.default_rng(0), N=10, t_end=0.3, sample_dt=0.1, thermostat="reflecting")
    assert r["series"]["t"][-1] > 0.3
    np.testing.assert_allclose(r["series"]["T"], 1.0, rtol=1e-12)


@pytest.mark.parametrize("init, t_end", [("random", 20.0), ("lattice_one_moving", 0.05)])
def test_the_event_tree_holds_each_subtree_s_first_event_left_on_a_tie(init, t_end):
    """After a run every node of the tournament tree holds the earlier of its children and
    the left one on a tie (tied inf slots: the padding, and with one particle moving at
    the start most pairs), so the loop takes the earliest event, of equal times the lowest
    slot; no pending event lies before the last one done."""
    p = {"N": 100, "e": 0.005, "t_end": t_end, "sample_dt": t_end, "init": init,
         "thermostat": "stochastic"}
    r = rigid.simulate(p, [], np.random.default_rng(3), return_state=True)
    s = r["state"]
    tt, tk, P = s.tree_t, s.tree_k, s.tree_t.size // 2
    np.testing.assert_array_equal(tk[P:], np.arange(P))
    n = np.arange(1, P)
    first = tt[2 * n] <= tt[2 * n + 1]
    np.testing.assert_array_equal(tt[n], np.where(first, tt[2 * n], tt[2 * n + 1]))
    np.testing.assert_array_equal(tk[n], np.where(first, tk[2 * n], tk[2 * n + 1]))
    assert r["counts"]["collisions"] > 20
    assert np.sum(tt[P:P + 101] == np.inf) > (40 if init != "random" else 0)
    assert np.all(tt[P:P + 101] >= np.max(s.tl))
