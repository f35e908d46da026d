"""Bad input gets one clear error naming the key and the allowed range, before any job."""
import copy
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from snakemake.utils import validate

from granular1d.errors import ConfigError
from granular1d.engine.params import check_rigid
from granular1d.pipeline.scenes import grouped_cases

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = str(ROOT / "workflow/schemas/config.schema.yaml")
CONFIG = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def with_param(key, value, where="params"):
    config = copy.deepcopy(CONFIG)
    config["scenes"]["fig1"][where][key] = value
    return config


def test_shipped_config_is_valid():
    validate(copy.deepcopy(CONFIG), SCHEMA)


@pytest.mark.parametrize("key,value,words", [
    ("N", 1, ["N", "minimum", "2"]),
    ("e", 0.6, ["e", "maximum", "0.5"]),
    ("e", -0.1, ["e", "minimum", "0"]),
    ("T_wall", 0.0, ["T_wall", "exclusiveMinimum"]),
    ("thermostat", "maxwell_demon", ["thermostat", "gaussian", "stochastic"]),
    ("typo_key", 1, ["typo_key", "Additional properties"]),
])
def test_schema_rejects_bad_params(key, value, words):
    with pytest.raises(Exception) as err:
        validate(with_param(key, value), SCHEMA)
    for word in words:
        assert word in str(err.value)


@pytest.mark.parametrize("key,value", [("t_end", -1.0), ("sample_dt", -0.5), ("t_eq", -1.0)])
def test_schema_rejects_negative_times(key, value):
    config = copy.deepcopy(CONFIG)
    config["scenes"]["fig1"]["lengths"]["quick"][key] = value
    with pytest.raises(Exception, match=key):
        validate(config, SCHEMA)


def test_schema_rejects_physics_in_a_fidelity_block():
    config = copy.deepcopy(CONFIG)
    config["scenes"]["fig1"]["lengths"]["quick"]["e"] = 0.1
    with pytest.raises(Exception, match="Additional properties"):
        validate(config, SCHEMA)


BASE = {"N": 100, "t_end": 10.0, "sample_dt": 0.1}


@pytest.mark.parametrize("override,pattern", [
    ({"N": 1}, r"N = 1: outside the allowed range \[2, inf\)"),
    ({"e": 0.7}, r"e = 0.7: outside the allowed range \[0.0, 0.5\]"),
    ({"T_wall": 0.0}, r"T_wall = 0.0: outside the allowed range \(0.0, inf\)"),
    ({"t_end": -1.0}, r"t_end = -1.0: outside"),
    ({"sample_dt": -1.0}, r"sample_dt = -1.0: outside"),
    ({"sample_dt": 20.0}, r"sample_dt = 20.0: longer than the run"),
    ({"thermostat": "demon"}, r"thermostat = 'demon': allowed values"),
    ({"colour": 1}, r"colour: unknown parameter"),
    ({"e": math.nan}, r"e = nan: outside"),
])
def test_engine_parameter_check(override, pattern):
    with pytest.raises(ConfigError, match=pattern):
        check_rigid({**BASE, **override})


def test_unknown_observable():
    with pytest.raises(ConfigError, match="observables: unknown 'colour'"):
        check_rigid(BASE, ["colour"])


def snakemake_dry_run(tmp_path, config):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    return subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--configfile", str(path),
         "--config", "fidelity=paper"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120,
    )


def test_pipeline_refuses_sample_interval_longer_than_run(tmp_path):
    config = copy.deepcopy(CONFIG)
    config["scenes"]["fig1"]["lengths"]["paper"]["sample_dt"] = 5000.0
    out = snakemake_dry_run(tmp_path, config)
    assert out.returncode != 0
    assert re.search(r"scenes\.fig1\.cases\.\w+ \(paper\): sample_dt = 5000.0: longer than "
                     r"the run", out.stdout)
    assert "Job stats" not in out.stdout


