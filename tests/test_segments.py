"""Checkpointed segments: a segmented run equals one long run, and a run killed after a
checkpoint resumes and ends bit-identical to one never killed."""
import functools

import numpy as np
import pytest
from conftest import assert_same_run, kill_and_resume

from granular1d.engine import segments, soft
from granular1d.errors import ConfigError
from granular1d.engine.runner import check_segments

OBS = ["temperature", "profiles", "boundary_energy", "dissipation", "final_state"]


def params(thermostat, **extra):
    return {"N": 20, "rho": 0.5, "gamma": 0.1, "T0": 1.0, "thermostat": thermostat,
            "n_steps": 40000, "sample_every": 100, **extra}


@pytest.mark.parametrize("thermostat", ["stochastic", "wall_particle_nh"])
def test_segmented_run_equals_one_long_run(thermostat, tmp_path):
    p = params(thermostat)
    one = soft.simulate(p, OBS, np.random.default_rng(3), return_state=True)
    seg = segments.run(soft.simulate, p, OBS, np.random.default_rng(3), 8, tmp_path / "ck",
                       log=lambda *_: None)
    s1, s8 = one["series"], seg["series"]
    for name in ("T", "dissipation", "x_final", "v_final"):  # the run's end: the last segment's
        np.testing.assert_array_equal(s8[name], s1[name], err_msg=name)
    # sample times: offset + k h against k' h, equal to rounding (the trajectory is exact)
    np.testing.assert_allclose(s8["t"], s1["t"], rtol=1e-14, atol=0)
    np.testing.assert_array_equal(s8["segment_profile_counts"].sum(axis=0),
                                  s1["profile_counts"])
    for name in ("boundary_steps", "boundary_wall_hits", "boundary_contact_steps",
                 "boundary_contacts", "n_samples"):
        assert seg["counts"][name] == one["counts"][name], name
    # one float sum against a sum of eight partial sums: equal to rounding
    assert s8["segment_boundary_energy_total"].sum() == pytest.approx(
        one["attrs"]["boundary_energy_total"], rel=1e-10, abs=1e-12)
    assert seg["params"]["n_steps"] == p["n_steps"] and seg["attrs"]["segments"] == 8
    np.testing.assert_allclose(s8["segment_t_end"], np.arange(1, 9) * 5000 * 0.002, rtol=1e-14)
    if thermostat == "wall_particle_nh":
        assert one["counts"]["boundary_contacts"] > 10  # the contact counter was exercised
    else:
        assert one["counts"]["boundary_wall_hits"] > 10


def test_adaptive_run_in_segments_has_the_whole_runs_attributes(tmp_path):
    """A cooling gas at an adaptive step in 3 segments: the same trajectory as in one piece,
    and the run attributes that span the run (the step sizes' range, the first step's
    r_crit) are the whole run's, not the last segment's (here each segment's differ)."""
    p = {"N": 10, "rho": 0.5, "gamma": 0.1, "T0": 4.0, "thermostat": "stochastic",
         "h_mode": "adaptive", "t_end": 30.0, "sample_dt": 0.5}
    one = soft.simulate(p, ["temperature"], np.random.default_rng(4))
    seg = segments.run(soft.simulate, p, ["temperature"], np.random.default_rng(4), 3,
                       tmp_path / "ck", log=lambda *_: None)
    np.testing.assert_array_equal(seg["series"]["T"], one["series"]["T"])
    for name in ("h_min_used", "h_max_used", "r_crit", "h_final", "sim_time"):
        assert seg["attrs"][name] == one["attrs"][name], name
    assert len(set(seg["series"]["segment_h_final"])) == 3  # each segment ends at its own h


class Interrupt(Exception):
    pass


def dying_after(n):
    """soft.simulate that raises Interrupt on its (n + 1)-th call (the same engine to the
    checkpoint fingerprint, which reads the wrapped function's module)."""
    calls = []

    @functools.wraps(soft.simulate)
    def dying(*args, **kw):
        if len(calls) == n:
            raise Interrupt
        calls.append(1)
        return soft.simulate(*args, **kw)
    return dying


def test_resume_after_an_exception_and_stale_checkpoints(tmp_path):
    """In-process: a run stopped after 3 of 6 segments resumes bit-identically; a checkpoint
    of other parameters in the same directory is discarded, not continued."""
    p = params("stochastic", n_steps=12000)
    ref = segments.run(soft.simulate, p, OBS, np.random.default_rng(9), 6, tmp_path / "ref",
                       log=lambda *_: None)
    dying = dying_after(3)

    ck = tmp_path / "ck"
    with pytest.raises(Interrupt):
        segments.run(dying, p, OBS, np.random.default_rng(9), 6, ck, log=lambda *_: None)
    lines = []
    again = segments.run(soft.simulate, p, OBS, np.random.default_rng(9), 6, ck,
                         log=lines.append)
    assert lines[0].startswith("segments: resuming after segment 3/6")
    for name, value in ref["series"].items():
        np.testing.assert_array_equal(again["series"][name], value, err_msg=name)
    other = dict(p, gamma=0.05)
    fresh = segments.run(soft.simulate, other, OBS, np.random.default_rng(9), 6,
                         tmp_path / "fresh", log=lambda *_: None)
    lines = []
    stale = segments.run(soft.simulate, other, OBS, np.random.default_rng(9), 6, ck,
                         log=lines.append)
    assert "belongs to another run" in lines[0]
    np.testing.assert_array_equal(stale["series"]["T"], fresh["series"]["T"])


