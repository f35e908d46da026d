"""Quick-profile pipeline run in a temporary directory: the artifacts and their columns."""
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
TABLE1_COLUMNS = ["system", "thermostat", "paper", "paper_err", "ours", "ours_err", "z",
                  "n_replicas", "sim_time", "wall_s"]


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    work = tmp_path_factory.mktemp("pipeline")
    for name in ("Snakefile", "config", "workflow", "profiles"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, work / name)
    return work


def snakemake(workdir, *targets):
    return subprocess.run(
        [sys.executable, "-m", "snakemake", "--profile", "profiles/quick", *targets],
        cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600,
    )


@pytest.mark.pipeline
def test_lint_is_clean_but_for_conda(workdir):
    """The only lint allowed: no conda env per rule (software comes from environment.lock)."""
    out = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], cwd=workdir,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         timeout=120)
    items = [line for line in out.stdout.splitlines() if line.startswith("    * ")]
    assert all("conda environment or container" in line for line in items), out.stdout


@pytest.mark.pipeline
def test_quick_profile_builds_fig1_fig2_and_table1(workdir):
    out = snakemake(workdir, "fig1", "fig2", "table1")
    assert out.returncode == 0, out.stdout[-3000:]
    for name in ("figures/fig1.png", "figures/fig1.pdf", "figures/fig2.png", "tables/table1.csv",
                 "tables/table1.provenance.json"):
        assert (workdir / "results" / name).stat().st_size > 0
    table = pd.read_csv(workdir / "results/tables/table1.csv")
    assert list(table.columns[: len(TABLE1_COLUMNS)]) == TABLE1_COLUMNS
    rigid = table[table.system == "rigid"]
    soft = table[table.system == "soft"]
    assert set(rigid.thermostat) == {"gaussian", "stochastic", "constant", "frequency_a",
                                     "frequency_b"}
    assert set(soft.thermostat) == set(rigid.thermostat) | {"wall_particle_nh"}
    assert table[["ours", "ours_err", "z"]].notna().all().all()
    meta = json.loads((workdir / "results/tables/table1.provenance.json").read_text())
    assert meta["fidelity"] == "quick" and meta["package_version"] and meta["runs"]
    # Every job left a log and a benchmark.
    assert (workdir / "results/benchmarks/table1.tsv").exists()
    assert not list((workdir / "results").rglob("*.part*"))
