"""Fig. 4's statistics and verdict rules (granular1d.paper.clump) on series whose answers are
known: a sine's period, a gas all in the right-most tenth, a uniform one."""
import numpy as np
import pytest

from granular1d.paper import clump

BINS = 50  # profile bins (a multiple of 10, as the pipeline checks)


def run(rng, com, counts, T=1.0, N=100, t_end=100.0, collisions=5000):
    t = np.linspace(0.0, t_end, com.size)
    series = {"t": t, "com": com, "T": np.full(t.size, T),
              "profile_x": (np.arange(BINS) + 0.5) / BINS - 0.5,
              "profile_counts": counts.astype(float)}
    params = {"t_eq": t_end / 2, "t_end": t_end, "N": N, "e": 0.005, "thermostat": "stochastic",
              "init": "random", "collapse": "stop"}
    return series, {"count_collisions": collisions, "wall_s": 1.0}, params


def uniform_counts(rng):
    return rng.multinomial(100_000, np.full(BINS, 1.0 / BINS))


def clumped_counts():
    counts = np.zeros(BINS)
    counts[-BINS // 10:] = 1000.0  # every particle in the right-most tenth (X/L > 0.4)
    return counts


def test_crossing_period_of_a_sine():
    t = np.linspace(0.0, 100.0, 100_001)
    assert clump.crossing_period(t, np.sin(2 * np.pi * t / 4.0)) == pytest.approx(4.0, rel=1e-3)
    assert np.isnan(clump.crossing_period(t, t * 0 + 1.0))


def test_replica_values_of_a_clump_and_its_collision_time():
    com = np.full(1001, 0.45)
    v = clump.replica_values(*run(None, com, clumped_counts()))
    assert v["frac_right"] == 1.0 and v["tenth9"] == 1.0 and v["com_mean"] == pytest.approx(0.45)
    assert abs(v["drift"]) < 1e-15 and v["com_rms"] < 1e-15
    assert v["t_coll"] == pytest.approx(100 * 100.0 / (2 * 5000))


def test_uniform_rule_passes_a_uniform_gas_and_fails_a_clump():
    rng = np.random.default_rng(4)
    reps = [run(rng, rng.normal(0, 0.01, 1001), uniform_counts(rng)) for _ in range(4)]
    s = clump.replica_summary(reps)
    assert clump.is_uniform(s, 100, 4)[0]
    s_clump = clump.replica_summary([run(rng, np.full(1001, 0.45), clumped_counts())] * 4)
    uniform, deviation = clump.is_uniform(s_clump, 100, 4)
    assert not uniform and deviation == pytest.approx(0.9)


def test_fig4_table_verdicts_and_oscillation_ratio():
    rng = np.random.default_rng(5)
    t = np.linspace(0.0, 100.0, 1001)
    quiet = [run(rng, 0.01 * np.sin(2 * np.pi * t / 4) + rng.normal(0, 1e-4, t.size),
                 uniform_counts(rng)) for _ in range(3)]
    loud = [run(rng, 0.03 * np.sin(2 * np.pi * t / 4) + rng.normal(0, 1e-4, t.size),
                uniform_counts(rng)) for _ in range(3)]
    runs = {"A": quiet, "B": [run(rng, np.full(1001, 0.45), clumped_counts())] * 3,
            "C": quiet, "V": loud}
    paper = {case: {"clump": case == "B", "reads": "test"} for case in runs}
    paper["variant_period_collision_times"] = 16
    table, _ = clump.fig4_table(runs, {"a": "A", "b": "B", "c": "C", "variant": "V"}, paper)
    table = table.set_index("panel")
    assert list(table.verdict) == ["no clump", "clump", "no clump", "no clump"]
    assert table.agrees.all() and table.loc["c", "uniform"] and not table.loc["b", "uniform"]
    v = table.loc["variant"]
    assert v.osc_ratio_to_c == pytest.approx(3.0, rel=0.01) and v.larger_oscillation == "yes"
    assert v.period == pytest.approx(4.0, rel=0.05)  # 25 crossings in the window, +- 1
    assert np.isnan(table.loc["a", "period"])


def test_steady_rule_flags_a_drifting_centre_of_mass():
    rng = np.random.default_rng(6)
    t = np.linspace(0.0, 100.0, 1001)
    noisy = [run(rng, rng.normal(0, 0.01, t.size), uniform_counts(rng)) for _ in range(4)]
    drifting = [run(rng, 0.002 * t + rng.normal(0, 0.01, t.size), uniform_counts(rng))
                for _ in range(4)]
    paper = {"clump": False, "reads": "test"}
    steady = clump.panel_row("a", "A", clump.replica_summary(noisy), noisy, {"A": paper})
    moving = clump.panel_row("a", "A", clump.replica_summary(drifting), drifting, {"A": paper})
    assert steady["steady"] and not moving["steady"]


def test_period_in_each_unit_of_collision_time():
    """A sine of period 4 with 5000 collisions and 40 left-wall hits over t = 100 (N = 100,
    T = 0.01): t_coll = 1, t_sys = 0.02, t_free = 0.1, t_wall = 2.5, so the period is 4, 200,
    40 and 1.6 of them; the nearest to 16 (in ln) is the mean free time's 40. (The crossing
    period counts 25 or 26 crossings in the window: 4 within 4 %.)"""
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 100.0, 10_001)
    reps = []
    for _ in range(3):
        series, attrs, params = run(rng, 0.01 * np.sin(2 * np.pi * t / 4.0), uniform_counts(rng),
                                    T=0.01)
        reps.append((series, {**attrs, "count_wall_hits_left": 40}, params))
    runs = {"A": reps, "B": reps, "C": reps, "V": reps}
    paper = {"A": {"clump": False, "reads": ""}, "variant_period_collision_times": 16}
    table, _ = clump.fig4_table(runs, {"a": "A", "b": "B", "c": "C", "variant": "V"},
                                {**paper, "B": paper["A"], "C": paper["A"], "V": paper["A"]})
    v = table.set_index("panel").loc["variant"]
    assert v.period == pytest.approx(4.0, rel=0.05)
    assert v.period_in_collision_times == pytest.approx(4.0, rel=0.05)
    assert v.period_system_collision_times == pytest.approx(200.0, rel=0.05)
    assert v.period_mean_free_times == pytest.approx(40.0, rel=0.05)
    assert v.period_wall_times == pytest.approx(1.6, rel=0.05)
    assert v.unit_nearest_paper == "period_mean_free_times" and v.T_steady


def test_a_panel_without_a_claim_has_no_verdict_to_agree_with():
    rng = np.random.default_rng(8)
    reps = [run(rng, rng.normal(0, 0.01, 1001), uniform_counts(rng)) for _ in range(3)]
    row = clump.panel_row("variant_e0.005", "X", clump.replica_summary(reps), reps, {})
    assert row["paper_verdict"] == "" and np.isnan(row["agrees"]) and row["paper_reads"] == ""
    assert np.isfinite(row["period_in_collision_times"])
