import os
import shutil
import signal
import subprocess
import sys
import time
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


def kill_and_resume(script, tmp_path):
    """Run `script` (python -c, the output path as argv[1]) once to the end and once killed
    with SIGKILL as soon as its first checkpoint is on disk, then rerun the killed one.
    Returns (path of the run never killed, path of the resumed run, the rerun's stdout);
    asserts that no run file exists after the kill and that the rerun succeeded."""
    from granular1d.engine import segments

    def start(out):
        return subprocess.Popen([sys.executable, "-c", script, str(out)],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    never, killed = tmp_path / "never.h5", tmp_path / "killed.h5"
    ref = start(never)
    ck = segments.checkpoint_dir(killed)
    proc = start(killed)
    deadline = time.monotonic() + 300
    while not (ck / "progress.pkl").exists():
        assert proc.poll() is None, proc.stdout.read()
        assert time.monotonic() < deadline
        time.sleep(0.002)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not killed.exists()  # no run file until the run is complete
    assert ref.wait(timeout=600) == 0, ref.stdout.read()
    resumed = subprocess.run([sys.executable, "-c", script, str(killed)],
                             capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stdout + resumed.stderr
    assert "segments: resuming after segment" in resumed.stdout
    assert not ck.exists()  # checkpoints removed once the run file is written
    return never, killed, resumed.stdout


def assert_same_run(a, b):
    """Every series and count of two run files equal, bit for bit; returns both reads."""
    from granular1d.engine.store import read_run

    s_a, attrs_a, _ = read_run(a)
    s_b, attrs_b, _ = read_run(b)
    assert set(s_b) == set(s_a)
    for name, value in s_a.items():
        np.testing.assert_array_equal(s_b[name], value, err_msg=name)
    for key, value in attrs_a.items():
        if key.startswith("count_"):
            assert attrs_b[key] == value, key
    return (s_a, attrs_a), (s_b, attrs_b)
