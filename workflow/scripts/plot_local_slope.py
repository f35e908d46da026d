"""Local slope -d ln T / d ln t against gamma t, both densities, all gammas (soft cooling).

The honest picture behind Table II: where the slope is not flat, alpha depends on the
window; the paper's four values are drawn as horizontal lines.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from granular1d.stats.analysis import mean_curve  # noqa: E402
from granular1d.pipeline.collect import cooling_curves, runs_by_case  # noqa: E402
from granular1d.stats.fit import local_slope  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure  # noqa: E402

sm = snakemake  # noqa: F821
runs = runs_by_case(sm.input.runs, sm.config)
densities = sorted({reps[0][2]["rho"] for reps in runs.values()})
fig, axes = plt.subplots(1, len(densities), figsize=(10, 4), sharey=True,
                         constrained_layout=True, squeeze=False)
for ax, rho in zip(axes[0], densities):
    for case, reps in sorted(runs.items(), key=lambda kv: kv[1][0][2]["gamma"]):
        p = reps[0][2]
        if p["rho"] != rho:
            continue
        curves = cooling_curves(reps)
        t, T = mean_curve(curves)
        tc, s, se = local_slope(t, T, return_err=True)
        gt = p["gamma"] * tc
        line, = ax.plot(gt, s, label=f"gamma = {p['gamma']}")
        ax.fill_between(gt, s - se, s + se, color=line.get_color(), alpha=0.2, lw=0)
        # The smoothing window (half a decade, symmetric) reaches the run's end at the
        # last slope: beyond it no slope; the dotted stretch runs on to the run's end.
        gt_end = p["gamma"] * min(float(np.max(c[0])) for c in curves)
        ax.plot([gt[-1], gt_end], [s[-1], s[-1]], ":", color=line.get_color(), lw=1)
        ax.plot(gt[-1], s[-1], "|", color=line.get_color(), ms=10, mew=1.5)
        ax.plot(gt_end, s[-1], ">", color=line.get_color(), ms=4)
    for row in sm.params.paper:
        if row["rho"] == rho:
            kind = "weak" if row["gamma"] < 0.01 else "strong"
            ax.axhline(row["alpha"], color="k", ls=":" if kind == "weak" else "--", lw=0.8,
                       label=f"paper {kind}: {row['alpha']}")
    ax.axhline(2.0, color="0.5", lw=0.5)
    ax.plot([], [], "k|:", ms=10, label="| smoothing reaches the run's end; > run's end")
    ax.set_xscale("log")
    ax.set_xlabel(r"$\gamma t$ (dimensionless; $t$ in $\sigma\sqrt{m/\epsilon}$)")
    ax.set_title(f"rho = {rho}", fontsize=10)
    ax.legend(fontsize=7)
axes[0, 0].set_ylabel(r"local slope $-d\ln T / d\ln t$ (dimensionless)")
save_figure(fig, sm.output.png, sm.output.pdf, artifact="local_slope",
            runs=[run_summary(a) for reps in runs.values() for _, a, _ in reps])
