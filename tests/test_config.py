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
from granular1d.params import check_rigid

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
        [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--configfile", str(path)],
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
