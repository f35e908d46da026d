"""Table II: cooling exponent alpha of T ~ t^-alpha per density and dissipation (soft).
The window policy and the statistics are granular1d.paper.cooling's; this script reads the runs
and writes the table."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from granular1d.pipeline.collect import runs_by_case  # noqa: E402
from granular1d.paper.cooling import table2  # noqa: E402
from granular1d.pipeline.outputs import run_summary, write_table  # noqa: E402

sm = snakemake  # noqa: F821
runs = runs_by_case(sm.input.runs, sm.config)
table = table2(runs, sm.params.paper, sm.params.fit)
write_table(table, sm.output.csv, sm.output.meta, artifact="table2", fidelity=sm.params.fidelity,
            fit=sm.params.fit, runs=[run_summary(a) for reps in runs.values() for _, a, _ in reps],
            reading="weak = gamma 0.001, strong = gamma 0.1 (docs/model.md); gamma 0.01 as well")
print(table.to_string())
