# Helpers shared by the rules: scenes with the chosen fidelity applied, run file lists,
# and a check of every run's parameters before any job starts.
import re

import granular1d
import yaml
from snakemake.exceptions import WorkflowError
from granular1d import params as param_checks
from granular1d.runner import case_params, check_params

FIDELITY = config["fidelity"]
PAPER = yaml.safe_load(open(workflow.source_path("../../config/paper.yaml")))
# What a run's result depends on: a change recompiles the numba cache and reruns the
# simulations; analysis and plotting modules only rerun the steps that use them.
ENGINE_MODULES = ("rigid", "soft", "walls", "params", "runner", "store", "errors")
SOURCES = [str(Path(granular1d.__file__).parent / f"{m}.py") for m in ENGINE_MODULES]


def scene(name):
    """The scene block with its fidelity's lengths applied."""
    block = config["scenes"][name]
    lengths = dict(block["lengths"][FIDELITY])
    replicas = lengths.pop("replicas", 1)
    per_case = lengths.pop("per_case", {})
    return {**block, "replicas": replicas, "run_lengths": lengths, "per_case": per_case}


def run_params(name, case):
    """Parameters of one run: scene params, case params, then the fidelity's lengths
    (a case's own lengths over the scene's; lengths in gamma t become times)."""
    s = scene(name)
    params = case_params(s, case)
    lengths = {**s["run_lengths"], **s["per_case"].get(case, {})}
    for key in ("t_end", "sample_dt"):
        if f"gamma_{key}" in lengths:
            lengths[key] = lengths.pop(f"gamma_{key}") / params["gamma"]
    return {**params, **lengths}


def run_files(name):
    """Every replica file of a scene, all cases."""
    s = scene(name)
    return expand(
        "results/runs/{scene}/{case}/seed{seed}.h5",
        scene=name,
        case=list(s["cases"]),
        seed=range(s["replicas"]),
    )


def check_all_runs():
    """Fail before any job with the first bad parameter, naming scene, case and key."""
    for name, block in config["scenes"].items():
        for case in block["cases"]:
            try:
                check_params(block["engine"], run_params(name, case), block.get("observables", []))
            except param_checks.ConfigError as err:
                raise WorkflowError(f"config: scenes.{name}.cases.{case}: {err}") from None


check_all_runs()


wildcard_constraints:
    scene="|".join(map(re.escape, config["scenes"])),
    case="|".join(sorted({re.escape(c) for s in config["scenes"].values() for c in s["cases"]})),
    seed=r"\d+",
