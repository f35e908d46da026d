# Helpers shared by the rules: scenes with the chosen fidelity applied, run file lists,
# fit settings, job resources (the config itself is checked by the Snakefile).
import hashlib
import re
from pathlib import Path

from snakemake.exceptions import WorkflowError
from granular1d.report import claims
from granular1d.pipeline import artifacts, configcheck, job_resources
from granular1d.engine import params as param_checks
from granular1d.pipeline import scenes
from granular1d.engine.codehash import code_hash, script_hash
from granular1d.report.render import TEMPLATES
from granular1d.engine.runner import check_params

FIDELITY = config["fidelity"]
# Results of each fidelity live side by side: a quick run never touches paper results.
RESULTS = f"results/{FIDELITY}"


def out(path):
    """Path of a generated file under the chosen fidelity's results folder."""
    return f"{RESULTS}/{path}"

try:  # read strictly (granular1d.pipeline.artifacts): a key given twice is refused
    # The artifact registry: name (= rule) -> outputs, what it shows.
    ARTIFACTS = artifacts.load(workflow.source_path("../artifacts.yaml"))
except param_checks.ConfigError as err:
    raise WorkflowError(str(err)) from None
# The paper's numbers and claims, each once (config/paper.yaml), checked against the rules
# and the table columns of workflow/tables.yaml before any job starts; the aggregation
# steps get the numbers only (claims.numbers), so the report's fields rerun none of them.
PAPER_YAML = workflow.source_path("../../config/paper.yaml")
TABLES_YAML = workflow.source_path("../tables.yaml")
try:
    CLAIMS = claims.load(PAPER_YAML, TABLES_YAML, sections=set(ARTIFACTS))
    PAPER = claims.numbers(claims.read_tree(PAPER_YAML))
except claims.ClaimError as err:
    raise WorkflowError(str(err)) from None
# What a result depends on, as hashes of code without docstrings and comments (rule params,
# so Snakemake reruns a step exactly when the code it runs changed): each engine's
# simulations its own modules, each aggregation step the package modules its script imports.
ENGINE_CODE = {engine: code_hash([module, "granular1d.engine.runner"],
                                 exclude=set(param_checks.ENGINE_MODULES.values()) - {module})
               for engine, module in param_checks.ENGINE_MODULES.items()}
SCRIPTS = Path(workflow.basedir) / "workflow" / "scripts"


def code_of(script):
    """Hash of the package code a rule's script (its `script:` path) runs: every step
    gets it as params.code from its own script (the Snakefile), so it reruns when that code
    changes. The engines' code reaches a step through the run files, which rerun when it
    changes; the engine rules name their engine's code themselves (ENGINE_CODE)."""
    path = SCRIPTS / Path(script).name
    if not path.is_file():
        raise WorkflowError(f"script {script}: not in {SCRIPTS}")
    return script_hash(path, exclude=param_checks.ENGINE_MODULES.values())


def scene(name, fidelity=FIDELITY):
    """The scene block with a fidelity's lengths applied (granular1d.pipeline.scenes, shared with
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


def case_replicas(name, case, fidelity=FIDELITY):
    """Replicas of one case (its per_case `replicas`, else the scene's)."""
    return scenes.case_replicas(config, name, case, fidelity)


def run_files(name):
    """Every replica file of a scene, all cases."""
    return [path for case in scene(name)["cases"] for path in case_files(name, case)]


def case_files(name, case):
    """Every replica file of one case of a scene (the case checked against the config)."""
    return expand(out("runs/{scene}/{case}/seed{seed}.h5"), scene=name,
                  case=case_of(name, case), seed=range(case_replicas(name, case)))


def fit_settings(name, fidelity=FIDELITY):
    """A scene's fit block for a fidelity (granular1d.pipeline.configcheck.fit_settings; the
    Snakefile has checked every window against every run)."""
    try:
        return configcheck.fit_settings(config, name, fidelity)
    except param_checks.ConfigError as err:
        raise WorkflowError(f"config: {err}") from None


wildcard_constraints:
    scene="|".join(map(re.escape, config["scenes"])),
    case="|".join(sorted({re.escape(c) for s in config["scenes"].values() for c in s["cases"]})),
    seed=r"\d+",
    engine="|".join(param_checks.ENGINES),


# Rules whose outputs the report reads: every artifact but the report itself.
REPORT_SOURCES = tuple(name for name in ARTIFACTS if name != "report")


def report_inputs(wildcards):
    """Outputs of every artifact rule (see REPORT_SOURCES)."""
    return [path for n in REPORT_SOURCES for path in getattr(rules, n).output]


# Cases with one_job_per_case (true: every case of the scene, a list: those cases) run all
# their replicas in one job (rule simulate_{scene}); every other case runs one job per
# replica (rule simulate).
try:
    GROUPED = {name: scenes.grouped_cases(config, name) for name in config["scenes"]}
except param_checks.ConfigError as err:
    raise WorkflowError(str(err)) from None
PER_CASE = [name for name, cases in GROUPED.items() if cases]
for _name in PER_CASE:
    for _fidelity in config["scenes"][_name]["lengths"]:
        for _case in GROUPED[_name]:
            if case_replicas(_name, _case, _fidelity) != scene(_name, _fidelity)["replicas"]:
                raise WorkflowError(
                    f"config: scenes.{_name}.one_job_per_case: case {_case} sets its own "
                    f"replicas ({_fidelity}); a grouped case runs the scene's "
                    f"{scene(_name, _fidelity)['replicas']}")
            if run_segments(_name, _case, _fidelity) > 1:
                raise WorkflowError(
                    f"config: scenes.{_name}.one_job_per_case: needs runs in one segment; "
                    f"case {_case} has {run_segments(_name, _case, _fidelity)} ({_fidelity})")


def one_name(names):
    """A wildcard pattern matching exactly one of `names` (none when empty)."""
    return "|".join(map(re.escape, names)) or "(?!)"


def scene_then_case(pairs):
    """A pattern for the `scene` wildcard of runs/{scene}/{case}/...: a scene of `pairs`
    [(scene, case)] followed by one of its own cases there (a lookahead), so a rule makes
    exactly these runs whatever case names the scenes share (none when empty)."""
    cases = {}
    for name, case in pairs:
        cases.setdefault(name, []).append(case)
    return "|".join(f"{re.escape(name)}(?=/(?:{one_name(c)})/)"
                    for name, c in cases.items()) or "(?!)"


# The runs made one job per replica (rule simulate), every case that is not grouped.
PER_REPLICA = [(name, case) for name, block in config["scenes"].items()
               for case in block["cases"] if case not in GROUPED[name]]


# Job resources and priorities (granular1d.pipeline.job_resources: every rule declares threads and
# resources, so the same rules run on 2 cores or through profiles/slurm; aggregation and
# plotting rules take AGGREGATE).
AGGREGATE = job_resources.AGGREGATE


def _job(wildcards):
    """(engine, checked run parameters, replicas) of one simulate job: all of the case's
    replicas if one_job_per_case groups it, else one."""
    block = config["scenes"][wildcards.scene]
    params = check_params(block["engine"], run_params(wildcards.scene, wildcards.case),
                          block.get("observables", []))
    grouped = wildcards.case in GROUPED[wildcards.scene]
    return block["engine"], params, scene(wildcards.scene)["replicas"] if grouped else 1


def simulate_runtime(wildcards):
    return job_resources.runtime_minutes(*_job(wildcards))


def simulate_priority(wildcards):
    return job_resources.priority(*_job(wildcards))


def simulate_mem_mb(wildcards):
    engine, params, _ = _job(wildcards)
    return job_resources.mem_mb(engine, params)
