# Helpers shared by the rules: scenes with the chosen fidelity applied, run file lists,
# and a check of every run's parameters before any job starts.
import re

import granular1d
import yaml
from snakemake.exceptions import WorkflowError
from granular1d import params as param_checks
from granular1d.runner import case_params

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
    return {**block, "replicas": lengths.pop("replicas", 1), "run_lengths": lengths}


def run_params(name, case):
    """Parameters of one run: scene params, case params, then the fidelity's lengths."""
    return {**case_params(scene(name), case), **scene(name)["run_lengths"]}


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
        check = param_checks.CHECKS[block["engine"]]
        for case in block["cases"]:
            try:
                check(run_params(name, case), block.get("observables", []))
            except param_checks.ConfigError as err:
                raise WorkflowError(f"config: scenes.{name}.cases.{case}: {err}") from None


check_all_runs()


wildcard_constraints:
    scene="|".join(map(re.escape, config["scenes"])),
    case="|".join(sorted({re.escape(c) for s in config["scenes"].values() for c in s["cases"]})),
    seed=r"\d+",
