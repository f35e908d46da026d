"""Soft-particle engine: integrator order, implicit dissipation, thermostats, errors.

All runs use fixed seeds. Energy-error orders are fitted slopes of log(error) vs log(h);
thermostat temperatures are compared with a tolerance of 4 block-averaging standard errors
(Flyvbjerg-Petersen: the largest standard error over the blocking levels) of the run itself.
"""

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import yaml

from granular1d.engine import soft
from granular1d.stats.analysis import block_average, equilibration_index
from granular1d.errors import ConfigError, InstabilityError

ROOT = Path(__file__).resolve().parents[1]


def base(**kw):
    p = {"N": 10, "rho": 0.5, "gamma": 0.0, "T0": 1.0, "thermostat": "reflecting",
         "n_steps": 100, "sample_every": 10}
    p.update(kw)
    return p


def block_se(x):
    """Flyvbjerg-Petersen blocking: largest standard error of the mean over blocking levels."""
    x = np.asarray(x, dtype=float)
    best = 0.0
    while len(x) >= 32:
        best = max(best, np.std(x, ddof=1) / np.sqrt(len(x)))
        n = len(x) // 2 * 2
        x = 0.5 * (x[0:n:2] + x[1:n:2])
    return best


def slope(hs, errs):
    return np.polyfit(np.log(hs), np.log(errs), 1)[0]


# ----------------------------------------------------------------------------- linear algebra
def test_thomas_equals_solve_banded():
    rng = np.random.default_rng(0)
    n = 60
    lower = -rng.random(n) * 0.3
    upper = -rng.random(n) * 0.3
    diag = 1.0 + np.abs(lower) + np.abs(upper) + rng.random(n)
    rhs = rng.standard_normal(n)
    ab = np.zeros((3, n))
    ab[0, 1:] = upper[:-1]
    ab[1] = diag
    ab[2, :-1] = lower[1:]
    ref = scipy.linalg.solve_banded((1, 1), ab, rhs)
    np.testing.assert_allclose(soft.thomas(lower, diag, upper, rhs), ref, rtol=1e-13, atol=1e-14)


def test_wca_force_is_minus_the_slope_of_the_potential_and_both_vanish_at_rc():
    """The loop's WCA force and energy (`_wca_force`, `_wca_energy`, behind `wca_force` and
    `wca_potential`): F = -dU/dr over the core (central differences, d = 1e-6: error ~1e-9),
    U = F = 0 at the cut rc = 2^(1/6); the start's vectorised force (`_forces`) agrees to
    the last bits."""
    r = np.linspace(0.9, soft.RC - 1e-3, 200)
    d = 1e-6
    slope = (soft.wca_potential(r + d) - soft.wca_potential(r - d)) / (2 * d)
    np.testing.assert_allclose(soft.wca_force(r), -slope, rtol=1e-7, atol=1e-6)
    at_rc = np.array([soft.RC * (1 - 1e-12)])
    assert abs(soft.wca_potential(at_rc)[0]) < 1e-9 and abs(soft.wca_force(at_rc)[0]) < 1e-9
    x = np.cumsum(np.r_[0.5, 1.0 + 0.12 * np.random.default_rng(0).random(30)])
    a, _ = soft._forces(x, soft.X_TETHER, False)
    F = soft.wca_force(np.diff(x))
    np.testing.assert_allclose(a, np.r_[-F, 0.0] + np.r_[0.0, F], rtol=1e-13, atol=1e-12)


def _appendix_step(x, v, h, gamma, p):
    """One leap-frog step of the paper's Appendix, its tridiagonal system for v(t + h/2)
    (docs/model.md, "Soft particles") solved dense, in NumPy."""
    n = len(x)
    r = np.diff(x)
    c = r < soft.RC
    F = np.zeros(n - 1)
    F[c] = 24.0 * r[c] ** -7 * (2.0 * r[c] ** -6 - 1.0)
    a = np.zeros(n)
    a[:-1] -= F
    a[1:] += F
    g = np.where(c, gamma * np.clip(soft.RC - r, 0, None) ** p, 0.0)
    A = np.eye(n)
    b = v + h * a
    for k in range(n - 1):  # pair (k, k+1)
        hg = 0.5 * h * g[k]
        for i, j in ((k, k + 1), (k + 1, k)):
            A[i, i] += hg
            A[i, j] -= hg
            b[i] += -hg * v[i] + hg * v[j]
    vn = np.linalg.solve(A, b)
    return x + h * vn, vn


