"""Scale-out: every rule's threads and resources, the SLURM profile's dry run, and the
pipeline run for real through a single-node SLURM cluster (bin/slurm-local): the quick
profile's fig1 (rigid) and fig2 (soft) via profiles/slurm, checked in the scheduler's
records, against a local run with the same seeds, and a job failing at run time failing the run."""
import os
import re
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import copy_workflow, snakemake
from matplotlib.image import imread

from granular1d.pipeline.scenes import grouped_cases

ROOT = Path(__file__).resolve().parents[1]
SLURM_LOCAL = ROOT / "bin/slurm-local"
TARGETS = ["fig1", "fig2"]  # one artifact per engine: few jobs, each engine through SLURM
SCENES = ["fig1", "fig2"]  # the scenes those targets read
QUICK = ["--config", "fidelity=quick"]
# Table columns that record the run, not its result (a job's wall time differs per run).
PROVENANCE_COLUMNS = ["wall_s"]


def dry_run_jobs(workdir, fidelity):
    """(rule, wildcards, resources) of every job a forced dry run with profiles/slurm lists."""
    out = snakemake(workdir, "-n", "--forceall", "--profile", "profiles/slurm",
                    "--config", f"fidelity={fidelity}")
    assert out.returncode == 0, out.stdout[-3000:]
    jobs = []
    for block in re.split(r"\n(?=rule \w+:)", out.stdout)[1:]:
        rule = block.split(":", 1)[0].removeprefix("rule ")
        wildcards = re.search(r"wildcards: (.*)", block)
        resources = re.search(r"resources: (.*)", block)
        res = dict(kv.split("=", 1) for kv in resources.group(1).split(", ")) if resources else {}
        jobs.append((rule, wildcards.group(1) if wildcards else "", res))
    return jobs


def test_every_rule_declares_threads_and_resources():
    """Rules a newcomer adds follow the convention (README, 'Running on a SLURM cluster')."""
    for smk in sorted((ROOT / "workflow/rules").glob("*.smk")):
        for rule in re.split(r"\n(?=rule )", smk.read_text())[1:]:
            name = rule.split(":", 1)[0]
            assert "\n    threads:" in rule and "\n    resources:" in rule, f"{smk.name}: {name}"


@pytest.mark.pipeline
def test_slurm_profile_dry_run_gives_every_job_a_runtime_and_memory(tmp_path):
    copy_workflow(tmp_path)
    runtime = {}
    for fidelity in ("quick", "paper"):
        jobs = dry_run_jobs(tmp_path, fidelity)
        assert {rule for rule, _, _ in jobs} >= {"simulate", "compile_engine", *TARGETS}
        for rule, wildcards, res in jobs:
            if rule == "all":
                continue
            assert int(res["runtime"]) >= 1 and int(res["mem_mb"]) >= 500, (rule, res)
            if rule.startswith("simulate") and ", seed=" in wildcards:  # a job per replica
                runtime[fidelity, wildcards.rsplit(", seed=", 1)[0]] = int(res["runtime"])
    # Derived from the run's length: the paper's 10x longer cooling runs ask for more time.
    longest = "scene=cooling_soft, case=rho0.2_gamma0.001"
    assert runtime["paper", longest] > runtime["quick", longest]


# --- the real cluster -----------------------------------------------------------------


def squeue_records(env):
    """{comment: state} of every job the cluster has seen (finished ones for MinJobAge),
    the latest job of each comment; the plugin puts rule and wildcards in the comment."""
    out = subprocess.run(["squeue", "--states=all", "-h", "-o", "%i|%k|%T"], env=env,
                         capture_output=True, text=True, check=True)
    jobs = sorted((int(i), comment, state) for i, comment, state in
                  (line.split("|") for line in out.stdout.split()))
    return {comment: state for _, comment, state in jobs}


