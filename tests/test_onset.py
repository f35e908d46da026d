"""Collapse-onset statistics (granular1d.paper.onset) on data with known answers."""
import math

import numpy as np
import pandas as pd
import pytest

from granular1d.paper.onset import (cut_times, half_crossing, mcnamara_young_N, nmin_table,
                                    onset_summary, onset_table, point_row)


def test_mcnamara_young_formula_gives_the_quoted_599():
    assert round(mcnamara_young_N(0.005), 1) == 599.1
    assert round(mcnamara_young_N(0.025)) == 88  # their "roughly 88 if r = 0.95"


def test_half_crossing_recovers_a_logistic_curve():
    """Fractions drawn from P = 1 / (1 + (N / 400)^-6) with 400 replicas per N (seed 3):
    N_half within its 68 % interval of 400 (2 sigma allowed), bracket around it."""
    rng = np.random.default_rng(3)
    N = np.array([100, 200, 300, 350, 400, 450, 500, 700, 1000])
    p = 1 / (1 + (N / 400.0) ** -6)
    n = np.full(N.size, 400)
    k = rng.binomial(n, p)
    out = half_crossing(N, k, n)
    sd = (math.log(out["N_half_hi"]) - math.log(out["N_half_lo"])) / 2
    assert abs(math.log(out["N_half"] / 400)) < 2 * sd < 0.05
    assert out["bracket_lo"] <= 350 and out["bracket_hi"] >= 450
    assert abs(out["slope"] - 6) < 1.0


def test_perfect_separation_gives_only_a_bracket():
    out = half_crossing([100, 1000], [0, 3], [3, 3])
    assert math.isnan(out["N_half"]) and out["bracket_lo"] == 100 and out["bracket_hi"] == 1000


def test_nmin_table_counts_collapses_before_each_cut():
    reps = {100: [{"collapsed": False, "t": 1e5}] * 4,
            300: [{"collapsed": True, "t": t} for t in (10.0, 5e3)]
            + [{"collapsed": False, "t": 1e5}] * 2,
            500: [{"collapsed": True, "t": t} for t in (20.0, 5e3, 5e4)]
            + [{"collapsed": False, "t": 1e5}],
            900: [{"collapsed": True, "t": 50.0}] * 4}
    points = [({"N": N, "e": 0.005, "collapse_tol": 1e-9, "t_end": 1e5}, r)
              for N, r in reps.items()]
    rows = nmin_table(points, 599)
    assert cut_times(1e5) == [1e3, 1e4, 1e5] and [r["t_cut"] for r in rows] == [1e3, 1e4, 1e5]
    assert [r["n_collapsed"] for r in rows] == ["0 1 1 4", "0 2 2 4", "0 2 3 4"]
    assert rows[-1]["is_t_end"] and not rows[0]["is_t_end"]
    last = rows[-1]
    assert 300 < last["N_half"] < 500 and last["N_half_lo"] < last["N_half"] < last["N_half_hi"]
    assert last["paper_N_min"] == 599
    # 0 1 1 4 at t = 1e3: no N with a mixed fraction on each side of 1/2 -> undefined fit
    # is allowed; its bracket still holds
    assert rows[0]["bracket_hi"] == 900


def onset_point(N, times, n, tol=1e-9):
    """A point with collapses at `times` among `n` replicas (t_end 1e4, 1 s each)."""
    reps = ([{"collapsed": True, "t": t, "wall_s": 1.0} for t in times]
            + [{"collapsed": False, "t": 1e4, "wall_s": 1.0}] * (n - len(times)))
    return {"N": N, "L": 1.0, "e": 0.005, "T0": 1.0, "collapse_tol": tol, "t_end": 1e4}, reps


def test_point_row_counts_collapses_and_their_times_in_haff_units():
    row = point_row(*onset_point(1000, [10.0, 30.0, 50.0], 4), paper_N_min=599)
    assert (row["n_replicas"], row["n_collapsed"], row["fraction"]) == (4, 3, 0.75)
    assert row["fraction_lo"] < 0.75 < row["fraction_hi"]
    assert (row["t_collapse_median"], row["t_collapse_min"], row["t_collapse_max"]) == (
        30.0, 10.0, 50.0)
    C = 4 * 1000 * 0.005 * 0.995 / math.sqrt(math.pi)  # Haff: 4 rho e (1 - e) sqrt(T0 / pi)
    assert row["Ct_collapse_median"] == pytest.approx(30.0 * C, rel=1e-12)
    assert row["above_paper_N_min"] and row["wall_s"] == 4.0
    none = point_row(*onset_point(100, [], 3), paper_N_min=599)
    assert none["fraction"] == 0 and np.isnan(none["t_collapse_median"])
    assert not none["above_paper_N_min"]


def test_onset_table_and_summary_of_a_sweep():
    """N = 100 never collapses, 300 in half the replicas, 1000 in all, at the default
    (largest) tolerance; a smaller tolerance's rows come after and do not count."""
    points = [onset_point(1000, [5.0] * 4, 4), onset_point(100, [], 4),
              onset_point(300, [20.0, 40.0], 4), onset_point(300, [20.0] * 4, 4, tol=1e-13)]
    table = onset_table(points, 599)
    assert list(zip(table.collapse_tol, table.N)) == [(1e-9, 100), (1e-9, 300), (1e-9, 1000),
                                                      (1e-13, 300)]
    nmin = pd.DataFrame(nmin_table(points, 599))
    s = onset_summary(table, nmin, 599)
    assert (s["largest_N_without_collapse"], s["smallest_N_half_collapsed"]) == (100, 300)
    assert s["paper_N_min"] == 599 and s["t_end"] == 1e4
    assert s["bracket_lo"] == 100 and s["bracket_hi"] == 1000
    assert s["mcnamara_young_N"] == pytest.approx(mcnamara_young_N(0.005))