def test_compiled_step_equals_the_dense_appendix_system():
    rng = np.random.default_rng(1)
    N, L, h = 12, 200.0, 0.002
    x = 90.0 + np.cumsum(np.r_[0.0, 1.0 + 0.15 * rng.random(N - 1)])  # most pairs in contact
    v = rng.standard_normal(N)
    params = base(N=N, rho=N / L, gamma=3.0, n_steps=1, sample_every=1, h=h)
    out = soft.simulate(params, [], rng, state=soft.State(x, v), return_state=True)
    x_ref, v_ref = _appendix_step(x, v, h, 3.0, 0.5)
    np.testing.assert_allclose(out["state"].v_half, v_ref, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(out["state"].x, x_ref, rtol=1e-14, atol=1e-13)


@pytest.mark.parametrize("thermostat", ["stochastic", "wall_particle_nh"])
def test_whole_line_step_gives_the_arrays_of_the_chains_step(monkeypatch, thermostat):
    """The dense step (`_sweep_all`, `_back_drift`: the whole line) and the chains' step
    (`_kick`) are one sweep: either forced at every step gives the same arrays bit for bit
    (rho = 0.95: most pairs in contact, some not)."""
    params = base(N=64, rho=0.95, gamma=0.1, thermostat=thermostat, T_wall=1.5, n_steps=3000,
                  sample_every=50, eq_steps=1000)
    out = []
    for dense in (np.inf, -1.0):  # chains only, the whole line only
        monkeypatch.setattr(soft, "DENSE", dense)
        out.append(soft.simulate(params, list(soft.OBSERVABLES), np.random.default_rng(3),
                                 return_state=True))
    chains, line = out
    for key, value in chains["series"].items():
        assert np.array_equal(value, line["series"][key]), key
    assert chains["counts"] == line["counts"]
    assert np.array_equal(chains["state"].v_half, line["state"].v_half)


def _runs(touch, wall):
    """Maximal runs of particles joined by pairs in contact (NumPy reference of
    soft._contacts): (first, last) particle of each; a wall contact joins particle 0."""
    runs, start = [], 0 if wall else None
    for i, t in enumerate(list(touch) + [False]):
        if t and start is None:
            start = i
        if not t and start is not None:
            runs.append((start, i))
            start = None
    return runs


@pytest.mark.parametrize("pattern", ["random", "alternating", "all", "none", "last pair"])
@pytest.mark.parametrize("wall", [False, True])
def test_contact_chains_are_the_maximal_runs(pattern, wall):
    """The contact bookkeeping finds every chain, also with as many chains as possible
    (alternating pairs) and chains at both ends; with and without the flags the drift left."""
    N = 37
    rng = np.random.default_rng(3)
    touch = {"random": rng.random(N - 1) < 0.4, "alternating": np.arange(N - 1) % 2 == 0,
             "all": np.ones(N - 1, bool), "none": np.zeros(N - 1, bool),
             "last pair": np.arange(N - 1) == N - 2}[pattern]
    x = np.concatenate([[0.5], 0.5 + np.cumsum(np.where(touch, 1.05, 1.3))])
    w = soft.Work.empty(N)
    for fresh in (False, True):  # fresh: flags already set (only the end pairs redone)
        n, pairs = soft._contacts(x, wall, w.flags, w.words, w.edges, fresh)
        assert pairs == touch.sum()
        assert [tuple(w.edges[2 * k:2 * k + 2]) for k in range(n)] == _runs(touch, wall)


def test_dissipative_step_conserves_momentum_never_heats():
    rng = np.random.default_rng(2)
    for _ in range(200):
        n = int(rng.integers(2, 40))
        x = np.cumsum(np.r_[0.0, 0.9 + 0.3 * rng.random(n - 1)])
        v = rng.standard_normal(n) * rng.uniform(0.1, 10)
        gamma, h = rng.uniform(0, 50), rng.uniform(1e-4, 0.05)
        vn = soft.dissipative_step(x, v, np.zeros(n), h, gamma, 0.5)
        assert abs(vn.sum() - v.sum()) <= 1e-13 * n * np.abs(v).max()
        assert np.dot(vn, vn) <= np.dot(v, v) * (1 + 1e-14)


def test_engine_conserves_momentum_with_dissipation():
    rng = np.random.default_rng(3)
    N, L = 30, 1e4
    x = 5000.0 + np.arange(N) * 1.02
    params = base(N=N, rho=N / L, gamma=1.0, n_steps=5000, sample_every=50)
    out = soft.simulate(params, ["energy"], rng, x_init=x, return_state=True)
    assert out["counts"]["wall_hits_left"] == out["counts"]["wall_hits_right"] == 0
    p_end = out["state"].v_half.sum()
    # v(-h/2) = v(0) - (h/2) a(0) has total momentum 0 (MB start, pair forces)
    assert abs(p_end) < 1e-11
    E = out["series"]["total"]
    assert E[-1] < 0.9 * E[0]


# ----------------------------------------------------------------------------- energy orders
HS = np.array([0.004, 0.002, 0.001])


def _cluster_energy_error(h):
    """gamma = 0, a compressed cluster in a huge box: interacting, no wall contact."""
    N, L = 10, 2000.0
    x = L / 2 + np.arange(N) * 1.05
    params = base(N=N, rho=N / L, T0=1.0, n_steps=int(round(10 / h)), sample_every=1, h=h)
    out = soft.simulate(params, ["energy"], np.random.default_rng(0), x_init=x)
    assert out["counts"]["wall_hits_left"] + out["counts"]["wall_hits_right"] == 0
    E = out["series"]["total"]
    return np.sqrt(np.mean((E - E[0]) ** 2))


def test_energy_error_second_order_without_walls():
    errs = [_cluster_energy_error(h) for h in HS]
    assert slope(HS, errs) == pytest.approx(2.0, abs=0.2)


def _wall_scene_error(h, mode, s):
    """Particle 0 is pressed into the left wall by particle 1 (in contact while it reflects);
    both start and end free, so |E_end - E_start| is the integration error of the episode."""
    L = 50.0
    x = np.array([0.1, 1.3])
    v = np.array([-0.2 - 0.3 * s, -2.0])
    params = base(N=2, rho=2 / L, n_steps=int(round(4.0 / h)), sample_every=1, h=h,
                  wall_reflection=mode)
    out = soft.simulate(params, ["energy"], np.random.default_rng(0), x_init=x, v_init=v,
                        return_state=True)
    st = out["state"]
    assert np.diff(st.x)[0] > soft.RC and st.v_half.min() > 0  # free at the end
    assert out["counts"]["wall_hits_left"] >= 1
    E = out["series"]["total"]
    return abs(E[-1] - E[0])


@pytest.mark.parametrize(("mode", "order", "tol"), [("plain", 1.0, 0.25), ("located", 2.0, 0.25)])
def test_energy_error_order_with_wall_contact(mode, order, tol):
    hs = np.array([0.004, 0.002, 0.001, 0.0005])
    errs = np.array([[_wall_scene_error(h, mode, s) for h in hs] for s in np.linspace(0, 1, 12)])
    assert slope(hs, errs.mean(axis=0)) == pytest.approx(order, abs=tol)


def test_located_reflection_beats_plain():
    plain = np.mean([_wall_scene_error(0.0005, "plain", s) for s in np.linspace(0, 1, 12)])
    loc = np.mean([_wall_scene_error(0.0005, "located", s) for s in np.linspace(0, 1, 12)])
    assert loc < plain / 20


def test_free_particle_reflection_is_exact():
    params = base(N=2, rho=2 / 100.0, n_steps=3000, sample_every=1, h=0.002)
    out = soft.simulate(params, ["energy"], np.random.default_rng(0),
                        x_init=[0.3, 50.0], v_init=[-1.7, 0.0], return_state=True)
    assert out["counts"]["wall_hits_left"] == 1
    np.testing.assert_allclose(out["series"]["total"], 0.5 * 1.7**2, rtol=1e-13)
    assert out["state"].x[0] == pytest.approx(1.7 * 6.0 - 0.3, rel=1e-12)


# ----------------------------------------------------------------------------- thermostats
def _thermostat_T(thermostat, period_steps=100, n_steps=4_000_000, seed=11):
    params = {"N": 20, "rho": 0.83, "gamma": 0.0, "T0": 1.0, "thermostat": thermostat,
              "period_steps": period_steps, "n_steps": n_steps, "sample_every": 50,
              "eq_steps": n_steps // 8}
    out = soft.simulate(params, ["temperature"], np.random.default_rng(seed))
    T = out["series"]["T"][out["series"]["t"] >= params["eq_steps"] * 0.002]
    return T.mean(), block_se(T), out


@pytest.mark.parametrize("thermostat", ["stochastic", "wall_particle_nh"])
def test_thermostat_holds_T_wall(thermostat):
    T, se, out = _thermostat_T(thermostat)
    assert se < 0.03
    assert abs(T - 1.0) < 4 * se, (T, se)
    if thermostat == "stochastic":
        assert out["counts"]["thermostat_events"] > 1000
    else:
        assert out["counts"]["wall_particle_contact_steps"] > 10000


def test_nose_hoover_wall_particle_has_mean_kinetic_energy_T_wall_over_2():
    """Exact law of the thermostat: zeta' = (p_w^2 / T_wall - 1) / tau^2 with zeta bounded, so
    the time average of p_w^2 over a run is T_wall (1 + tau^2 (zeta_end - zeta_start) / t),
    here T_wall to ~1e-4 (tau = 0.15, t = 700 after eq_steps). Measured: the second moment of
    the wall particle's velocity histogram filled at every step (wall_v_hist, 50 bins over
    +-5 sqrt(T_wall): binning error w^2 / 12 = 0.33 % of T_wall, the only error of size; the
    histogram holds the step's midpoint velocity, O(h^2) from the law's). Tolerance 1 %
    (3 x the binning term), T_wall = 1.5, fixed seed: a target temperature 5 % off fails."""
    params = {"N": 20, "rho": 0.83, "gamma": 0.0, "T0": 1.5, "T_wall": 1.5, "n_steps": 400_000,
              "sample_every": 1, "eq_steps": 50_000, "thermostat": "wall_particle_nh",
              "hist_vmax": 5.0 * np.sqrt(1.5)}
    out = soft.simulate(params, ["temperature", "wall_v_hist"], np.random.default_rng(7))
    hist, edges = out["series"]["wall_v_hist"], out["series"]["wall_v_hist_edges"]
    centres = 0.5 * (edges[1:] + edges[:-1])
    assert out["counts"]["wall_v_hist_overflow"] == 0 and hist.sum() > 100_000
    mean_p2 = (hist * centres**2).sum() / hist.sum()
    assert mean_p2 == pytest.approx(1.5, rel=0.01)


PAPER_SOFT = yaml.safe_load((ROOT / "config/paper.yaml").read_text())["table1"]["soft"]


@pytest.mark.parametrize(("case", "thermostat", "period"), [
    ("gaussian", "gaussian", 100), ("constant", "constant", 100),
    ("frequency_a", "frequency", 100), ("frequency_b", "frequency", 1),
])
def test_thermostat_matches_table_I(case, thermostat, period):
    """The paper's system (N = 100, rho = 0.83, gamma = 0), 1.2e6 steps: the mean after the
    MSER-5 transient within 4 combined standard errors (our blocking error, the paper's +-)
    of Table I's soft column."""
    params = {"N": 100, "rho": 0.83, "gamma": 0.0, "T0": 1.0, "thermostat": thermostat,
              "period_steps": period, "n_steps": 1_200_000, "sample_every": 50}
    T = soft.simulate(params, ["temperature"], np.random.default_rng(11))["series"]["T"]
    avg = block_average(T[equilibration_index(T):])
    assert avg["plateau"]
    ref = PAPER_SOFT[case]
    assert abs(avg["mean"] - ref["value"]) < 4 * np.hypot(avg["err"], ref["err"]), (avg, ref)


def _energy(params, state):
    """Total energy of a state: one sample of a 1-step continuation (rng untouched before)."""
    out = soft.simulate(dict(params, n_steps=1, sample_every=1, eq_steps=0), ["energy"],
                        np.random.default_rng(0), state=state)
    return out["series"]["total"][0]


def _balance_residual(thermostat, h, seed):
    """|E(t_end) - E(0) - boundary energy| of an elastic run to t = 200 (N = 20, rho = 0.83)."""
    n = int(round(200.0 / h))
    params = {"N": 20, "rho": 0.83, "gamma": 0.0, "T0": 1.0, "thermostat": thermostat,
              "n_steps": n, "sample_every": n, "h": h}
    out = soft.simulate(params, ["energy", "boundary_energy"], np.random.default_rng(seed),
                        return_state=True)
    assert out["counts"]["thermostat_events"] > 200
    net = out["attrs"]["boundary_energy_per_step"] * n
    return abs(_energy(params, out["state"]) - out["series"]["total"][0] - net)


@pytest.mark.parametrize("thermostat", ["stochastic", "gaussian"])
def test_boundary_energy_balances_the_energy_change(thermostat):
    """gamma = 0: the energy the wall hands over equals the change of the total energy up to
    the integrator's error, which falls as h^2 (mean over 8 seeds; order within 0.3 of 2).
    A wrongly booked wall event would leave a residual that does not fall with h."""
    hs = np.array([0.002, 0.001, 0.0005])
    res = np.mean([[_balance_residual(thermostat, h, seed) for h in hs] for seed in range(8)],
                  axis=0)
    assert slope(hs, res) == pytest.approx(2.0, abs=0.3), res


# ----------------------------------------------------------------------------- instabilities
def test_overlapping_start_raises():
    with pytest.raises(InstabilityError, match=r"overlapping.*h <="):
        soft.simulate(base(rho=1.3), ["temperature"], np.random.default_rng(0))
    x = np.arange(10) * 1.5
    x[4] = x[3] + 0.8
    with pytest.raises(InstabilityError, match="particles 3 and 4 start overlapping"):
        soft.simulate(base(rho=0.5), ["temperature"], np.random.default_rng(0), x_init=x)


def test_too_hot_raises_with_smaller_h_that_works():
    params = base(N=100, rho=0.83, T0=300.0, n_steps=2000)
    with pytest.raises(InstabilityError, match=r"too hard for h = 0.002.*try h <= ") as exc:
        soft.simulate(params, ["temperature", "energy"], np.random.default_rng(0))
    h_try = float(str(exc.value).rsplit("h <= ", 1)[1])
    assert h_try < 0.002
    params.update(h=h_try, n_steps=int(2000 * 0.002 / h_try))
    out = soft.simulate(params, ["temperature", "energy"], np.random.default_rng(0))
    assert np.all(np.isfinite(out["series"]["T"]))


def test_far_too_hot_never_returns_nan():
    with pytest.raises(InstabilityError, match="try h <="):
        soft.simulate(base(N=50, rho=0.8, T0=1e5, n_steps=1000), ["energy"],
                      np.random.default_rng(0))


# ----------------------------------------------------------------------------- interface
@pytest.mark.parametrize(("key", "value"), [
    ("N", 1), ("N", 2.5), ("N", True), ("rho", 0.0), ("rho", "0.8"), ("gamma", -0.1),
    ("h", 0.0), ("h", 1.0), ("T0", -1.0), ("T_wall", 0.0), ("thermostat", "hot"),
    ("period_steps", 0), ("nh_tau", 0.0), ("tether_k", -1.0), ("n_steps", 0),
    ("sample_every", 0), ("eq_steps", 100), ("eq_steps", -1), ("hist_bins", 0),
    ("hist_vmax", 0.0), ("dis_exponent", -1.0), ("gamma", float("nan")),
    ("wall_reflection", "sticky"), ("gama", 0.1),
])
def test_bad_params_raise_config_error(key, value):
    with pytest.raises(ConfigError, match=key):
        soft.simulate(base(**{key: value}), ["temperature"], np.random.default_rng(0))


def test_missing_param_and_bad_observables():
    p = base()
    del p["rho"]
    with pytest.raises(ConfigError, match="rho"):
        soft.simulate(p, [], np.random.default_rng(0))
    with pytest.raises(ConfigError, match="observables"):
        soft.simulate(base(), ["temperature", "pressure"], np.random.default_rng(0))
    with pytest.raises(ConfigError, match="observables"):
        soft.simulate(base(), "temperature", np.random.default_rng(0))


def test_only_requested_observables_and_shapes():
    out = soft.simulate(base(n_steps=1000, sample_every=10), ["temperature"],
                        np.random.default_rng(0))
    assert set(out["series"]) == {"t", "T"}
    assert len(out["series"]["T"]) == 100
    assert out["series"]["T"][0] == pytest.approx(1.0, abs=1e-4)  # T0 exactly, up to O(h^2)
    params = base(N=40, rho=0.8, thermostat="wall_particle_nh", n_steps=20000, sample_every=20,
                  eq_steps=5000, hist_bins=10, gamma=0.01)
    out = soft.simulate(params, list(soft.OBSERVABLES), np.random.default_rng(1))
    s, c = out["series"], out["counts"]
    n_eq = c["n_samples_eq"]
    assert n_eq == 750
    assert s["speed_hist"].sum() + c["speed_hist_overflow"] == 40 * n_eq
    assert s["wall_v_hist"].sum() + c["wall_v_hist_overflow"] == n_eq
    assert s["particle_ke"].shape == (40,)
    for v in s.values():
        assert np.all(np.isfinite(v))
    assert "boundary_energy_per_step" in out["attrs"]


def test_profiles_and_potential_energy_are_those_of_the_sampled_states():
    """The kernel's density profile and potential energy against numpy computations on the
    states at the sample times, obtained independently by continuing the run segment by
    segment (continuations are bit-identical): same counts per bin, same energies."""
    N, every, n_seg, eq_seg, bins = 30, 20, 60, 15, 8
    params = base(N=N, rho=0.8, thermostat="wall_particle_nh", gamma=0.05, T0=2.0,
                  n_steps=every * n_seg, sample_every=every, eq_steps=every * eq_seg,
                  hist_bins=bins)
    whole = soft.simulate(params, ["profiles", "energy"], np.random.default_rng(3))
    L, k, x0 = N / 0.8, 100.0, -soft.RC
    # the start: lattice, wall particle at its tether
    rng, state, states = np.random.default_rng(3), None, [(soft.lattice(N, L), x0)]
    for _ in range(n_seg - 1):
        state = soft.simulate(dict(params, n_steps=every, eq_steps=0), [], rng, state=state,
                              return_state=True)["state"]
        states.append((state.x, state.x_w))
    counts = np.zeros(bins, dtype=np.int64)
    pe = []
    for j, (x, xw) in enumerate(states):
        pe.append(soft.wca_potential(np.diff(x)).sum() + 0.5 * k * (xw - x0) ** 2
                  + float(soft.wca_potential(x[0] - xw)))
        if j >= eq_seg:
            np.add.at(counts, np.clip(np.floor(x * bins / L).astype(int), 0, bins - 1), 1)
    np.testing.assert_array_equal(whole["series"]["profile_counts"], counts)
    np.testing.assert_allclose(whole["series"]["profile_density"],
                               counts * bins / (N * (n_seg - eq_seg)), rtol=1e-15)
    np.testing.assert_allclose(whole["series"]["potential"], pe, rtol=1e-9, atol=1e-12)


def test_wall_particle_start_does_not_overlap():
    params = base(N=50, rho=0.83, thermostat="wall_particle_nh", n_steps=1, sample_every=1)
    out = soft.simulate(params, ["energy"], np.random.default_rng(0))
    assert out["series"]["potential"][0] < 1e-12  # lattice and tether touch nothing


def test_segments_resume_bit_identically():
    params = base(N=30, rho=0.8, thermostat="wall_particle_nh", gamma=0.01, n_steps=4000)
    one = soft.simulate(params, ["temperature"], np.random.default_rng(5), return_state=True)
    rng = np.random.default_rng(5)
    a = soft.simulate(dict(params, n_steps=2000), ["temperature"], rng, return_state=True)
    b = soft.simulate(dict(params, n_steps=2000), ["temperature"], rng, state=a["state"],
                      return_state=True)
    np.testing.assert_array_equal(b["state"].x, one["state"].x)
    wall = ("x_w", "p_w", "zeta")
    assert [getattr(b["state"], k) for k in wall] == [getattr(one["state"], k) for k in wall]
    np.testing.assert_array_equal(np.r_[a["series"]["T"], b["series"]["T"]], one["series"]["T"])
    np.testing.assert_allclose(b["series"]["t"], one["series"]["t"][200:])
