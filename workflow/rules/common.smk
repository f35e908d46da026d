# Helpers shared by the rules: scenes with the chosen fidelity applied, run file lists,
# and a check of every run's parameters before any job starts.
import re
from pathlib import Path

import granular1d
import yaml
from snakemake.exceptions import WorkflowError
from granular1d import params as param_checks
from granular1d.runner import case_params, check_params

FIDELITY = config["fidelity"]
# Results of each fidelity live side by side: a quick run never touches paper results.
RESULTS = f"results/{FIDELITY}"


def out(path):
    """Path of a generated file under the chosen fidelity's results folder."""
    return f"{RESULTS}/{path}"

PAPER = yaml.safe_load(Path(workflow.source_path("../../config/paper.yaml")).read_text())
# What a run's result depends on: a change recompiles the numba cache and reruns the
# simulations; analysis and plotting modules only rerun the steps that use them.
ENGINE_MODULES = ("rigid", "soft", "walls", "params", "runner", "store", "errors")
SOURCES = [str(Path(granular1d.__file__).parent / f"{m}.py") for m in ENGINE_MODULES]


def scene(name, fidelity=FIDELITY):
    """The scene block with a fidelity's lengths applied."""
    block = config["scenes"][name]
    lengths = dict(block["lengths"][fidelity])
    replicas = lengths.pop("replicas", 1)
    per_case = lengths.pop("per_case", {})
    for case in per_case:
        if case not in block["cases"]:
            raise WorkflowError(f"config: scenes.{name}.lengths.{fidelity}.per_case.{case}: "
                                f"no such case; allowed: {', '.join(block['cases'])}")
    return {**block, "replicas": replicas, "run_lengths": lengths, "per_case": per_case}


def run_params(name, case, fidelity=FIDELITY):
    """Parameters of one run: scene params, case params, then the fidelity's lengths
    (a case's own lengths over the scene's; lengths in gamma t become times)."""
    s = scene(name, fidelity)
    params = case_params(s, case)
    lengths = {**s["run_lengths"], **s["per_case"].get(case, {})}
    for key in ("t_end", "sample_dt"):
        if f"gamma_{key}" in lengths:
            if not params.get("gamma", 0) > 0:
                raise param_checks.ConfigError(f"gamma_{key}: needs gamma > 0")
            lengths[key] = lengths.pop(f"gamma_{key}") / params["gamma"]
    return {**params, **lengths}


def case_of(name, case):
    """A case name a rule relies on, checked against the config at parse time."""
    if case not in config["scenes"][name]["cases"]:
        raise WorkflowError(f"config: scenes.{name}.cases: rule needs case {case!r}")
    return case


def run_files(name):
    """Every replica file of a scene, all cases."""
    s = scene(name)
    return expand(
        out("runs/{scene}/{case}/seed{seed}.h5"),
        scene=name,
        case=list(s["cases"]),
        seed=range(s["replicas"]),
    )


def check_all_runs():
    """Fail before any job with the first bad parameter, naming scene, case and key;
    both fidelities, so a broken quick block cannot hide behind a paper run."""
    for name, block in config["scenes"].items():
        for fidelity in block["lengths"]:
            for case in block["cases"]:
                try:
                    check_params(block["engine"], run_params(name, case, fidelity),
                                 block.get("observables", []))
                except param_checks.ConfigError as err:
                    raise WorkflowError(f"config: scenes.{name}.cases.{case} ({fidelity}): "
                                        f"{err}") from None


check_all_runs()


wildcard_constraints:
    scene="|".join(map(re.escape, config["scenes"])),
    case="|".join(sorted({re.escape(c) for s in config["scenes"].values() for c in s["cases"]})),
    seed=r"\d+",
