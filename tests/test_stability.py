"""Stability cases: classification of real runs (granular1d.stability), fixed seeds."""
import math
import re

import pytest
import yaml

from granular1d import soft
from granular1d.stability import cases_from_config, classify, run_stability_case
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
    assert run_stability_case("soft_h_suggested", case)["status"] == "stable"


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
