"""A pipeline replica from the config: scene block, fidelity lengths, run parameters.

One reading of config/config.yaml shared by the Snakemake rules (workflow/rules/common.smk),
the CLI (`granular1d run --scene S --case C --replica K`) and the aggregation checks
(granular1d.pipeline.collect), so the three agree on what a replica's parameters are.
"""

import math
import re

from . import yamlfile
from ..errors import ConfigError
from ..engine.params import INTEGER_KEYS as RUN_INTEGER_KEYS
from ..engine.runner import case_params

DEFAULT_SEED = 1998  # the schema's defaults (workflow/schemas/config.schema.yaml)
DEFAULT_OBSERVABLES = ("temperature",)
# keys whose values (or list items) are integers wherever they appear in the config
INTEGER_KEYS = RUN_INTEGER_KEYS | {"seed", "replicas", "segments", "points_per_decade",
                                   "min_replicas", "n_boot", "min_segments"}
# YAML 1.2 floats without a dot, which YAML 1.1 (Snakemake's loader) leaves as strings
_EXPONENT_FLOAT = re.compile(r"[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+")


def load_config(path):
    """The config dict of a YAML file; ConfigError naming the file if it cannot be read,
    gives a key twice or holds a NaN."""
    try:  # a key given twice refused, 5e1 read as a number (granular1d.pipeline.yamlfile)
        config = yamlfile.load(path)
    except ConfigError as err:
        raise ConfigError(f"config {err}") from None
    if not isinstance(config, dict) or not isinstance(config.get("scenes"), dict):
        raise ConfigError(f"config {path}: no 'scenes' block")
    try:  # integral floats of integer keys as ints, NaN refused (as the pipeline does)
        return normalise(config, "config")
    except ConfigError as err:
        raise ConfigError(f"config {path}: {err}") from None


def normalise(value, path):
    """`value` at config path `path` with 5e1-style strings read as floats, integral floats
    of integer keys as ints; ConfigError on NaN, an infinity or a non-integral integer."""
    if isinstance(value, dict):
        for key in list(value):
            value[key] = normalise(value[key], f"{path}.{key}")
        return value
    if isinstance(value, list):
        return [normalise(item, f"{path}[{i}]") for i, item in enumerate(value)]
    if isinstance(value, str) and _EXPONENT_FLOAT.fullmatch(value):
        value = float(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ConfigError(f"{path} = {value}: must be a finite number")
        if _key_of(path) in INTEGER_KEYS:
            if not value.is_integer():
                raise ConfigError(f"{path} = {value}: must be an integer")
            return int(value)
    return value


def _key_of(path):
    """The mapping key a path ends in (list indices dropped): onset.space.quick.N[1] -> N."""
    return re.sub(r"(\[\d+\])+$", "", path).rsplit(".", 1)[-1]


def scene(config, name, fidelity):
    """The scene block with a fidelity's lengths applied: adds replicas, run_lengths,
    per_case."""
    if name not in config["scenes"]:
        raise ConfigError(f"scene: unknown {name!r}; allowed: {', '.join(config['scenes'])}")
    block = config["scenes"][name]
    if fidelity not in block["lengths"]:
        raise ConfigError(f"fidelity: unknown {fidelity!r}; allowed: "
                          f"{', '.join(block['lengths'])}")
    lengths = dict(block["lengths"][fidelity])
    replicas = lengths.pop("replicas", 1)
    per_case = lengths.pop("per_case", {})
    for case in per_case:
        if case not in block["cases"]:
            raise ConfigError(f"config: scenes.{name}.lengths.{fidelity}.per_case.{case}: "
                              f"no such case; allowed: {', '.join(block['cases'])}")
    return {**block, "replicas": replicas, "run_lengths": lengths, "per_case": per_case}


def case_replicas(config, name, case, fidelity):
    """Replicas of one case: its `per_case` entry's `replicas`, else the scene's."""
    s = scene(config, name, fidelity)
    if case not in s["cases"]:
        raise ConfigError(f"case: unknown {case!r} of scene {name}; allowed: "
                          f"{', '.join(s['cases'])}")
    return int(s["per_case"].get(case, {}).get("replicas", s["replicas"]))


def grouped_cases(config, name):
    """Cases of a scene whose replicas run in one job, in the config's order:
    `one_job_per_case: true` every case, a list those cases, false or absent none."""
    block = config["scenes"][name]
    value = block.get("one_job_per_case", False)
    key = f"config: scenes.{name}.one_job_per_case"
    if isinstance(value, bool):
        return list(block["cases"]) if value else []
    if not isinstance(value, list):
        raise ConfigError(f"{key} = {value!r}: allowed true, false or a list of case names")
    for case in value:
        if case not in block["cases"]:
            raise ConfigError(f"{key}: no such case {case!r}; allowed: "
                              f"{', '.join(block['cases'])}")
    return [case for case in block["cases"] if case in value]


def observables(config, name):
    """The recorders a scene asks for (the schema's default when it names none)."""
    return list(config["scenes"][name].get("observables", DEFAULT_OBSERVABLES))


def run_params(config, name, case, fidelity):
    """Parameters of one run: scene params, case params, then the fidelity's lengths
    (a case's own lengths over the scene's; lengths in gamma t become times)."""
    s = scene(config, name, fidelity)
    params = case_params(s, case)
    lengths = {**s["run_lengths"], **s["per_case"].get(case, {})}
    lengths.pop("segments", None)  # how the run is executed, not a parameter: run_segments
    lengths.pop("replicas", None)  # how many runs, not a parameter: case_replicas
    for key in ("t_end", "sample_dt"):
        if f"gamma_{key}" in lengths:
            if not params.get("gamma", 0) > 0:
                raise ConfigError(f"gamma_{key}: needs gamma > 0")
            lengths[key] = lengths.pop(f"gamma_{key}") / params["gamma"]
    return {**params, **lengths}


def run_segments(config, name, case, fidelity):
    """Checkpointed segments one run goes in (lengths key `segments`, default 1)."""
    s = scene(config, name, fidelity)
    return int({**s["run_lengths"], **s["per_case"].get(case, {})}.get("segments", 1))


def replica(config, name, case, index, fidelity):
    """Everything runner.run_case needs to redo pipeline replica `index` of (scene, case):
    {engine, params, observables, base_seed, scene, case, replica, fidelity, segments}."""
    s = scene(config, name, fidelity)
    n = case_replicas(config, name, case, fidelity)
    if not 0 <= index < n:
        raise ConfigError(f"replica = {index}: case {case} of scene {name} ({fidelity}) has "
                          f"{n} replicas; allowed range [0, {n - 1}]")
    return {"engine": s["engine"], "params": run_params(config, name, case, fidelity),
            "observables": observables(config, name),
            "base_seed": int(config.get("seed", DEFAULT_SEED)), "scene": name, "case": case,
            "replica": int(index), "fidelity": fidelity,
            "segments": run_segments(config, name, case, fidelity)}
