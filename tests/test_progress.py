"""Log lines of a run: parameters and start time, progress at a modest rate, a summary."""
import io
import re

import numpy as np

from granular1d.engine import cost, progress, rigid


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def test_progress_lines_at_most_every_10_s_or_10_percent():
    clock, stream = Clock(), io.StringIO()
    bar = progress.Progress(1000, "steps", stream, every_s=10.0, every_frac=0.1, clock=clock)
    lines = []
    for done in range(10, 1001, 10):  # 1 % of the work per second
        clock.t += 1.0
        lines.append(bar.update(done))
    printed = [line for line in lines if line]
    assert len(printed) == 10  # every 10 s = every 10 %, not every update
    assert stream.getvalue().count("\n") == 10
    assert re.search(r" 10\.0 % done, 100 / 1000 steps, 10 steps/s, ETA 90 s$", printed[0])
    assert printed[-1].split("] ")[1].startswith("100.0 % done")
    clock.t += 100.0
    assert bar.update(1000) is None  # nothing new to say


def test_start_and_summary_lines_of_a_run():
    p = rigid.check_rigid({"N": 20, "t_end": 5.0, "sample_dt": 0.5})
    stream = io.StringIO()
    started = progress.start("rigid", p, ["temperature"], stream, scene="s", replica=1)
    result = rigid.simulate(p, ["temperature"], np.random.default_rng(0))
    progress.summary(result, started, stream)
    text = stream.getvalue()
    assert re.match(r"\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC\] start rigid run scene=s replica=1",
                    text)
    assert '"N": 20' in text and "work: 1.13e+03 collisions" in text
    assert re.search(r"done in [0-9.e+-]+ s, [0-9.e+-]+ collisions/s in the engine loop", text)
    assert f'"collisions": {result["counts"]["collisions"]}' in text


def test_rigid_collision_estimate_is_the_ideal_gas_rate():
    """N^2 sqrt(T / pi) t / L collisions for an elastic gas at T = 1 (stochastic wall at
    T_wall = 1 keeps it there): within 5 % for one 2e5-collision run."""
    p = rigid.check_rigid({"N": 100, "t_end": 40.0, "sample_dt": 1.0})
    got = rigid.simulate(p, [], np.random.default_rng(3))["counts"]["collisions"]
    amount, _, _ = cost.work_estimate("rigid", p)
    assert abs(got / amount - 1) < 0.05


def test_rigid_cooling_collision_estimate_follows_haff():
    """Between reflecting walls (e = 0.005, N = 100, t = 1e3): ln(1 + C t) / C in place of t
    (Haff's law) gives the collisions within 15 % for one 4e4-collision run (measured 8 %)."""
    p = rigid.check_rigid({"N": 100, "t_end": 1000.0, "sample_dt": 1.0, "e": 0.005,
                           "thermostat": "reflecting"})
    got = rigid.simulate(p, [], np.random.default_rng(3))["counts"]["collisions"]
    amount, _, _ = cost.work_estimate("rigid", p)
    assert abs(got / amount - 1) < 0.15
