"""Soft engine, cooling runs: the adaptive step (h_mode adaptive) against fixed h.

Fixed seeds throughout. The agreement test compares replica-mean ln T(t) of adaptive and
fixed runs (same seeds, so the same initial states) in bins of gamma t, with a tolerance of
4 standard errors of the difference from the replica spread (trajectories decorrelate by
chaos, so a per-trajectory comparison would test nothing).
"""

import numpy as np
import pytest

from granular1d.engine import soft
from granular1d.errors import ConfigError


def cooling(**kw):
    p = {"N": 300, "rho": 0.83, "gamma": 0.1, "T0": 1.0, "thermostat": "reflecting",
         "h": 0.002, "t_end": 300.0, "sample_dt": 0.5}
    p.update(kw)
    return p


# ----------------------------------------------------------------------------- plumbing
def test_time_keys_equal_step_keys_with_fixed_h():
    a = soft.simulate(cooling(N=50, t_end=4.0, sample_dt=0.2, t_eq=1.0),
                      ["temperature", "particle_ke"], np.random.default_rng(0), return_state=True)
    p = cooling(N=50, n_steps=2000, sample_every=100, eq_steps=500)
    for key in ("t_end", "sample_dt"):
        del p[key]
    b = soft.simulate(p, ["temperature", "particle_ke"], np.random.default_rng(0),
                      return_state=True)
    np.testing.assert_array_equal(a["series"]["T"], b["series"]["T"])
    np.testing.assert_array_equal(a["series"]["particle_ke"], b["series"]["particle_ke"])
    np.testing.assert_array_equal(a["state"].x, b["state"].x)
    assert a["counts"] == b["counts"]


def test_adaptive_with_h_max_equal_h_is_fixed_h():
    """h_max = h and T < T0: the step never changes, and the re-synchronisation at each
    sample (ratio 1) reproduces the fixed-h run."""
    h = 1.0 / 512  # sample_dt / h exact in binary
    v0 = soft.maxwell_boltzmann(100, 0.9, np.random.default_rng(5))
    base = cooling(N=100, h=h, t_end=5.0, sample_dt=0.25)
    f = soft.simulate(base, ["temperature"], np.random.default_rng(0), v_init=v0,
                      return_state=True)
    a = soft.simulate(dict(base, h_mode="adaptive", h_max=h), ["temperature"],
                      np.random.default_rng(0), v_init=v0, return_state=True)
    assert a["counts"]["n_steps"] == f["counts"]["n_steps"] == 2560
    np.testing.assert_allclose(a["series"]["T"], f["series"]["T"], rtol=1e-12)
    np.testing.assert_allclose(a["state"].x, f["state"].x, rtol=1e-12)
    np.testing.assert_allclose(a["series"]["h"], h, rtol=1e-15)


def _cluster_energy_error(h0):
    """gamma = 0 cluster in a huge box started at T = 0.3 < T0 = 1: the step follows the
    kinetic-potential exchange, h changes at almost every sample (every 0.05)."""
    N, L = 10, 2000.0
    x = L / 2 + np.arange(N) * 1.05
    v = soft.maxwell_boltzmann(N, 0.3, np.random.default_rng(0))
    p = cooling(N=N, rho=N / L, gamma=0.0, h=h0, h_mode="adaptive", h_max=0.1, t_end=10.0,
                sample_dt=0.05)
    out = soft.simulate(p, ["energy"], np.random.default_rng(0), x_init=x, v_init=v)
    E = out["series"]["total"]
    return np.sqrt(np.mean((E - E[0]) ** 2)), out["series"]["h"]


def test_step_changes_keep_second_order():
    hs = np.array([0.002, 0.001, 0.0005])
    res = [_cluster_energy_error(h) for h in hs]
    errs = [r[0] for r in res]
    for _, hh in res:
        assert len(np.unique(hh)) >= 8  # the step really changes
    assert np.polyfit(np.log(hs), np.log(errs), 1)[0] == pytest.approx(2.0, abs=0.4)


def test_adaptive_conserves_momentum():
    rng = np.random.default_rng(3)
    N, L = 30, 1e4
    x = 5000.0 + np.arange(N) * 1.02
    p = cooling(N=N, rho=N / L, gamma=1.0, h_mode="adaptive", h_max=0.05, t_end=20.0,
                sample_dt=0.1)
    out = soft.simulate(p, ["energy"], rng, x_init=x, return_state=True)
    assert out["counts"]["wall_hits_left"] == out["counts"]["wall_hits_right"] == 0
    assert len(np.unique(out["series"]["h"])) > 3
    assert abs(out["state"].v_half.sum()) < 1e-11


def test_adaptive_segments_resume_bit_identically():
    p = cooling(N=60, h_mode="adaptive", t_end=20.0, sample_dt=0.25)
    one = soft.simulate(p, ["temperature"], np.random.default_rng(5), return_state=True)
    rng = np.random.default_rng(5)
    a = soft.simulate(dict(p, t_end=10.0), ["temperature"], rng, return_state=True)
    b = soft.simulate(dict(p, t_end=10.0), ["temperature"], rng, state=a["state"],
                      return_state=True)
    np.testing.assert_array_equal(b["state"].x, one["state"].x)
    np.testing.assert_array_equal(np.r_[a["series"]["T"], b["series"]["T"]], one["series"]["T"])
    np.testing.assert_allclose(b["series"]["t"], one["series"]["t"][40:], rtol=1e-14)
    assert a["counts"]["n_steps"] + b["counts"]["n_steps"] == one["counts"]["n_steps"]


