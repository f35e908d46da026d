# granular1d: config scene -> runs -> aggregation and fits -> figures and tables -> report.
from snakemake.utils import min_version, validate

min_version("9.0")


configfile: "config/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/fig1.smk"
include: "workflow/rules/fig2.smk"
include: "workflow/rules/table1.smk"
include: "workflow/rules/cooling.smk"
include: "workflow/rules/wall_particle.smk"


rule all:
    # Every artifact of workflow/artifacts.yaml.
    default_target: True
    input:
        [out(path) for artifact in ARTIFACTS.values() for path in artifact["outputs"]],
