"""Velocity distributions at the end of cooling, soft beside rigid.

v / sqrt(<v^2>) of every particle at the last time, pooled over replicas, against the unit
Gaussian; the excess kurtosis and a bimodality coefficient quantify the shape (McNamara &
Young predict a bimodal distribution for rigid inelastic particles; the paper finds none for
soft ones). Sarle's coefficient passes 5/9 for a flat top too (a uniform sample: 0.555), so
the dip between a mode either side of the mean (granular1d.stats.modes.two_mode_dip) is the
test of two modes: of the replicas pooled in the lab frame (dip_depth, dip_z: as drawn),
pooled in each replica's own frame (dip_depth_rest, dip_z_rest: each snapshot's bulk velocity
removed, granular1d.stats.modes.pooled_dip) and of each replica alone (the smallest and the
largest, replica_dip_min and _max); bulk_u_rms is the rms over replicas of a snapshot's mean
velocity over its rms speed (the gas moving as a whole between the walls); dip_depth_first,
dip_z_first the own-frame dip at the earliest stored state (t_first: the first segment's end
of a run in segments, else t_final).
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import stats  # noqa: E402

from granular1d.pipeline.collect import runs_by_case, velocity_snapshots  # noqa: E402
from granular1d.stats.modes import velocity_shape  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402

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
    # every replica's velocities at the end, and at each segment's end where stored
    shape, scaled, own = velocity_shape([velocity_snapshots(s, p) for s, _, p in reps])
    rows.append({"system": system, "case": case, **shape})
    ax.hist(scaled, bins=60, range=(-4, 4), density=True, histtype="stepfilled", alpha=0.6,
            label="replicas pooled")
    ax.hist(own, bins=60, range=(-4, 4), density=True, histtype="step", color="C3", lw=0.8,
            label="each in its own frame")
    ax.plot(grid, stats.norm.pdf(grid), "k--", lw=0.8, label="Gaussian")
    ax.set_title(f"{system} {case}\nexcess kurtosis {shape['excess_kurtosis']:.2f}, "
                 f"BC {shape['bimodality_coefficient']:.2f}", fontsize=8)
    ax.set_xlabel(r"$v / \sqrt{\langle v^2 \rangle}$")
axes[0, 0].set_ylabel(r"probability density [1 / $\sqrt{\langle v^2 \rangle}$]")
axes[0, 0].legend(fontsize=7)
table = pd.DataFrame(rows)
prov = {"runs": [run_summary(a) for _, _, reps in shown for _, a, _ in reps]}
write_table(table, sm.output.csv, sm.output.meta, artifact="velocity_dist", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="velocity_dist", **prov)
print(table.to_string())