# ----------------------------------------------------------------------------- physics
def _replicas(mode, n_rep=6, **kw):
    out = []
    for seed in range(n_rep):
        extra = {"h_mode": "adaptive", "h_max": 0.01} if mode == "adaptive" else {}
        r = soft.simulate(cooling(**extra, **kw), ["temperature", "energy"],
                          np.random.default_rng(100 + seed))
        out.append(r)
    return out


@pytest.fixture(scope="module")
def runs():
    return {"fixed": _replicas("fixed"), "adaptive": _replicas("adaptive")}


def test_adaptive_agrees_with_fixed_on_ln_T(runs):
    """Replica-mean ln T in bins of gamma t: |difference| <= 4 standard errors (from the
    spread of both replica sets) + 0.01 (a 1 % systematic allowed for the step)."""
    t = runs["fixed"][0]["series"]["t"]
    np.testing.assert_allclose(runs["adaptive"][0]["series"]["t"], t, rtol=1e-12)
    lnT = {m: np.log([r["series"]["T"] for r in rs]) for m, rs in runs.items()}
    gt = 0.1 * t
    for lo, hi in ((1, 3), (3, 10), (10, 30)):
        sel = (gt >= lo) & (gt < hi)
        a = lnT["adaptive"][:, sel].mean(axis=1)
        f = lnT["fixed"][:, sel].mean(axis=1)
        se = np.sqrt(a.var(ddof=1) / a.size + f.var(ddof=1) / f.size)
        assert abs(a.mean() - f.mean()) <= 4 * se + 0.01, (lo, hi, a.mean() - f.mean(), se)


def test_adaptive_step_grows_and_counts_steps(runs):
    fixed_steps = runs["fixed"][0]["counts"]["n_steps"]
    assert fixed_steps == 150_000
    for r in runs["adaptive"]:
        h = r["series"]["h"]
        assert h[-1] == pytest.approx(0.01)  # reached the cap
        assert h[-1] > 4 * h[0]
        # steps actually taken: each sample interval 0.5 in steps of h
        assert r["counts"]["n_steps"] == int(np.sum(np.round(0.5 / h)))
        assert r["counts"]["n_steps"] < 0.35 * fixed_steps


def test_energy_decreases_in_cooling(runs):
    """With gamma > 0 and reflecting walls dE/dt = -sum g (dv)^2 <= 0 (the exact law; the
    dissipative map alone never heats, tests/test_soft.py). The sampled E carries the
    leap-frog's bounded O(h^2) fluctuation, so the law is tested on block means of 5 % of
    the run, and the start value is never exceeded by more than that fluctuation."""
    for mode in ("fixed", "adaptive"):
        for r in runs[mode]:
            E = r["series"]["total"]
            blocks = E[: E.size // 20 * 20].reshape(20, -1).mean(axis=1)
            assert np.all(np.diff(blocks) < 0), mode
            assert E.max() <= E[0] * (1 + 1e-3)


# ----------------------------------------------------------------------------- interface
@pytest.mark.parametrize(("params", "match"), [
    ({"h_mode": "adaptive", "t_end": 0.0}, "t_end"),
    ({"h_mode": "adaptive", "sample_dt": 0.0}, "sample_dt"),
    ({"h_mode": "adaptive", "sample_every": 10}, "sample_every"),
    ({"h_mode": "adaptive", "eq_steps": 10}, "eq_steps"),
    ({"h_mode": "adaptive", "h_max": 0.001}, "h_max"),
    ({"h_mode": "adaptive", "thermostat": "frequency"}, "frequency"),
    ({"h_mode": "adaptive", "thermostat": "wall_particle_nh"}, "wall_particle_nh"),
    ({"h_mode": "adaptive", "sample_dt": 400.0}, "sample_dt"),
    ({"h_mode": "adaptive", "t_eq": 300.0}, "t_eq"),
    ({"h_mode": "jumpy"}, "h_mode"),
    ({"h_max": 0.2}, "h_max"),
    ({"n_steps": 1000}, "t_end and n_steps"),
    ({"sample_every": 10}, "sample_dt and sample_every"),
    ({"t_end": 1.0001}, "multiple of h"),
    ({"sample_dt": 0.0031}, "multiple of h"),
])
def test_bad_adaptive_params_raise(params, match):
    with pytest.raises(ConfigError, match=match):
        soft.simulate(cooling(N=10, **params), ["temperature"], np.random.default_rng(0))


def test_budget_exhausted_raises():
    with pytest.raises(ConfigError, match="budget"):
        soft.simulate(cooling(N=10, h_mode="adaptive", n_steps=500), ["temperature"],
                      np.random.default_rng(0))
    out = soft.simulate(cooling(N=10, h_mode="adaptive", t_end=5.0, n_steps=10**6),
                        ["temperature"], np.random.default_rng(0))
    assert out["counts"]["n_steps"] < 10**6
