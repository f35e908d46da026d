"""Quick-profile pipeline run in a temporary directory: every artifact, its columns, and
the CI checks of fitted exponents against the expectations stored in the config."""
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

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


def snakemake(workdir, *args):
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=workdir,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=900)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    work = tmp_path_factory.mktemp("pipeline")
    for name in ("Snakefile", "config", "workflow", "profiles"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, work / name)
    return work


@pytest.fixture(scope="module")
def results(workdir):
    out = snakemake(workdir, "--profile", "profiles/quick")
    assert out.returncode == 0, out.stdout[-4000:]
    return workdir / "results" / "quick"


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
