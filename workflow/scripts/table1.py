"""Table I: mean final temperature per thermostat against the paper's (rule table1).

The averaging rules are in granular1d.paper.temperatures; this script reads runs, writes the
table."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from granular1d.pipeline.collect import runs_by_case  # noqa: E402
from granular1d.pipeline.outputs import run_summary, write_table  # noqa: E402
from granular1d.paper.temperatures import table1  # noqa: E402

sm = snakemake  # noqa: F821
rigid_runs = runs_by_case(sm.input.rigid, sm.config)
soft_runs = runs_by_case(sm.input.soft, sm.config)
table = table1(rigid_runs, soft_runs, sm.params.paper, sm.params.soft_average_steps)
write_table(table, sm.output.csv, sm.output.meta, artifact="table1",
            fidelity=sm.params.fidelity,
            runs=[run_summary(a) for runs in (rigid_runs, soft_runs)
                  for reps in runs.values() for _, a, _ in reps],
            error_method="ours_err: standard error of the mean over independent replicas; "
                         "block_err: Flyvbjerg-Petersen blocking within replicas",
            equilibration="rigid: t >= t_eq from the config; soft: MSER-5 truncation")
print(table.to_string())
