"""Fig. 1: temperature against time for four thermostats (rigid, elastic, N = 100).

fig1.csv: per thermostat the mean and the rms of the replica-mean T over the second half
of the run.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.collect import runs_by_case  # noqa: E402
from granular1d.outputs import run_summary, save_figure, write_table  # noqa: E402

sm = snakemake  # noqa: F821
TITLES = {"gaussian": "(a) Gaussian wall", "constant": "(b) constant-velocity wall",
          "frequency": "(c) frequency thermostat", "stochastic": "(d) stochastic wall"}

runs = runs_by_case(sm.input.runs, sm.config)
rows = []

fig, axes = plt.subplots(2, 2, figsize=(8, 6), sharex=True, constrained_layout=True)
for ax, case in zip(axes.flat, sm.params.cases):
    reps = runs[case]
    t = reps[0][0]["t"]
    T = np.mean([s["T"] for s, _, _ in reps], axis=0)
    ax.plot(t, T, lw=0.6)
    ax.axhline(reps[0][2]["T_wall"], color="k", ls="--", lw=0.8, label="$T_{wall}$")
    ax.set_title(TITLES.get(case, case), fontsize=10)
    ax.set_ylabel("T")
    late = T[t >= 0.5 * t[-1]].mean()
    rows.append({"case": case, "T_second_half": late,
                 "T_rms_second_half": T[t >= 0.5 * t[-1]].std(), "n_replicas": len(reps),
                 "t_end": t[-1]})
    ax.text(0.98, 0.05, f"mean T (second half) = {late:.3f}", transform=ax.transAxes,
            ha="right", fontsize=8)
for ax in axes[1]:
    ax.set_xlabel("t")
axes[0, 0].legend(fontsize=8)
fig.suptitle("Rigid elastic gas, N = 100, L = 1, MB start at T = 1", fontsize=10)
prov = {"runs": [run_summary(a) for reps in runs.values() for _, a, _ in reps]}
save_figure(fig, sm.output.png, sm.output.pdf, artifact="fig1", **prov)
write_table(pd.DataFrame(rows), sm.output.csv, sm.output.meta, artifact="fig1", **prov)
print("wrote", sm.output.png, sm.output.pdf)
