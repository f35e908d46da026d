"""Fig. 6: ln T against X/L at gamma = 0.01 for both thermostats, with least-squares lines
over the left half (rule fig6).

Profiles over each case's steady window as found for Fig. 5 (fig5.csv: t_steady, steady),
their mean over the case's replicas with the Student-t 68 % error of that mean
(granular1d.paper.panels.profiles_from; one replica: the sem over the window's segments), and
the exponential fit T(X) = T0 exp(-X / l) on x = X/L in the configured range
(granular1d.paper.panels.decay_length: its columns).
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.pipeline.collect import runs_by_case  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402
from granular1d.paper.panels import decay_length, profiles_from  # noqa: E402
from granular1d.engine.walls import LABELS  # noqa: E402

sm = snakemake  # noqa: F821
runs = runs_by_case(sm.input.runs, sm.config)
windows = pd.read_csv(sm.input.fig5).set_index("case")
x_range = tuple(sm.params.x_range)

rows, summaries = [], []
fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
for i, case in enumerate(sm.params.cases):
    reps = runs[case]
    _, _, params = reps[0]
    summaries += [run_summary(a) for _, a, _ in reps]
    w = windows.loc[case]
    prof = profiles_from(reps, w["t_steady"])
    x, T, T_err = prof["x"], prof["T"], prof["T_err"]
    decay, f = decay_length(x, T, T_err, x_range, params["N"] / params["rho"])
    rows.append({"case": case, "thermostat": params["thermostat"], "gamma": params["gamma"],
                 "N": params["N"], "n_replicas": len(reps), "steady": bool(w["steady"]),
                 "t_steady": w["t_steady"], "x_min": x_range[0], "x_max": x_range[1], **decay})
    if f is not None:
        xs = np.linspace(*x_range, 50)
        ax.plot(xs, np.log(f["T0"]) - xs / f["l"], f"C{i}--", lw=1,
                label=f"fit: l = {f['l']:.3f} +- {f['l_err']:.3f} L")
    ok = T > 0
    ax.errorbar(x[ok], np.log(T[ok]), yerr=(T_err / T)[ok], fmt="o", ms=3, color=f"C{i}",
                label=LABELS[params["thermostat"]] + ("" if w["steady"] else " (NOT STEADY)"))
ax.axvspan(*x_range, color="0.9", zorder=0)
ax.set_xlabel("X / L")
ax.set_ylabel("ln T")
ax.set_title(f"Fig. 6: gamma = {rows[0]['gamma']:g}, N = {rows[0]['N']} "
             f"({sm.params.fidelity}); shaded: fit range", fontsize=9)
ax.legend(fontsize=8)

table = pd.DataFrame(rows)
prov = {"fidelity": sm.params.fidelity, "runs": summaries, "paper": sm.params.paper,
        "fit": "T = T0 exp(-X / l), granular1d.stats.fit.fit_exponential_profile, weighted by "
               "the per-bin sem over the steady window's segments"}
write_table(table, sm.output.csv, sm.output.meta, artifact="fig6", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="fig6", **prov)
print(table.to_string())
