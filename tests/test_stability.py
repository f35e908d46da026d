"""Stability cases: classification of real runs (granular1d.paper.stability), fixed seeds."""
import math
import re

import pytest
import yaml

from granular1d.engine import soft
from granular1d.paper.stability import cases_from_config, classify, run_stability_case
from test_config import ROOT

CASES = cases_from_config(yaml.safe_load((ROOT / "config/config.yaml").read_text())["stability"])


def test_known_stable_case_stays_stable():
    row = run_stability_case("soft_h_0.002", CASES["soft_h_0.002"])
    assert row["status"] == "stable" and row["as_expected"] and row["order_kept"]
    # elastic leap-frog with located wall reflections: second-order drift, ~5e-6 at h = 0.002
    assert 0 < abs(row["energy_drift"]) < 2e-5


def test_too_large_h_raises_instability_naming_a_smaller_h():
    case = {**CASES["soft_h_0.02_no_preflight"]}
    row = run_stability_case("soft_h_0.02_no_preflight", case)
    assert row["status"] == "InstabilityError" and row["stage"] == "run"
    h = float(re.search(r"try h <= ([0-9.e-]+)", row["message"]).group(1))
    assert h < 0.02
    assert math.isnan(row["energy_drift"])  # no measure from a run that stopped


def test_same_h_refused_before_any_work_with_a_working_step():
    row = run_stability_case("soft_h_0.02", CASES["soft_h_0.02"])
    assert row["status"] == "ConfigError" and row["stage"] == "before any work"
    h = float(re.search(r"try h <= ([0-9.e-]+)", row["message"]).group(1))
    assert h <= soft.h_limit(1.0) < 0.02
    case = {**CASES["soft_h_0.02"], "params": {**CASES["soft_h_0.02"]["params"], "h": h,
                                               "n_steps": 4000, "sample_every": 20}}
    # the suggested step runs (its accuracy is another matter: h ~ 0.012 is "inaccurate")
    assert run_stability_case("soft_h_suggested", case)["outcomes"] == "completed 1/1"


def test_dense_lattice_refused_before_work():
    row = run_stability_case("soft_rho_1.2", CASES["soft_rho_1.2"])
    assert row["status"] == "ConfigError" and row["stage"] == "before any work"
    assert "rho = 1.2" in row["message"] and "allowed range (0, 1]" in row["message"]
    assert row["cpu_s"] < 0.5  # nothing was simulated


def test_rigid_round_off_energy_balance_resolved():
    """e = 1e-7: the energy lost per collision, e (1 - e) du^2 ~ 2e-7, still adds up to the
    measured loss of kinetic energy to better than 1e-9 of the total lost."""
    row = run_stability_case("rigid_e_1e-7", CASES["rigid_e_1e-7"])
    assert row["status"] == "stable" and row["energy_balance"] < 1e-9


def test_classify_flags_garbage():
    q = {"gamma": 0.1, "thermostat": "reflecting"}
    good = {"finite": True, "order_kept": True, "energy_change": -0.5, "energy_balance": 0.0}
    assert classify("soft", q, good) == ("stable", "")
    for bad, word in [({"finite": False}, "non-finite"), ({"order_kept": False}, "order"),
                      ({"energy_change": 0.01}, "energy rose")]:
        status, why = classify("soft", q, {**good, **bad})
        assert status == "garbage" and word in why
    assert classify("rigid", q, {**good, "energy_balance": math.nan})[0] == "garbage"


@pytest.mark.parametrize("name", ["soft_gamma_1e5", "soft_gamma_1e5_no_preflight"])
def test_overdamped_midpoint_reversal_detected(name):
    """gamma = 1e5 at h = 0.002: h gamma D^(1/2) >> 3, the midpoint step would flip relative
    velocities; refused before any work, or stopped at the first such contact."""
    row = run_stability_case(name, CASES[name])
    assert row["status"] == CASES[name]["expect"] and "reverse" in row["message"]


def test_accuracy_rule_on_known_numbers():
    from granular1d.paper.stability import judge_accuracy
    assert judge_accuracy([3e-6, 4e-6, 5e-6, 4e-6])[2]  # 4e-6 +- 0.41e-6: inside 1e-5
    mean, err, ok = judge_accuracy([2e-5, -2e-5, 3e-5, -3e-5])  # mean 0, err 1.47e-5
    assert mean == 0 and math.isclose(err, 1.472e-5, rel_tol=1e-3) and not ok
    assert judge_accuracy([9e-6], tol=1e-5) == (9e-6, 0.0, True)


def test_large_h_runs_but_is_inaccurate():
    """h = 0.012 (below the preflight bound 0.0124) completes, drifts ~50x more than
    h = 0.002 (second order: 36x), above the 1e-5 bound: "inaccurate", not "stable"."""
    row = run_stability_case("soft_h_0.012", CASES["soft_h_0.012"])
    ref = run_stability_case("soft_h_0.002", CASES["soft_h_0.002"])
    assert row["status"] == "inaccurate" and "above 1e-05" in row["message"]
    assert ref["status"] == "stable" and row["replicas"] == ref["replicas"] == 4
    assert row["energy_error_rate"] > 20 * ref["energy_error_rate"] > 0
    assert ref["energy_error_rate"] + 2 * ref["energy_error_err"] < 1e-5


@pytest.mark.parametrize("name", ["soft_stochastic", "soft_wall_particle_nh"])
def test_thermostat_energy_balance_shows_accuracy(name):
    """Elastic, h = 0.002: the energy the boundary hands in accounts for the energy change
    to better than 1e-5 per particle and unit time (the wall particle's neighbour may
    enter x < 0: not an escape)."""
    row = run_stability_case(name, CASES[name])
    assert row["status"] == "stable" and row["outcomes"] == "completed 4/4"
    assert abs(row["energy_error_rate"]) + 2 * row["energy_error_err"] < 1e-5


def test_collapse_onset_at_N_100_is_mixed_between_stable_and_collapsing():
    """e = 0.015 never collapses (8 seeds, t = 1e4), e = 0.02 in some seeds, e = 0.03 in all:
    McNamara & Young's N = ln(2/e) / (2e) crosses 100 at e = 0.0225."""
    rows = {n: run_stability_case(n, CASES[n]) for n in
            ("rigid_N_100_e_0.015", "rigid_N_100_e_0.02", "rigid_N_100_e_0.03")}
    assert rows["rigid_N_100_e_0.015"]["status"] == "stable"
    mixed = rows["rigid_N_100_e_0.02"]
    assert mixed["status"] == "mixed" and "CollapseError" in mixed["outcomes"]
    assert "completed" in mixed["outcomes"]
    assert rows["rigid_N_100_e_0.03"]["outcomes"] == "CollapseError 8/8"


def test_null_removes_a_default():
    case = CASES["soft_adaptive_cooling_T_1e-6"]
    assert "sample_every" not in case["params"] and "n_steps" not in case["params"]
