"""Fig. 2: 2<KE_i> = <v_i^2> of each particle (soft, rho = 0.83, Gaussian wall).

Plotted as the per-particle temperature 2<KE_i>, so the system mean is T (the paper's:
config/paper.yaml, fig2.mean_ke_T). Averages start at eq_steps; MSER checks that the
transient ended before that. fig2.csv: the system mean T and the wall particle's T_1, each
replica mean +- standard error (granular1d.paper.temperatures.per_particle_summary).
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
from granular1d.paper.temperatures import per_particle_summary, per_particle_T, transient_ended  # noqa: E402,E501

sm = snakemake  # noqa: F821
runs = [run for reps in runs_by_case(sm.input.runs, sm.config).values() for run in reps]
per_particle = per_particle_T(runs)  # replicas x N
equilibrated = [transient_ended(series, params) for series, _, params in runs]
mean_i = per_particle.mean(axis=0)
err_i = per_particle.std(axis=0, ddof=1) / np.sqrt(len(runs)) if len(runs) > 1 else None

index = np.arange(1, mean_i.size + 1)
fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
ax.errorbar(index, mean_i, yerr=err_i, fmt="o", ms=3, lw=0.8, label=r"$2\langle KE_i\rangle$")
ax.axhline(mean_i.mean(), color="C1", label=f"system mean T = {mean_i.mean():.3f}")
ax.axhline(sm.params.paper_mean, color="k", ls="--", lw=0.8,
           label=f"paper T = {sm.params.paper_mean}")
ax.set_xlabel("particle index i (1 = next to the Gaussian wall)")
ax.set_ylabel(r"$2\langle KE_i\rangle = \langle v_i^2\rangle$ [$\epsilon$] (bars: replica s.e.)")
ax.set_title(f"Soft, N = {mean_i.size}, rho = 0.83, Gaussian wall, {len(runs)} replicas",
             fontsize=10)
if not all(equilibrated):
    ax.text(0.5, 0.5, "WARNING: transient longer than eq_steps", transform=ax.transAxes,
            color="red", ha="center")
ax.legend(fontsize=8)
prov = {"runs": [run_summary(a) for _, a, _ in runs]}
save_figure(fig, sm.output.png, sm.output.pdf, artifact="fig2",
            system_mean_T=float(mean_i.mean()), first_particle_T=float(mean_i[0]),
            equilibrated_by_mser=all(equilibrated), **prov)
write_table(pd.DataFrame([per_particle_summary(per_particle, equilibrated)]),
            sm.output.csv, sm.output.meta, artifact="fig2", **prov)
print("system mean", mean_i.mean(), "first particle", mean_i[0], "equilibrated", equilibrated)
