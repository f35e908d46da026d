"""Table II against the window: alpha of every case over the same windows in gamma t, and
the gamma t at which our local slope equals the paper's alpha (rule table2_windows).

Analysis in granular1d.paper.windows (alpha_window_grid, slope_crossing); the local slope is
that of the local_slope figure (replica-mean curve, half-decade smoothing).
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.stats.analysis import mean_curve  # noqa: E402
from granular1d.pipeline.collect import cooling_curves, runs_by_case  # noqa: E402
from granular1d.pipeline.outputs import run_summary, write_table  # noqa: E402
from granular1d.paper.windows import alpha_window_grid, slope_crossing  # noqa: E402

sm = snakemake  # noqa: F821
paper = {(row["rho"], row["gamma"]): row["alpha"] for row in sm.params.paper}
grids, crossings = [], []
runs = runs_by_case(sm.input.runs, sm.config)
for case, reps in runs.items():
    p = reps[0][2]
    curves = cooling_curves(reps)
    key = {"case": case, "rho": p["rho"], "gamma": p["gamma"]}
    grids.append(alpha_window_grid(curves, p["gamma"], sm.params.grid).assign(**key))
    target = paper.get((p["rho"], p["gamma"]), np.nan)
    cross = slope_crossing(*mean_curve(curves), p["gamma"], target)
    crossings.append({**key, "paper_alpha": target, **cross, "n_replicas": len(reps)})
grid = pd.concat(grids, ignore_index=True).sort_values(["rho", "gamma", "gt_min"])
grid = grid[["case", "rho", "gamma"] + [c for c in grid.columns if c not in key]]
slope = pd.DataFrame(crossings).sort_values(["rho", "gamma"])
prov = {"runs": [run_summary(a) for reps in runs.values() for _, a, _ in reps],
        "fidelity": sm.params.fidelity, "window_grid_gamma_t": sm.params.grid}
write_table(grid, sm.output.windows, sm.output.windows_meta, artifact="table2_windows", **prov)
write_table(slope, sm.output.slope, sm.output.slope_meta, artifact="table2_slope", **prov)
print(grid.to_string())
print(slope.to_string())