def test_pipeline_refuses_unknown_thermostat(tmp_path):
    out = snakemake_dry_run(tmp_path, with_param("thermostat", "demon"))
    assert out.returncode != 0
    assert "'demon' is not one of" in out.stdout and "thermostat" in out.stdout
    assert "Job stats" not in out.stdout


def test_pipeline_checks_the_other_fidelity_too(tmp_path):
    config = copy.deepcopy(CONFIG)
    config["scenes"]["fig1"]["lengths"]["quick"]["t_eq"] = 100.0  # quick t_end is 50
    out = snakemake_dry_run(tmp_path, config)
    assert out.returncode != 0
    assert re.search(r"scenes\.fig1\.cases\.\w+ \(quick\): t_eq = 100.0", out.stdout)


def test_grouped_cases_reads_true_a_list_or_nothing():
    config = copy.deepcopy(CONFIG)
    fig4 = config["scenes"]["fig4"]
    fig4["one_job_per_case"] = True
    assert grouped_cases(config, "fig4") == list(fig4["cases"])
    fig4["one_job_per_case"] = ["variant", "a_reflecting"]
    assert grouped_cases(config, "fig4") == ["a_reflecting", "variant"]  # the config's order
    del fig4["one_job_per_case"]
    assert grouped_cases(config, "fig4") == []
    fig4["one_job_per_case"] = ["a_reflecting", "d_missing"]
    with pytest.raises(ConfigError, match=r"scenes\.fig4\.one_job_per_case: no such case "
                                          r"'d_missing'; allowed: a_reflecting, b_stochastic"):
        grouped_cases(config, "fig4")
    fig4["one_job_per_case"] = "yes"
    with pytest.raises(ConfigError, match=r"scenes\.fig4\.one_job_per_case = 'yes': allowed "
                                          r"true, false or a list of case names"):
        grouped_cases(config, "fig4")


@pytest.mark.parametrize("value", [1, "a_reflecting", [1], ["variant", "variant"]])
def test_schema_rejects_a_bad_one_job_per_case(value):
    config = copy.deepcopy(CONFIG)
    config["scenes"]["fig4"]["one_job_per_case"] = value
    with pytest.raises(Exception, match="one_job_per_case"):
        validate(config, SCHEMA)


