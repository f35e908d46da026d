"""Eq. (17) check: rigid cooling T(t) = T0 / (1 + C t)^2 against C = 2 e rho U0 and the Haff
rate. The fits are granular1d.paper.cooling.eq17_table's; this script reads the runs, writes the
table and draws the replica-mean curves beside both laws."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from granular1d.stats.analysis import mean_curve  # noqa: E402
from granular1d.pipeline.collect import cooling_curves, runs_by_case  # noqa: E402
from granular1d.paper.cooling import eq17_table  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402

sm = snakemake  # noqa: F821
runs = runs_by_case(sm.input.runs, sm.config)
table = eq17_table(runs, sm.params.fit)

fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
for row in table.itertuples():
    reps = runs[row.case]
    T0 = reps[0][2]["T0"]
    curves = cooling_curves(reps)
    t, T = mean_curve(curves)
    line, = ax.loglog(t, T, lw=1, label=f"N = {row.N}: simulation ({row.n_replicas} replicas, "
                      "band: s.e.)")
    if len(curves) > 1:  # replica band: standard error of the mean T at each sample
        Ts = np.array([np.interp(t, tt, TT) for tt, TT in curves])
        err = Ts.std(axis=0, ddof=1) / np.sqrt(len(curves))
        ax.fill_between(t, T - err, T + err, color=line.get_color(), alpha=0.3, lw=0)
    ax.loglog(t, T0 / (1 + row.C_eq17 * t) ** 2, ls="--", color=line.get_color(), lw=0.8,
              label=f"N = {row.N}: Eq. (17), C = {row.C_eq17:.3g}")
    ax.loglog(t, T0 / (1 + row.C_haff * t) ** 2, ls=":", color=line.get_color(), lw=0.8,
              label=f"N = {row.N}: Haff, C = {row.C_haff:.3g}")
ax.set_xlabel(r"t / $t_0$")
ax.set_ylabel(r"T / $T_{wall}$")
ax.set_title(f"Rigid cooling, e = {table.e.iloc[0]}, reflecting walls", fontsize=10)
ax.legend(fontsize=7)
prov = {"runs": [run_summary(a) for reps in runs.values() for _, a, _ in reps],
        "fidelity": sm.params.fidelity}
write_table(table, sm.output.csv, sm.output.meta, artifact="eq17", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="eq17", **prov)
print(table.to_string())
