"""Quick-profile pipeline run in a temporary directory: every artifact, its columns, and
the CI checks of fitted exponents against the expectations stored in the config."""
import json
import os
import re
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
REGISTRY = yaml.safe_load((ROOT / "workflow/artifacts.yaml").read_text())
ARTIFACTS = [path for artifact in REGISTRY.values() for path in artifact["outputs"]]
# A guard against a hung run, not a speed check (benchmarks do that): the quick profile takes
# under 3 minutes on an idle 2-core machine and over 15 on this shared one at peak load.
PIPELINE_TIMEOUT_S = 3600
# How far a fitted exponent may drift from its expectation, in combined standard errors
# (replica spread of this run and of the recorded reference).
N_SIGMA = 4.0
# Table I values against physical laws: how many replica standard errors they may be off.
K_SIGMA = 4.0


def snakemake(workdir, *args):
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=workdir,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=PIPELINE_TIMEOUT_S)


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


def test_readme_lists_the_artifact_registry():
    lines = [f"- `{name}`: {a['shows']} ({', '.join(f'`{o}`' for o in a['outputs'])})"
             for name, a in REGISTRY.items()]
    readme = (ROOT / "README.md").read_text()
    block = readme.split("<!-- artifacts:", 1)[1].split("-->", 1)[1]
    block = block.split("<!-- end artifacts -->", 1)[0]
    assert block.strip().splitlines() == lines, "README artifacts list: paste\n" + "\n".join(lines)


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
    for rule in REGISTRY:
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
def test_table1_values_follow_the_physics(results):
    """Against laws, within K_SIGMA of our replica standard error: the rigid stochastic and
    frequency walls and the soft stochastic wall and wall particle hold T_wall = 1; the
    constant wall gives every rigid speed exactly sqrt(T_wall); the elastic rigid Gaussian
    wall cools the gas (no steady state); the soft Gaussian and constant walls and the
    every-step frequency thermostat hold it below T_wall. (The quick soft runs, 1e5 steps,
    are too short to compare those with the paper's values: tests/test_soft.py does it at
    the paper's length.)"""
    table = pd.read_csv(results / "tables/table1.csv").set_index(["system", "thermostat"])
    for key in [("rigid", "stochastic"), ("rigid", "frequency_a"), ("rigid", "frequency_b"),
                ("soft", "stochastic"), ("soft", "wall_particle_nh")]:
        row = table.loc[key]
        assert abs(row.ours - 1.0) < K_SIGMA * row.ours_err, (key, row.ours, row.ours_err)
    assert table.loc[("rigid", "constant")].unit_speed_fraction == 1.0
    for key in [("rigid", "gaussian"), ("soft", "gaussian"), ("soft", "constant"),
                ("soft", "frequency_b")]:
        row = table.loc[key]
        assert row.ours + K_SIGMA * row.ours_err < 1.0, (key, row.ours, row.ours_err)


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
def dry_run_after(workdir, tmp_path, edits):
    """{(rule, scene or engine)} that a dry run would run after `edits` ({module: (old, new)}
    text replacements, old None = append new) to a copy of the package, in a copy of the
    pipeline's finished working directory (mtimes and Snakemake's metadata kept)."""
    work = tmp_path / "work"
    shutil.copytree(workdir, work, symlinks=True)
    src = work / "src"
    shutil.copytree(ROOT / "src", src, ignore=shutil.ignore_patterns("__pycache__"))
    for module, (old, new) in edits.items():
        path = src / "granular1d" / f"{module}.py"
        text = path.read_text()
        assert old is None or old in text, (module, old)
        path.write_text(text + new if old is None else text.replace(old, new, 1))
    env = {**os.environ, "PYTHONPATH": str(src)}
    out = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--profile", "profiles/quick"],
                         cwd=work, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stdout[-3000:]
    jobs = set()
    for block in re.split(r"^(?:local)?rule ", out.stdout, flags=re.M)[1:]:
        which = re.search(r"wildcards: (?:scene|engine)=([\w.]+)", block)
        jobs.add((block.split(":", 1)[0], which.group(1) if which else None))
    return jobs - {("all", None)}


SOFT_SCENES = {name for name, s in CONFIG["scenes"].items() if s["engine"] == "soft"}


@pytest.mark.pipeline
def test_docstring_and_comment_edits_rerun_nothing(results, workdir, tmp_path):
    edits = {"soft": ('"""', '"""Edited docstring. '), "rigid": (None, "# a comment\n"),
             "fit": ('"""', '"""Edited. '), "walls": ("import math\n", "import math  # why\n")}
    assert dry_run_after(workdir, tmp_path, edits) == set()


@pytest.mark.pipeline
def test_soft_physics_edit_reruns_soft_simulations_only(results, workdir, tmp_path):
    jobs = dry_run_after(workdir, tmp_path, {"soft": (None, "_EDITED = 1.0\n")})
    simulated = {scene for rule, scene in jobs if rule == "simulate"}
    assert simulated == SOFT_SCENES, jobs
    assert ("compile_engine", "soft") in jobs and ("compile_engine", "rigid") not in jobs
    rules = {rule for rule, _ in jobs}
    assert {"table1", "table2", "fig2"} <= rules
    assert not {"fig1", "eq17"} & rules, jobs  # rigid runs only


@pytest.mark.pipeline
def test_fit_edit_reruns_exactly_the_steps_that_fit(results, workdir, tmp_path):
    rules = {rule for rule, _ in dry_run_after(workdir, tmp_path, {"fit": (None, "_EDITED = 1\n")})}
    assert {"table2", "eq17", "local_slope", "fig3"} <= rules
    assert not {"simulate", "compile_engine", "table1", "fig1", "fig2"} & rules, rules
