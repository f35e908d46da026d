"""The pipeline's resource model (granular1d.pipeline.job_resources): time limits, memory and
priorities of simulate jobs, against values worked out by hand from its formulas."""
import pytest

from granular1d.pipeline import job_resources as jr

# soft, fixed h: work = n_steps x N = 1.234e11 particle-steps
LONG_SOFT = {"N": 1234, "n_steps": 100_000_000, "sample_every": 100}
# rigid elastic gas at T = 1: N^2 sqrt(T / pi) t_end / L = 1e10 / sqrt(pi) = 5.642e9 collisions
LONG_RIGID = {"N": 100, "L": 1.0, "e": 0.0, "T0": 1.0, "T_wall": 1.0, "t_end": 1e6,
              "thermostat": "stochastic"}


def test_time_limit_is_overhead_plus_safety_times_the_slowest_cost():
    # 120 s + 3 x 1.234e11 x 60 ns = 22332 s = 372.2 min, rounded up
    assert jr.runtime_minutes("soft", LONG_SOFT) == 373
    # two replicas in one job: 120 s + 2 x 22212 s = 44544 s = 742.4 min
    assert jr.runtime_minutes("soft", LONG_SOFT, replicas=2) == 743
    # 120 s + 3 x 5.642e9 x 2 us = 33971 s = 566.2 min, rounded up
    assert jr.runtime_minutes("rigid", LONG_RIGID) == 567


def test_short_jobs_get_the_floor():
    tiny = {"N": 100, "n_steps": 1000, "sample_every": 100}
    assert jr.runtime_minutes("soft", tiny) == jr.MIN_RUNTIME == 10


def test_priority_is_the_estimated_cpu_seconds():
    assert jr.priority("soft", LONG_SOFT) == pytest.approx(1.234e11 * 10e-9)  # 1234 s
    assert jr.priority("rigid", LONG_RIGID) == pytest.approx(5.641896e9 * 110e-9, rel=1e-6)
    assert jr.priority("soft", LONG_SOFT, replicas=4) == pytest.approx(4 * 1234.0)
    shorter = {**LONG_SOFT, "n_steps": 1_000_000}
    assert jr.priority("soft", shorter) < jr.priority("soft", LONG_SOFT)


def test_memory_is_the_process_plus_four_copies_of_the_arrays():
    # 128 B x 1000 particles + 48 B x 10001 samples = 608048 B; x 4 = 2.43 MB -> 3
    params = {"N": 1000, "n_steps": 1_000_000, "sample_every": 100}
    assert jr.mem_mb("soft", params) == 1003


def test_an_unknown_engine_is_named():
    with pytest.raises(ValueError, match="engine: unknown 'hard'; allowed: soft, rigid"):
        jr.runtime_minutes("hard", LONG_SOFT)