def dry_run_jobs(tmp_path, config, *targets):
    """{(rule, wildcards): (benchmark, priority)} of every job of a forced dry run."""
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    out = subprocess.run(
        [sys.executable, "-m", "snakemake", *targets, "-n", "--forceall", "--cores", "1",
         "--configfile", str(path), "--config", "fidelity=paper"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    assert out.returncode == 0, out.stdout[-3000:]
    jobs = {}
    for block in re.split(r"\n(?=rule \w+:)", out.stdout)[1:]:
        rule = block.split(":", 1)[0].removeprefix("rule ")
        fields = dict(re.findall(r"^    (\w+): (.*)$", block, flags=re.M))
        jobs[(rule, fields.get("wildcards", ""))] = (fields.get("benchmark"),
                                                     float(fields.get("priority", 0)))
    return jobs


def test_one_job_per_case_list_groups_only_the_cases_it_names(tmp_path):
    """fig4 with one_job_per_case: [b_stochastic]: one job for b_stochastic's replicas (its
    priority, the estimated CPU seconds, summed over them), one job per replica for the
    other cases, each replica file made by exactly one job (Snakemake refuses ambiguity)."""
    config = copy.deepcopy(CONFIG)
    fig4 = config["scenes"]["fig4"]
    n = fig4["lengths"]["paper"]["replicas"]
    fig4["one_job_per_case"] = ["b_stochastic"]
    grouped = dry_run_jobs(tmp_path, config, "fig4")
    fig4["one_job_per_case"] = False
    single = dry_run_jobs(tmp_path, config, "fig4")
    sims = {key: value for key, value in grouped.items() if key[0].startswith("simulate")}
    job = ("simulate_fig4", "scene=fig4, case=b_stochastic")
    assert sims[job][0] == f"results/paper/benchmarks/simulate/fig4/b_stochastic/seeds0-{n - 1}.tsv"
    others = [c for c in fig4["cases"] if c != "b_stochastic"]
    assert set(sims) == {job} | {("simulate", f"scene=fig4, case={c}, seed={s}")
                                 for c in others for s in range(n)}
    per_replica = single[("simulate", "scene=fig4, case=b_stochastic, seed=0")][1]
    assert sims[job][1] == pytest.approx(n * per_replica, rel=1e-12)
    for c in others:  # the ungrouped cases are scheduled as before
        key = f"scene=fig4, case={c}, seed=0"
        assert sims[("simulate", key)][1] == single[("simulate", key)][1]


@pytest.mark.parametrize("value,pattern", [
    (["a_reflecting", "d_missing"],
     r"config: scenes\.fig4\.one_job_per_case: no such case 'd_missing'; allowed: "
     r"a_reflecting, b_stochastic, c_stochastic, variant"),
    ({"a": 1}, r"is not valid under any of the given schemas.*Failed validating 'oneOf' in "
               r"schema\['properties'\]\['scenes'\].*\['one_job_per_case'\]"),
])
def test_pipeline_refuses_a_bad_one_job_per_case(tmp_path, value, pattern):
    config = copy.deepcopy(CONFIG)
    config["scenes"]["fig4"]["one_job_per_case"] = value
    out = snakemake_dry_run(tmp_path, config)
    assert out.returncode != 0
    assert re.search(pattern, out.stdout, flags=re.S), out.stdout[-2000:]
    assert "Job stats" not in out.stdout


def test_pipeline_refuses_to_group_a_case_run_in_segments(tmp_path):
    config = copy.deepcopy(CONFIG)
    config["scenes"]["fig5"]["one_job_per_case"] = ["nh_gamma0.1"]
    out = snakemake_dry_run(tmp_path, config)
    assert out.returncode != 0
    assert re.search(r"config: scenes\.fig5\.one_job_per_case: needs runs in one segment; "
                     r"case nh_gamma0.1 has 100 \(paper\)", out.stdout), out.stdout[-2000:]
    assert "Job stats" not in out.stdout


def test_pipeline_refuses_own_replicas_for_a_grouped_case(tmp_path):
    """A grouped case runs the scene's replicas in one job; its own count is refused."""
    config = copy.deepcopy(CONFIG)
    config["scenes"]["cooling_peak"]["lengths"]["paper"]["per_case"] = {"N100": {"replicas": 3}}
    out = snakemake_dry_run(tmp_path, config)
    assert out.returncode != 0
    assert re.search(r"config: scenes\.cooling_peak\.one_job_per_case: case N100 sets its own "
                     r"replicas \(paper\)", out.stdout), out.stdout[-2000:]


def test_a_case_may_set_its_own_replicas():
    """lengths.per_case.<case>.replicas: that case's replica count (run files, the CLI's
    range check), not a run parameter; the other cases keep the scene's."""
    from granular1d.pipeline import scenes
    config = yaml.safe_load(Path("config/config.yaml").read_text())
    assert scenes.case_replicas(config, "fig5", "nh_gamma0.01", "paper") == 1
    assert scenes.case_replicas(config, "fig5", "stochastic_gamma0.1", "paper") == 4
    assert "replicas" not in scenes.run_params(config, "fig5", "nh_gamma0.01", "paper")
    with pytest.raises(ConfigError, match=r"replica = 1: case nh_gamma0.01 .* has 1 replicas"):
        scenes.replica(config, "fig5", "nh_gamma0.01", 1, "paper")
    assert scenes.replica(config, "fig5", "nh_gamma0.1", 3, "paper")["replica"] == 3
