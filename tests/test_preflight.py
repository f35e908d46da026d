"""What can be known before a job fails before any job: through the engine's checks,
snakemake.utils.validate, a real `snakemake -n` and the CLI (issue 10)."""
import copy
import re
import subprocess
import sys

import numpy as np
import pytest
from snakemake.utils import validate

from granular1d.engine import soft
from granular1d.errors import ConfigError
from granular1d.engine.runner import check_params
from test_config import CONFIG, SCHEMA, snakemake_dry_run

SOFT = {"N": 100, "rho": 0.83, "gamma": 0.0, "T0": 1.0, "thermostat": "stochastic",
        "n_steps": 1000}


def refuses_before_any_job(out, pattern):
    assert out.returncode != 0
    assert re.search(pattern, out.stdout), out.stdout[-2000:]
    assert "Job stats" not in out.stdout


# ----------------------------------------------------------------------------- soft density
def test_lattice_overlap_refused_by_schema_and_preflight():
    config = copy.deepcopy(CONFIG)
    config["scenes"]["table1_soft"]["params"]["rho"] = 1.2
    with pytest.raises(Exception, match=r"1.2 is greater than the maximum of 1"):
        validate(config, SCHEMA)
    with pytest.raises(ConfigError, match=r"rho = 1.2: the lattice start .* allowed range"):
        check_params("soft", {**SOFT, "rho": 1.2})


def test_cli_refuses_what_is_known_to_fail(tmp_path):
    for extra, words in ((["rho=1.2", "T0=1"], "rho = 1.2: the lattice start"),
                         (["rho=0.8", "T0=100"], "h = 0.002: too large")):
        done = subprocess.run([sys.executable, "-m", "granular1d", "run", "soft",
                               str(tmp_path / "r.h5"), "--set", "N=10", "gamma=0",
                               "thermostat=reflecting", "n_steps=10", "sample_every=1", *extra],
                              capture_output=True, text=True, timeout=120)
        assert done.returncode == 2 and words in done.stderr, done.stderr
        assert not (tmp_path / "r.h5").exists()


def test_lattice_overlap_refused_by_dry_run(tmp_path):
    config = copy.deepcopy(CONFIG)
    config["scenes"]["table1_soft"]["params"]["rho"] = 1.2
    out = snakemake_dry_run(tmp_path, config)
    refuses_before_any_job(out, r"1\.2 is greater than the maximum of 1")
    assert "['table1_soft']['params']['rho']" in out.stdout


# ----------------------------------------------------------------------------- h against T
def test_turning_gap_solves_the_collision():
    for E in (0.5, 25.0, 2500.0):
        assert float(soft.wca_potential(soft.turning_gap(E))) == pytest.approx(E, rel=1e-12)


@pytest.mark.parametrize("key", ["T0", "T_wall"])
def test_step_too_large_for_temperature_names_a_smaller_h(key):
    params = {**SOFT, "T0": 1.0, key: 100.0}
    with pytest.raises(ConfigError, match=r"h = 0.002: too large .* try h <= ") as err:
        check_params("soft", params)
    h = float(str(err.value).rsplit("h <= ", 1)[1])
    assert 0 < h < 0.002
    check_params("soft", {**params, "h": h})  # the suggested step passes


def test_reflecting_walls_bound_only_by_T0():
    check_params("soft", {**SOFT, "thermostat": "reflecting", "T_wall": 100.0})


@pytest.mark.parametrize("T", [1.0, 30.0, 300.0])
def test_a_run_passing_the_preflight_is_stable(T):
    """The bound is conservative: at h = h_limit(T) and T0 = T_wall = T the run-time check
    (h omega < 1.5 at the closest gap) never fires in 5e4 steps (fixed seed)."""
    params = {**SOFT, "T0": T, "T_wall": T, "h": soft.h_limit(T), "n_steps": 50000}
    check_params("soft", params)
    out = soft.simulate(params, ["temperature"], np.random.default_rng(5))
    assert np.all(np.isfinite(out["series"]["T"]))


def test_step_limit_dry_run(tmp_path):
    config = copy.deepcopy(CONFIG)
    config["scenes"]["table1_soft"]["params"]["T_wall"] = 100.0
    refuses_before_any_job(snakemake_dry_run(tmp_path, config),
                           r"scenes\.table1_soft\.cases\.\w+ \(\w+\): h = 0.002: too large for "
                           r"the WCA core at T = 100")


# ----------------------------------------------------------------------------- N bound
def test_particle_number_bounded_before_any_job(tmp_path):
    """The CLI's memory and work bound (granular1d.engine.cost) also runs at parse time."""
    config = copy.deepcopy(CONFIG)
    config["scenes"]["fig1"]["params"]["N"] = 10**9
    refuses_before_any_job(snakemake_dry_run(tmp_path, config),
                           r"scenes\.fig1\.cases\.\w+ \(\w+\): N = 1000000000: the run needs about")


# ----------------------------------------------------------------------------- fit blocks
def with_fit(scene, fidelity, key, value):
    config = copy.deepcopy(CONFIG)
    fit = config["scenes"][scene]["fit"]
    (fit[fidelity] if fidelity else fit)[key] = value
    return config


@pytest.mark.parametrize("scene,fidelity,key", [
    ("cooling_soft", "quick", "windw_gamma_t"), ("cooling_rigid", None, "late_windw"),
])
def test_fit_typo_refused(tmp_path, scene, fidelity, key):
    config = with_fit(scene, fidelity, key, 1.0)
    with pytest.raises(Exception, match=f"'{key}' was unexpected"):
        validate(config, SCHEMA)
    refuses_before_any_job(snakemake_dry_run(tmp_path, config), f"'{key}' was unexpected")


def test_reversed_fit_window_refused_before_any_job(tmp_path):
    config = with_fit("cooling_soft", "quick", "window_gamma_t", [10.0, 3.0])
    validate(copy.deepcopy(config), SCHEMA)  # the schema cannot see the order
    refuses_before_any_job(snakemake_dry_run(tmp_path, config),
                           r"scenes\.cooling_soft\.fit\.quick .*window_gamma_t = \[10.0, 3.0\]: "
                           r"needs 0 <= start < end")


def test_fit_window_beyond_the_run_refused(tmp_path):
    config = with_fit("cooling_soft", "quick", "window_gamma_t", [3.0, 20.0])
    refuses_before_any_job(snakemake_dry_run(tmp_path, config),
                           r"case rho0\.2_gamma0\.001\): window_gamma_t = \[3.0, 20.0\]: ends "
                           r"after the run \(10\)")
