# granular1d: config scene -> runs -> aggregation and fits -> figures and tables -> report.
from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

from granular1d.pipeline import artifacts, configcheck, snakemake_compat
from granular1d.errors import ConfigError

min_version("9.0")
snakemake_compat.quote_script_interpreter()


configfile: "config/config.yaml"


# Before any job: the config files read strictly (a key given twice), numbers as written
# (5e1), the fidelity required (a --config on the command line replaces the profile's);
# then the schema; then what the schema cannot say (granular1d.pipeline.configcheck).
try:
    configcheck.prepare(config, workflow.configfiles)
    validate(config, "workflow/schemas/config.schema.yaml")
    configcheck.check(config)
except ConfigError as err:
    raise WorkflowError(f"config: {err}") from None


report: "workflow/report/workflow.rst"


# First the helpers every rule file uses, and the onset sweep's space, which its rules use.
include: "workflow/rules/common.smk"
include: "workflow/rules/onset_space.smk"


# Every other rule file of workflow/rules/, in name order: a new one needs no line here.
for _path in sorted(Path(workflow.basedir, "workflow", "rules").glob("*.smk")):
    if _path.name not in ("common.smk", "onset_space.smk"):
        include: f"workflow/rules/{_path.name}"


# Every step's params.code: the hash of the package code its own script runs (code_of),
# so a step reruns exactly when that code changed and no rule can carry another's hash.
# The engine rules (compile_engine, simulate) set theirs: the engine's code (ENGINE_CODE).
for _rule in workflow.rules:
    if _rule.script and "code" not in _rule.params.keys():
        _rule.set_params(code=code_of(_rule.script))


# Scenes only the referee target runs (not in the default target).
REFEREE_SCENES = ("cooling_referee",)


rule all:
    # Every artifact of workflow/artifacts.yaml, and every run file: Snakemake looks for
    # missing files only among the targets' own inputs and outputs (a run file deleted after
    # its tables were made is otherwise ignored: "Nothing to be done"); as an input of the
    # default target it is remade, and with it every step that reads it.
    default_target: True
    input:
        [out(path) for artifact in ARTIFACTS.values() for path in artifact["outputs"]],
        [path for name in config["scenes"] if name not in REFEREE_SCENES
         for path in run_files(name)],


rule referee:
    # The referee's sensitivity checks, not in the default target (`snakemake referee`):
    # the rho = 0.83 slope peak at N = 4000, fixed h = 0.001 and dissipation exponent 3/2.
    input:
        rules.table2_peak_referee.output,
        run_files("cooling_referee"),


# Every rule against the artifact registry (granular1d.pipeline.artifacts.check): each
# artifact's outputs exactly, a caption for each of its figures, and no other rule writing
# figures or tables but those only the referee target builds.
try:
    artifacts.check(ARTIFACTS, artifacts.rule_outputs(workflow.rules, RESULTS),
                    exempt={r.name for r in workflow.rules
                            if r.output and set(r.output) <= set(rules.referee.input)})
except ConfigError as err:
    raise WorkflowError(str(err)) from None
