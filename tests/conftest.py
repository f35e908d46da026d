import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


def copy_workflow(work):
    """The workflow's files in a fresh directory, for a run that leaves the checkout alone."""
    for name in ("Snakefile", "config", "workflow", "profiles"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, work / name)
    return work


def snakemake(workdir, *args, env=None):
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=workdir, env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=3600)  # a hang guard on a loaded shared machine; CI takes minutes


@pytest.fixture(scope="session")
def workdir(tmp_path_factory):
    return copy_workflow(tmp_path_factory.mktemp("pipeline"))


@pytest.fixture(scope="session")
def results(workdir):
    """One quick-profile run of every artifact, shared by the tests that read its outputs
    (tests/test_pipeline.py; tests/test_slurm.py compares the SLURM run with it)."""
    out = snakemake(workdir, "--profile", "profiles/quick")
    assert out.returncode == 0, out.stdout[-4000:]
    return workdir / "results" / "quick"
