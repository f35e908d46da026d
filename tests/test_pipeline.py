"""Quick-profile pipeline run in a temporary directory: every artifact, its columns, and
the CI checks of fitted exponents against the expectations stored in the config."""
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import snakemake

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config/config.yaml").read_text())
TABLE1_COLUMNS = ["system", "thermostat", "paper", "paper_err", "ours", "ours_err", "z",
                  "n_replicas", "sim_time", "wall_s"]
TABLE2_COLUMNS = ["system", "rho", "gamma", "paper_alpha", "alpha", "alpha_err", "z",
                  "fit_t_min", "fit_t_max", "n_replicas", "wall_s"]
ARTIFACTS = ["figures/fig1.png", "figures/fig1.pdf", "figures/fig2.png", "figures/fig2.pdf",
             "figures/fig3.png", "figures/fig3.pdf", "figures/local_slope.png",
             "figures/eq17.png", "figures/velocity_dist.png", "figures/wall_particle.png",
             "tables/wall_particle.csv", "tables/table1.csv",
             "tables/table2.csv", "tables/eq17.csv", "tables/velocity_dist.csv"]
# How far a fitted exponent may drift from its expectation, in combined standard errors
# (replica spread of this run and of the recorded reference).
N_SIGMA = 4.0


@pytest.mark.pipeline
def test_lint_is_clean_but_for_conda(workdir):
    """The only lint allowed: no conda env per rule (software comes from environment.lock)."""
    out = snakemake(workdir, "--lint")
    items = [line for line in out.stdout.splitlines() if line.startswith("    * ")]
    assert all("conda environment or container" in line for line in items), out.stdout


@pytest.mark.pipeline
def test_quick_profile_builds_every_artifact(results):
    for name in ARTIFACTS:
        assert (results / name).stat().st_size > 0, name
    assert not list(results.rglob("*.part*"))
    for rule in ("fig1", "fig2", "fig3", "table1", "table2", "eq17", "local_slope"):
        assert (results / "benchmarks" / f"{rule}.tsv").exists()
        assert (results / "logs" / f"{rule}.log").exists()


@pytest.mark.pipeline
def test_table1_columns_and_provenance(results):
    table = pd.read_csv(results / "tables/table1.csv")
    assert list(table.columns[: len(TABLE1_COLUMNS)]) == TABLE1_COLUMNS
    rigid, soft = table[table.system == "rigid"], table[table.system == "soft"]
    assert set(rigid.thermostat) == {"gaussian", "stochastic", "constant", "frequency_a",
                                     "frequency_b"}
    assert set(soft.thermostat) == set(rigid.thermostat) | {"wall_particle_nh"}
    assert table[["ours", "ours_err", "z"]].notna().all().all()
    meta = json.loads((results / "tables/table1.provenance.json").read_text())
    assert meta["fidelity"] == "quick" and meta["package_version"] and meta["runs"]
    assert all("git_commit" in run and "base_seed" in run for run in meta["runs"])


@pytest.mark.pipeline
def test_table2_alphas_match_the_recorded_quick_profile_values(results):
    """Soft alphas (fixed seeds, window gamma t in [3, 10]) against config expect.quick."""
    table = pd.read_csv(results / "tables/table2.csv")
    assert list(table.columns[: len(TABLE2_COLUMNS)]) == TABLE2_COLUMNS
    expect = CONFIG["scenes"]["cooling_soft"]["expect"]["quick"]
    assert set(table.case) == set(expect)
    for row in table.itertuples():
        ref = expect[row.case]
        tolerance = N_SIGMA * np.hypot(row.alpha_err, ref["err"])
        assert abs(row.alpha - ref["alpha"]) <= tolerance, (row.case, row.alpha, ref)


@pytest.mark.pipeline
def test_rigid_cooling_exponent_is_two(results):
    """Rigid alpha (slope of ln T against ln(1 + C t), C t >= 1e3) equals 2 within N_SIGMA
    combined errors: replica standard error and the window systematic measured in the same
    run (the exponent approaches 2 from below); Eq. (17)'s ratio is reported either way."""
    table = pd.read_csv(results / "tables/eq17.csv")
    expect = CONFIG["scenes"]["cooling_rigid"]["expect"]["quick"]
    for row in table.itertuples():
        ref = expect[row.case]
        tolerance = N_SIGMA * np.sqrt(row.alpha_err**2 + row.alpha_sys**2 + ref["err"] ** 2)
        assert abs(row.alpha - ref["alpha"]) <= tolerance, (row.case, row.alpha, row.alpha_err)
        assert np.isfinite(row.ratio_to_eq17) and np.isfinite(row.ratio_to_haff)


@pytest.mark.pipeline
@pytest.mark.parametrize("scene, case, replica", [("cooling_rigid", "N200", 2),
                                                  ("table1_soft", "wall_particle_nh", 1),
                                                  ("cooling_soft", "rho0.83_gamma0.1", 3)])
def test_cli_reproduces_a_pipeline_replica(workdir, results, tmp_path, scene, case, replica):
    """`granular1d run --scene --case --replica` gives the pipeline file's arrays exactly."""
    from granular1d.store import read_run

    out = tmp_path / "cli.h5"
    done = subprocess.run([sys.executable, "-m", "granular1d", "run", str(out), "--scene",
                           scene, "--case", case, "--replica", str(replica), "--fidelity",
                           "quick", "--quiet"], cwd=workdir, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    ours, attrs, params = read_run(out)
    theirs, pipe_attrs, pipe_params = read_run(results / f"runs/{scene}/{case}/seed{replica}.h5")
    assert params == pipe_params and set(ours) == set(theirs)
    for name in theirs:
        assert np.array_equal(ours[name], theirs[name]), name
    for key in ("fidelity", "scene", "case", "replica", "base_seed", "spawn_key", "observables"):
        assert attrs[key] == pipe_attrs[key], key


@pytest.mark.pipeline
def test_simulate_logs_parameters_start_and_summary(results):
    log = (results / "logs/simulate/table1_soft/gaussian/seed0.log").read_text()
    assert re.match(r"\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC\] start soft run scene=table1_soft "
                    r"case=gaussian replica=0 fidelity=quick", log)
    assert '"n_steps": 100000' in log and "work: 1e+05 steps" in log
    assert re.search(r"done in [0-9.e+-]+ s, [0-9.e+-]+ steps/s in the engine loop", log)
