# Helpers shared by the rules: scenes with the chosen fidelity applied, run file lists,
# and a check of every run's parameters before any job starts.
import re
from pathlib import Path

import granular1d
import yaml
from snakemake.exceptions import WorkflowError
from granular1d import params as param_checks
from granular1d import cost, scenes
from granular1d.fit import check_window
from granular1d.runner import check_params, check_segments

FIDELITY = config["fidelity"]
# Results of each fidelity live side by side: a quick run never touches paper results.
RESULTS = f"results/{FIDELITY}"


def out(path):
    """Path of a generated file under the chosen fidelity's results folder."""
    return f"{RESULTS}/{path}"

PAPER = yaml.safe_load(Path(workflow.source_path("../../config/paper.yaml")).read_text())
# What a run's result depends on: a change recompiles the numba cache and reruns the
# simulations; analysis and plotting modules only rerun the steps that use them.
ENGINE_MODULES = ("rigid", "soft", "walls", "params", "runner", "store", "errors", "segments")
SOURCES = [str(Path(granular1d.__file__).parent / f"{m}.py") for m in ENGINE_MODULES]


def scene(name, fidelity=FIDELITY):
    """The scene block with a fidelity's lengths applied (granular1d.scenes, shared with
    the CLI and the aggregation checks)."""
    try:
        return scenes.scene(config, name, fidelity)
    except param_checks.ConfigError as err:
        raise WorkflowError(str(err)) from None


def run_params(name, case, fidelity=FIDELITY):
    """Parameters of one run: scene params, case params, then the fidelity's lengths."""
    return scenes.run_params(config, name, case, fidelity)


def run_segments(name, case, fidelity=FIDELITY):
    """Checkpointed segments the run goes in (lengths key `segments`, default 1)."""
    return scenes.run_segments(config, name, case, fidelity)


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


def case_files(name, case):
    """Every replica file of one case of a scene (the case checked against the config)."""
    return expand(out("runs/{scene}/{case}/seed{seed}.h5"), scene=name,
                  case=case_of(name, case), seed=range(scene(name)["replicas"]))


def check_all_runs():
    """Fail before any job with the first bad parameter, naming scene, case and key;
    both fidelities, so a broken quick block cannot hide behind a paper run."""
    for name, block in config["scenes"].items():
        for fidelity in block["lengths"]:
            for case in block["cases"]:
                try:
                    check_segments(block["engine"], run_params(name, case, fidelity),
                                   run_segments(name, case, fidelity),
                                   block.get("observables", []))
                    q = check_params(block["engine"], run_params(name, case, fidelity),
                                     block.get("observables", []))
                    cost.check_cost(block["engine"], q)  # the CLI's memory and work bound
                except param_checks.ConfigError as err:
                    raise WorkflowError(f"config: scenes.{name}.cases.{case} ({fidelity}): "
                                        f"{err}") from None


def fit_settings(name, fidelity=FIDELITY):
    """A scene's fit block for a fidelity: its `quick`/`paper` entry, or the shared block."""
    fit = config["scenes"][name].get("fit", {})
    per_fidelity = {"quick", "paper"} & set(fit)
    if not per_fidelity:
        return fit
    if fidelity not in fit:
        raise WorkflowError(f"config: scenes.{name}.fit: has {', '.join(sorted(per_fidelity))} "
                            f"but no {fidelity} block")
    return fit[fidelity]


def check_fit_blocks():
    """Fit windows ordered and inside every case's run (schema: known keys and types)."""
    for name, block in config["scenes"].items():
        if "fit" not in block:
            continue
        for fidelity in block["lengths"]:
            window = fit_settings(name, fidelity).get("window_gamma_t")
            if window is None:
                continue
            for case in block["cases"]:
                p = run_params(name, case, fidelity)
                end = p["gamma"] * p["t_end"] if p.get("gamma", 0) > 0 and "t_end" in p else None
                try:
                    check_window("window_gamma_t", window, end)
                except param_checks.ConfigError as err:
                    raise WorkflowError(f"config: scenes.{name}.fit.{fidelity} (case {case}): "
                                        f"{err}") from None


check_all_runs()
check_fit_blocks()


wildcard_constraints:
    scene="|".join(map(re.escape, config["scenes"])),
    case="|".join(sorted({re.escape(c) for s in config["scenes"].values() for c in s["cases"]})),
    seed=r"\d+",


# Rules whose outputs the report reads, when the workflow has them.
REPORT_SOURCES = ("fig1", "fig2", "table1", "gaussian_wall", "table2", "table2_windows", "fig3",
                  "local_slope", "eq17", "velocity_dist", "wall_particle", "fig4", "fig5",
                  "fig6", "energy_loading", "error_vs_cost", "stability")


def report_inputs(wildcards):
    """Outputs of every artifact rule the workflow has (see REPORT_SOURCES)."""
    names = [n for n in REPORT_SOURCES if rules.has(n)]
    return [path for n in names for path in getattr(rules, n).output]
