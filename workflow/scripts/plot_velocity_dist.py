"""Velocity distributions at the end of cooling, soft beside rigid.

v / sqrt(<v^2>) of every particle at the last time, pooled over replicas, against the
unit Gaussian; the excess kurtosis and a bimodality coefficient quantify the shape
(McNamara & Young predict a bimodal distribution for rigid inelastic particles; the
paper finds none for soft ones). Sarle's coefficient passes 5/9 for a flat top too (a
uniform sample: 0.555), so the dip between a mode either side of the mean
(modes.two_mode_dip) is the test of two modes.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import stats  # noqa: E402

from granular1d.modes import two_mode_dip  # noqa: E402
from granular1d.collect import runs_by_case  # noqa: E402
from granular1d.outputs import run_summary, save_figure, write_table  # noqa: E402

sm = snakemake  # noqa: F821
groups = {"soft": runs_by_case(sm.input.soft, sm.config),
          "rigid": runs_by_case(sm.input.rigid, sm.config)}
shown = [(system, case, reps) for system, runs in groups.items() for case, reps in runs.items()
         if case in sm.params.cases[system]]

fig, axes = plt.subplots(1, len(shown), figsize=(3.2 * len(shown), 3.4), sharey=True,
                         constrained_layout=True, squeeze=False)
rows = []
grid = np.linspace(-4, 4, 200)
for ax, (system, case, reps) in zip(axes[0], shown):
    scaled = np.concatenate([s["v_final"] / np.sqrt(np.mean(s["v_final"] ** 2))
                             for s, _, _ in reps])
    scaled -= scaled.mean()
    ax.hist(scaled, bins=60, range=(-4, 4), density=True, histtype="stepfilled", alpha=0.6)
    ax.plot(grid, stats.norm.pdf(grid), "k--", lw=0.8, label="Gaussian")
    skew, kurt = stats.skew(scaled), stats.kurtosis(scaled)
    n = scaled.size
    # Sarle's bimodality coefficient: > 5/9 suggests bimodality.
    bc = (skew**2 + 1) / (kurt + 3 * (n - 1) ** 2 / ((n - 2) * (n - 3)))
    ax.set_title(f"{system} {case}\nexcess kurtosis {kurt:.2f}, BC {bc:.2f}", fontsize=8)
    ax.set_xlabel(r"$v / \sqrt{\langle v^2 \rangle}$")
    rows.append({"system": system, "case": case, "n_values": n, "excess_kurtosis": kurt,
                 "bimodality_coefficient": bc, "bimodal": bool(bc > 5 / 9),
                 **two_mode_dip(scaled),
                 "T_final_mean": float(np.mean([np.mean(s["v_final"] ** 2) for s, _, _ in reps]))})
axes[0, 0].set_ylabel(r"probability density [1 / $\sqrt{\langle v^2 \rangle}$]")
axes[0, 0].legend(fontsize=7)
table = pd.DataFrame(rows)
prov = {"runs": [run_summary(a) for _, _, reps in shown for _, a, _ in reps]}
write_table(table, sm.output.csv, sm.output.meta, artifact="velocity_dist", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="velocity_dist", **prov)
print(table.to_string())