def datasets(h5):
    """{path: array} of every dataset in an open HDF5 file."""
    found = {}
    h5.visititems(lambda name, obj: found.update({name: obj[()]})
                  if isinstance(obj, h5py.Dataset) else None)
    return found


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A started bin/slurm-local cluster (its own dir, ports and munge), stopped at the end."""
    d = tmp_path_factory.mktemp("slurm")
    out = subprocess.run([sys.executable, SLURM_LOCAL, "start", "--dir", d],
                         capture_output=True, text=True, timeout=900)
    if out.returncode == 3:
        pytest.skip(f"no SLURM cluster on this machine: {out.stderr.strip()}")
    assert out.returncode == 0, out.stdout + out.stderr
    yield {**os.environ, "SLURM_CONF": str(d / "slurm.conf"),
           "PATH": f"{d / 'bin'}{os.pathsep}{os.environ['PATH']}"}
    subprocess.run([sys.executable, SLURM_LOCAL, "stop", "--dir", d], timeout=120)


@pytest.fixture(scope="module")
def runs(results, cluster, tmp_path_factory):
    """fig1 and fig2 of the quick profile through SLURM, and the local quick-profile run
    of every artifact (conftest.results, shared with tests/test_pipeline.py): same seeds."""
    slurm = copy_workflow(tmp_path_factory.mktemp("via_slurm"))
    out = snakemake(slurm, *TARGETS, "--profile", "profiles/slurm", *QUICK, env=cluster)
    assert out.returncode == 0, out.stdout[-4000:]
    return results, slurm


@pytest.mark.slurm
def test_every_job_went_through_slurm(runs, cluster):
    local, slurm = runs
    expected = {"rule_compile_engine_wildcards_rigid", "rule_compile_engine_wildcards_soft",
                *(f"rule_{t}" for t in TARGETS)}
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    for scene in SCENES:  # every job the local run made for these targets
        grouped = grouped_cases(config, scene)  # one job per case (rule simulate_{scene})
        for f in (local / "runs" / scene).glob("*/seed*.h5"):
            case = f.parent.name
            expected.add(f"rule_simulate_{scene}_wildcards_{scene}_{case}" if case in grouped
                         else f"rule_simulate_wildcards_{scene}_{case}_"
                              f"{f.stem.removeprefix('seed')}")
    assert squeue_records(cluster) == dict.fromkeys(expected, "COMPLETED")
    # The plugin's own log of each job, kept by the profile (slurm-keep-successful-logs).
    assert len(list((slurm / ".snakemake/slurm_logs").rglob("*.log"))) == len(expected)


@pytest.mark.slurm
def test_slurm_outputs_equal_the_local_ones(runs):
    local, slurm = runs
    slurm = slurm / "results/quick"
    files = sorted(f.relative_to(slurm) for f in (slurm / "runs").rglob("*.h5"))
    assert files == sorted(f.relative_to(local) for scene in SCENES
                           for f in (local / "runs" / scene).rglob("*.h5"))
    for name in files:
        with h5py.File(local / name) as a, h5py.File(slurm / name) as b:
            ours, theirs = datasets(a), datasets(b)
            assert ours and set(ours) == set(theirs), name
            for key in ours:
                assert np.array_equal(ours[key], theirs[key]), (name, key)
            params = sorted(k for k in a.attrs if k.startswith("param_"))
            assert params and all(np.array_equal(a.attrs[k], b.attrs[k]) for k in params)
    for target in TARGETS:
        ours, theirs = (pd.read_csv(d / f"tables/{target}.csv") for d in (local, slurm))
        ours, theirs = (t.drop(columns=[c for c in PROVENANCE_COLUMNS if c in t])
                        for t in (ours, theirs))
        pd.testing.assert_frame_equal(ours, theirs, check_exact=True)
        assert np.array_equal(imread(local / f"figures/{target}.png"),
                              imread(slurm / f"figures/{target}.png"))


@pytest.mark.slurm
def test_a_job_failing_at_run_time_fails_the_run_naming_it(runs, cluster):
    """e = 1/2 passes every check before the run (the allowed range is [0, 1/2]) but the
    gas collapses within a few collisions: the engine stops, SLURM records FAILED."""
    _, slurm = runs
    config_file = slurm / "config/config.yaml"
    config = yaml.safe_load(config_file.read_text())
    config["scenes"]["fig1"]["cases"]["gaussian"]["e"] = 0.5
    config_file.write_text(yaml.safe_dump(config, sort_keys=False))
    out = snakemake(slurm, "fig1", "--profile", "profiles/slurm", *QUICK, env=cluster)
    assert out.returncode != 0, out.stdout[-3000:]
    assert re.search(r"Error in rule simulate:.*?output: results/quick/runs/fig1/gaussian/seed0.h5",
                     out.stdout, re.S), out.stdout[-3000:]
    assert "SLURM status is: 'FAILED'" in out.stdout
    assert squeue_records(cluster)["rule_simulate_wildcards_fig1_gaussian_0"] == "FAILED"
    results = slurm / "results/quick"
    assert not (results / "runs/fig1/gaussian/seed0.h5").exists()  # no partial output
    assert "inelastic collapse" in (results / "logs/simulate/fig1/gaussian/seed0.log").read_text()
