"""Checkpointed segments of the rigid engine: a run in n segments equals one long run bit
for bit, and a run killed after its first checkpoint and rerun equals one never killed."""

import numpy as np
import pytest
from conftest import assert_same_run, kill_and_resume

from granular1d.engine import rigid, segments

OBS = ["temperature", "com", "profiles", "final_state", "wall_energy"]


@pytest.mark.parametrize("extra", [{"thermostat": "stochastic", "e": 0.001},
                                   {"thermostat": "frequency", "period": 0.0243, "e": 0.0}],
                         ids=["stochastic", "frequency"])
def test_segmented_rigid_run_equals_one_long_run(extra, tmp_path):
    p = {"N": 50, "t_end": 200.0, "sample_dt": 0.5, **extra}
    one = rigid.simulate(p, OBS, np.random.default_rng(3))
    seg = segments.run(rigid.simulate, p, OBS, np.random.default_rng(3), 8, tmp_path / "ck",
                       log=lambda *_: None)
    s1, s8 = one["series"], seg["series"]
    for name in ("t", "T", "com", "wall_energy"):  # the grid k sample_dt runs on
        np.testing.assert_array_equal(s8[name], s1[name], err_msg=name)
    np.testing.assert_array_equal(s8["segment_profile_counts"].sum(axis=0),
                                  s1["profile_counts"])
    for name in ("x_final", "v_final"):  # the last segment's end is the run's
        np.testing.assert_array_equal(s8[name], s1[name], err_msg=name)
        assert f"segment_{name}" not in s8
    for name, value in one["counts"].items():
        assert seg["counts"][name] == value, name
    for name in ("dissipated_energy", "wall_energy_total", "T_final", "U0"):
        assert seg["attrs"][name] == one["attrs"][name], name  # cumulative in the state
    assert one["counts"]["collisions"] > 100_000 and one["counts"]["wall_hits_left"] > 100
    np.testing.assert_allclose(s8["segment_t_end"], np.arange(1, 9) * 25.0, rtol=1e-15)
    assert seg["params"]["t_end"] == 200.0 and seg["attrs"]["segments"] == 8
    assert seg["attrs"]["sim_time"] == pytest.approx(one["attrs"]["sim_time"], rel=1e-12)


RUN = """
import sys
from granular1d.engine.runner import run_case
p = dict(N=100, e=0.001, thermostat="stochastic", t_end=4000.0, sample_dt=1.0)
run_case(engine="rigid", run_params=p, observables={obs!r}, base_seed=1998, scene_name="test",
         case="kill", replica=0, out=sys.argv[1], segments=40)
"""


def test_killed_rigid_run_resumes_bit_identical(tmp_path):
    """SIGKILL a subprocess run (40 segments of ~5e5 collisions) once its first checkpoint
    is on disk, rerun it, and compare every array with a run never killed."""
    never, killed, stdout = kill_and_resume(RUN.format(obs=OBS), tmp_path)
    assert "segment 40/40 (100%)" in stdout
    (s_ref, a_ref), _ = assert_same_run(never, killed)
    assert s_ref["T"].size == 4001
    assert a_ref["count_collisions"] > 10**6
