"""Error against cost (rule error_vs_cost): granular1d.convergence.error_vs_cost_table
(its docstring says what each study measures); this script reads runs, writes the table
and draws the figure."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from granular1d.collect import runs_by_case  # noqa: E402
from granular1d.convergence import error_vs_cost_table  # noqa: E402
from granular1d.outputs import run_summary, save_figure, write_table  # noqa: E402

sm = snakemake  # noqa: F821


inputs = {k: runs_by_case(getattr(sm.input, k), sm.config) for k in ("rigid", "soft", "cooling",
                                                           "timestep")}
(rigid,), (soft,), (cooling,) = (list(inputs[k].values()) for k in ("rigid", "soft", "cooling"))
table = error_vs_cost_table(rigid, soft, cooling, inputs["timestep"], sm.params.fit)
print(table.to_string())

fig, axes = plt.subplots(2, 2, figsize=(10, 8), constrained_layout=True)
stat = table[table.study == "statistical"]
for (quantity, g), marker in zip(stat.groupby("quantity", sort=False), "osD"):
    rel = g.err / g.value.abs()
    for ax, x in zip(axes[0], ("sim_time", "cpu_s")):
        line, = ax.loglog(g[x], rel, marker + "-", ms=4, label=quantity)
        ax.loglog(g[x], rel.iloc[-1] * np.sqrt(g[x].iloc[-1] / g[x]), ":",
                  color=line.get_color(), lw=0.8)
for ax, x in zip(axes[0], ("simulated time (all replicas, transient included)",
                           "CPU seconds (runs' engine process time, pro rata)")):
    ax.set_xlabel(x)
    ax.set_ylabel("relative statistical error")
axes[0, 0].set_title("dotted: 1/sqrt(t) through the longest point", fontsize=9)
axes[0, 0].legend(fontsize=7)
step = table[table.study == "time_step"]
drift = step[step.quantity.str.startswith("energy drift")]
ax = axes[1, 0]
ax.errorbar(drift.h, drift.value, yerr=drift.err, fmt="o", label="energy drift")
if (drift.value > 0).all():
    ax.set_xscale("log")
    ax.set_yscale("log")
    ref = drift.iloc[np.argmin(np.abs(drift.h - 0.002))]
    hs = np.geomspace(drift.h.min(), drift.h.max())
    ax.plot(hs, ref.value * (hs / ref.h) ** 2, "k--", lw=0.8, label="h^2")
ax.set_xlabel("h")
ax.set_ylabel("dE/dt per particle (reflecting walls)")
ax.legend(fontsize=8)
for r in drift.itertuples():
    ax.annotate(f"{r.cpu_s_per_unit_time * 1e3:.2g} ms/unit t", (r.h, r.value), fontsize=7,
                textcoords="offset points", xytext=(4, -10))
ax = axes[1, 1]
meanT = step[step.quantity.str.startswith("mean T")]
ax.errorbar(meanT.h, meanT.value, yerr=meanT.err, fmt="o")
ax.set_xscale("log")
ax.set_xlabel("h")
ax.set_ylabel("mean T, stochastic wall (T_wall = 1)")
ax.axhline(1.0, color="k", lw=0.6, ls=":")
prov = {"fidelity": sm.params.fidelity, "fit": sm.params.fit,
        "runs": [run_summary(a) for runs in inputs.values() for reps in runs.values()
                 for _, a, _ in reps],
        "columns_meaning": {
            "avg_time": "simulated time per replica entering the estimate (averaging window, "
                        "or run length)",
            "sim_time": "simulated time of all replicas used, transient included",
            "cpu_s": "CPU seconds of that simulated time (engine process time, pro rata)",
            "err": "statistical error of value (method in err_method)",
            "n_over_tau": "averaging samples / integrated autocorrelation time; blocking "
                          "underestimates the error below ~100"}}
write_table(table, sm.output.csv, sm.output.meta, artifact="error_vs_cost", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="error_vs_cost", **prov)
