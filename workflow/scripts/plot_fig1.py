"""Fig. 1: temperature against time for four thermostats (rigid, elastic, N = 100).

fig1.csv: per thermostat the mean and the rms of the replica-mean T over the second half
of the run, and (constant wall) the fraction of final speeds equal to sqrt(T_wall), which
panel (b) shows with the histogram of the final speeds.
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
from granular1d.paper.temperatures import unit_speed_fraction  # noqa: E402
from granular1d.engine.walls import LABELS  # noqa: E402

sm = snakemake  # noqa: F821

runs = runs_by_case(sm.input.runs, sm.config)
rows = []

fig, axes = plt.subplots(2, 2, figsize=(8, 6), sharex=True, constrained_layout=True)
for panel, ax, case in zip("abcd", axes.flat, sm.params.cases):
    reps = runs[case]
    t = reps[0][0]["t"]
    T = np.mean([s["T"] for s, _, _ in reps], axis=0)
    ax.plot(t, T, lw=0.6)
    ax.axhline(reps[0][2]["T_wall"], color="k", ls="--", lw=0.8, label="$T_{wall}$")
    ax.set_title(f"({panel}) {LABELS[reps[0][2]['thermostat']]}", fontsize=10)
    ax.set_ylabel(r"T / $T_{wall}$")
    late = T[t >= 0.5 * t[-1]].mean()
    frac = float(np.mean([unit_speed_fraction(s, p) for s, _, p in reps]))
    rows.append({"case": case, "T_second_half": late,
                 "T_rms_second_half": T[t >= 0.5 * t[-1]].std(), "n_replicas": len(reps),
                 "t_end": t[-1], "unit_speed_fraction": frac})
    if np.isfinite(frac):  # the claim of panel (b): every speed becomes sqrt(T_wall)
        speeds = np.concatenate([np.abs(s["v_final"]) for s, _, _ in reps])
        inset = ax.inset_axes([0.3, 0.3, 0.42, 0.27])
        inset.hist(speeds, bins=np.linspace(0, 3, 61), color="C1")
        inset.set_xlabel(r"final |v| / $\sqrt{k_BT_{wall}/m}$", fontsize=6)
        inset.set_yscale("log")  # the few speeds not yet reset stay visible
        inset.set_ylabel("particles", fontsize=6)
        inset.tick_params(labelsize=6)
        inset.set_title(f"final speeds: {frac:.1%} equal sqrt(T_wall) to round-off",
                        fontsize=7)
    ax.text(0.98, 0.05, f"mean T (second half) = {late:.3f}", transform=ax.transAxes,
            ha="right", fontsize=8)
for ax in axes[1]:
    ax.set_xlabel(r"t / $t_0$")
axes[0, 0].legend(fontsize=8)
fig.suptitle("Rigid elastic gas, N = 100, L = 1, MB start at T = 1", fontsize=10)
prov = {"runs": [run_summary(a) for reps in runs.values() for _, a, _ in reps]}
save_figure(fig, sm.output.png, sm.output.pdf, artifact="fig1", **prov)
write_table(pd.DataFrame(rows), sm.output.csv, sm.output.meta, artifact="fig1", **prov)
print("wrote", sm.output.png, sm.output.pdf)