RUN = """
import sys
from granular1d.engine.runner import run_case
p = dict(N=200, rho=0.2, gamma=0.01, T0=1.0, thermostat="wall_particle_nh",
         n_steps=40 * 20000, sample_every=100)
run_case(engine="soft", run_params=p, observables={obs!r}, base_seed=1998, scene_name="test",
         case="kill", replica=0, out=sys.argv[1], segments=40)
"""


def test_killed_run_resumes_bit_identical(tmp_path):
    """SIGKILL a subprocess run once its first checkpoint is on disk, rerun it, and compare
    every array with a run never killed."""
    never, killed, stdout = kill_and_resume(RUN.format(obs=OBS), tmp_path)
    assert "segment 40/40 (100%)" in stdout and "ETA" in stdout
    assert_same_run(never, killed)


def test_segment_parameters_are_checked():
    p = params("stochastic", n_steps=10000, sample_every=100)
    assert segments.split(p, 4)["n_steps"] == 2500
    with pytest.raises(ConfigError, match="multiples of sample_every"):
        segments.split(p, 3)
    with pytest.raises(ConfigError, match="eq_steps: not allowed"):
        segments.split(dict(p, eq_steps=100), 4)
    with pytest.raises(ConfigError, match=r"segments = 0: must be an integer in \[1, inf\)"):
        segments.split(p, 0)
    rigid = {"N": 10, "t_end": 10.0, "sample_dt": 1.0}
    assert check_segments("rigid", rigid, 2, ["temperature"])["t_end"] == 5.0
    with pytest.raises(ConfigError, match="sample_grid: log cannot continue"):
        check_segments("rigid", dict(rigid, sample_dt=0.01, sample_grid="log"), 2, ["temperature"])
    with pytest.raises(ConfigError, match="wall_speeds cannot continue"):
        check_segments("rigid", rigid, 2, ["wall_speeds"])
    assert check_segments("rigid", rigid, 2, ["wall_energy"])  # joined across segments


def test_snapshot_of_an_unfinished_run_is_its_first_segments(tmp_path):
    p = params("stochastic", n_steps=12000)
    dying = dying_after(2)

    assert segments.snapshot(tmp_path / "ck") is None
    with pytest.raises(Interrupt):
        segments.run(dying, p, OBS, np.random.default_rng(4), 6, tmp_path / "ck",
                     log=lambda *_: None)
    part = segments.snapshot(tmp_path / "ck")
    two = segments.run(soft.simulate, dict(p, n_steps=4000), OBS, np.random.default_rng(4), 2,
                       tmp_path / "two", log=lambda *_: None)
    np.testing.assert_array_equal(part["series"]["T"], two["series"]["T"])
    assert part["attrs"]["segments"] == 2


@pytest.mark.parametrize("damaged", ["progress.pkl", "segment_1.pkl"])
def test_a_damaged_checkpoint_is_named_and_the_run_starts_afresh(tmp_path, damaged):
    """A truncated checkpoint file (written atomically, so damaged afterwards) does not
    block the rerun with an UnpicklingError: the log names the file, the directory is
    discarded and the run ends equal to one never interrupted."""
    p = params("stochastic", n_steps=12000)
    ref = segments.run(soft.simulate, p, OBS, np.random.default_rng(9), 6, tmp_path / "ref",
                       log=lambda *_: None)
    ck = tmp_path / "ck"
    with pytest.raises(Interrupt):
        segments.run(dying_after(3), p, OBS, np.random.default_rng(9), 6, ck,
                     log=lambda *_: None)
    with open(ck / damaged, "r+b") as f:
        f.truncate(f.seek(0, 2) // 2)
    with pytest.raises(OSError, match=f"^{ck / damaged}: cannot read"):
        segments.snapshot(ck)
    lines = []
    again = segments.run(soft.simulate, p, OBS, np.random.default_rng(9), 6, ck,
                         log=lines.append)
    assert lines[0].startswith(f"segments: damaged checkpoint {ck / damaged}: cannot read "
                               "(") and lines[0].endswith("starting afresh"), lines[0]
    assert not any("resuming" in line for line in lines)
    for name, value in ref["series"].items():
        np.testing.assert_array_equal(again["series"][name], value, err_msg=name)


def test_a_full_disk_while_checkpointing_is_one_clear_error(tmp_path, monkeypatch):
    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(segments.pickle, "dump", full)
    p = params("stochastic", n_steps=12000)
    with pytest.raises(OSError, match=f"^{tmp_path / 'ck' / 'segment_0.pkl'}: cannot write "
                                      r"the checkpoint \(No space left on device\); free "
                                      "space, then rerun: the run resumes"):
        segments.run(soft.simulate, p, OBS, np.random.default_rng(9), 6, tmp_path / "ck",
                     log=lambda *_: None)
    assert [f.name for f in (tmp_path / "ck").iterdir()] == []
