"""Energy loading: what the boundary hands in, stochastic wall against wall particle + NH,
at each gamma of Fig. 5, over the steady windows found for Fig. 5 (rule energy_loading).

Per unit time (the input power), per boundary event (a wall hit; a step in contact with
the wall particle, the paper's "per step") and per contact with the wall particle (one
collision, many steps), each with its error (ratio estimators over the window's
segments, granular1d.paper.steady.boundary_rates); events are counted over the same steps as
the energy. The energy balance (input = dissipation + dE/dt, granular1d.paper.steady.
energy_balance) checks the bookkeeping; once it holds, dissipation + dE/dt is a second,
less noisy measure of the input per unit time (input_per_time_balance). Ratios
stochastic / NH with propagated errors. A case of several replicas: every number is the
mean of the replicas' rows over the same window, its error the larger of the Student-t
68 % error of that mean and the propagated within-replica errors
(granular1d.paper.steady.combine_loading_rows).
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.pipeline.collect import runs_by_case  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402
from granular1d.engine.walls import LABELS  # noqa: E402
from granular1d.paper.steady import (LOADING_PAIR, combine_loading_rows, loading_ratios,  # noqa: E402
                                     loading_row)

sm = snakemake  # noqa: F821
runs = runs_by_case(sm.input.runs, sm.config)
windows = pd.read_csv(sm.input.fig5).set_index("case")
rows, summaries = [], []
for case, reps in runs.items():
    summaries += [run_summary(a) for _, a, _ in reps]
    rows.append(combine_loading_rows([loading_row(case, series, params, windows.loc[case])
                                      for series, _, params in reps]))
table = pd.DataFrame(rows).sort_values(["gamma", "thermostat"])
ratio_table = loading_ratios(table, sm.params.paper)

fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), constrained_layout=True)
for th, m in zip(LOADING_PAIR, "os"):
    g = table[table.thermostat == th]
    axes[0].errorbar(g.gamma, g.per_event, yerr=g.per_event_err, fmt=m + "-",
                     label=f"{LABELS[th]} (per {g.event.iloc[0]})")
    axes[1].errorbar(g.gamma, g.input_per_time, yerr=g.input_per_time_err, fmt=m + "-",
                     label=LABELS[th])
    axes[1].plot(g.gamma, g.dissipation_per_time, m, mfc="none", color="k", ms=9)
    axes[2].errorbar(g.gamma, g.balance_z, fmt=m, label=LABELS[th])
nh = LOADING_PAIR[1]  # the wall particle: its contacts, each many steps
g = table[table.thermostat == nh]
axes[0].errorbar(g.gamma, g.per_contact, yerr=g.per_contact_err, fmt="^:",
                 label=f"{LABELS[nh]} (per contact)")
axes[0].set_ylabel("energy per boundary event")
axes[1].set_ylabel("input per unit time (open: dissipation)")
axes[2].axhspan(-2, 2, color="0.9")
axes[2].set_ylabel("energy balance residual / error")
for ax in axes:
    ax.set_xscale("log")
    ax.set_xlabel("gamma")
for ax in axes[:2]:
    ax.set_yscale("log")
    ax.legend(fontsize=7)
fig.suptitle(f"Energy loading, rho = 0.2, N = {table.N.iloc[0]:g} ({sm.params.fidelity}); "
             f"paper: {sm.params.paper['claim']}", fontsize=9)

prov = {"fidelity": sm.params.fidelity, "runs": summaries,
        "window": "steady windows of fig5.csv (t_steady)",
        "error_method": "ratio estimators over the window's segments (delta method); "
                        "dissipation: blocking; balance: sampling error of the dissipation"}
write_table(table, sm.output.csv, sm.output.meta, artifact="energy_loading", **prov)
write_table(ratio_table, sm.output.ratio, sm.output.ratio_meta,
            artifact="energy_loading_ratio", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="energy_loading", **prov)
print(table.to_string())
print(ratio_table.to_string())
