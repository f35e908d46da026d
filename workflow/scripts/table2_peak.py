"""Table II, rho = 0.83: the peak of the local slope against the system size, the step and
the dissipation exponent (rules table2_peak and table2_peak_referee).

The paper's rho = 0.83 weak-inelasticity alpha (config/paper.yaml) lies above our local
slope's peak (~1.80), and no fit window can exceed a curve's peak (a least-squares slope
is a positively weighted mean of the local slope, granular1d.paper.windows.secant_weights).
So the question is whether the peak itself moves with N, h or the exponent. Per case:
each replica's local slope on a grid of
gamma t (``windows.slope_grid``), their mean; `peak` its largest value with the Student-t
68 % half-width of the mean there, `gt_at_max` where; `max_window_alpha` the largest
least-squares alpha over any window of at least half a decade of the replica-mean curve
(``windows.max_window_alpha``); `vs_ref` the peak minus the reference case's (N = 1000,
adaptive h_max = 0.01, exponent 1/2, the same gamma) with the combined error; `reaches` =
peak >= the paper's alpha.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.stats.analysis import mean_curve, replica_mean  # noqa: E402
from granular1d.pipeline.collect import cooling_curves, runs_by_case  # noqa: E402
from granular1d.pipeline.outputs import run_summary, write_table  # noqa: E402
from granular1d.paper.windows import max_window_alpha, slope_grid, t_quantile_err  # noqa: E402

sm = snakemake  # noqa: F821
paper = sm.params.paper_alpha
rows, summaries = [], []
for path_group in (sm.input.reference, sm.input.variants):
    for case, reps in runs_by_case(path_group, sm.config).items():
        p = reps[0][2]
        summaries += [run_summary(a) for _, a, _ in reps]
        curves = cooling_curves(reps)
        gt, s = slope_grid(curves, p["gamma"])
        stats = [replica_mean(col) for col in s.T]
        mean = np.array([m for m, _, _ in stats])
        k = int(np.nanargmax(mean))
        _, sem, n = stats[k]
        w = max_window_alpha(*mean_curve(curves))
        rows.append({
            "scene": reps[0][1]["scene"], "case": case, "rho": p["rho"], "gamma": p["gamma"],
            "N": p["N"], "h_mode": p["h_mode"], "h": p["h"],
            "h_max": p["h_max"] if p["h_mode"] == "adaptive" else np.nan,
            "dis_exponent": p["dis_exponent"], "n_replicas": len(reps),
            "peak": float(mean[k]), "peak_err": t_quantile_err(sem, n),
            "gt_at_max": float(gt[k]), "gt_end": float(p["gamma"] * p["t_end"]),
            "max_window_alpha": w["alpha"],
            "max_window_gt": f"[{p['gamma'] * w['t_min']:.3g}, {p['gamma'] * w['t_max']:.3g}]",
            "paper_alpha": paper, "reaches": bool(mean[k] >= paper),
            "cpu_s": float(sum(a.get("cpu_s", np.nan) for _, a, _ in reps)),
        })
table = pd.DataFrame(rows)
ref = table[(table.scene == "cooling_soft") & (table.N == 1000)].set_index("gamma")
vs, vs_err = [], []
for r in table.itertuples():
    base = ref.loc[r.gamma] if r.gamma in ref.index else None
    if base is None or (r.scene == "cooling_soft"):
        vs.append(np.nan)
        vs_err.append(np.nan)
        continue
    vs.append(r.peak - base.peak)
    vs_err.append(float(np.hypot(r.peak_err, base.peak_err)))
table["vs_ref"], table["vs_ref_err"] = vs, vs_err
table["gap_to_paper"] = paper - table.peak
prov = {"runs": summaries, "fidelity": sm.params.fidelity,
        "method": "granular1d.paper.windows.slope_grid / max_window_alpha; errors Student-t 68 %"}
write_table(table, sm.output.csv, sm.output.meta, artifact=sm.rule, **prov)
print(table.to_string())
