"""Table II on its master curve (rule table2_master): per density, the local slope
-d ln T / d ln t against gamma t from every gamma together, and every gamma t at which
it crosses each of the paper's alphas.

Analysis in granular1d.paper.windows: each replica's local slope
(``granular1d.stats.fit.local_slope``, the local_slope figure's half-decade smoothing) on a
common grid of gamma t; the master curve (curve "all") the mean over every replica of every
gamma covering a grid point, with the Student-t 68 % half-width of that mean as its band, and
each gamma's own curve beside it (``master_slope``). Crossings (``crossings``): every sign
change of slope - alpha, the error of ln gamma t by the delta method (band / steepness). When
a curve never reaches an alpha: "never", with its largest slope and where.

Why no fit window reaches above the curve: the least-squares slope of ln T on ln t over any
window is a positively weighted mean of the local slope inside it (``windows.
secant_weights``), so it cannot exceed the curve's peak; `max_window_alpha` is the largest
least-squares alpha over every window of at least half a decade of each gamma's
replica-mean curve, shown beside the peak.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.stats.analysis import mean_curve  # noqa: E402
from granular1d.pipeline.collect import cooling_curves, runs_by_case  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402
from granular1d.paper.windows import crossings, master_slope, max_window_alpha  # noqa: E402

sm = snakemake  # noqa: F821
runs = runs_by_case(sm.input.runs, sm.config)
by_rho = {}
for case, reps in runs.items():
    p = reps[0][2]
    by_rho.setdefault(p["rho"], {})[p["gamma"]] = cooling_curves(reps)

curves, cross_rows = [], []
densities = sorted(by_rho)
fig, axes = plt.subplots(1, len(densities), figsize=(11, 4.2), sharey=True,
                         constrained_layout=True, squeeze=False)
for ax, rho in zip(axes[0], densities):
    cases = by_rho[rho]
    m = master_slope(cases).assign(rho=rho)
    curves.append(m)
    windows = {g: max_window_alpha(*mean_curve(c)) for g, c in cases.items()}
    best = max(windows.items(), key=lambda kv: kv[1]["alpha"])
    for g in sorted(cases):
        own = m[m.curve == f"gamma={g:g}"]
        ax.plot(own.gamma_t, own.slope, lw=0.8, label=f"gamma = {g:g}")
    allc = m[m.curve == "all"]
    ax.fill_between(allc.gamma_t, allc.slope - allc.slope_err, allc.slope + allc.slope_err,
                    color="k", alpha=0.25, lw=0, label="all gamma: 68 % band")
    for ref in sm.params.paper:
        if ref["rho"] != rho:
            continue
        alpha = ref["alpha"]
        ax.axhline(alpha, color="r", ls=":" if ref["gamma"] < 0.01 else "--", lw=0.8,
                   label=f"paper, gamma = {ref['gamma']:g}: {alpha}")
        for curve in ("all", f"gamma={ref['gamma']:g}"):
            c = m[m.curve == curve]
            k = int(np.nanargmax(c.slope.to_numpy()))
            base = {"rho": rho, "paper_gamma": ref["gamma"], "paper_alpha": alpha,
                    "curve": curve, "curve_max": float(c.slope.iloc[k]),
                    "curve_max_err": float(c.slope_err.iloc[k]),
                    "gt_at_max": float(c.gamma_t.iloc[k]),
                    "gt_covered_min": float(c.gamma_t.min()),
                    "gt_covered_max": float(c.gamma_t.max()),
                    "max_window_alpha": best[1]["alpha"], "max_window_gamma": best[0],
                    "max_window_gt": f"[{best[0] * best[1]['t_min']:.3g}, "
                                     f"{best[0] * best[1]['t_max']:.3g}]",
                    "window_can_reach": bool(best[1]["alpha"] >= alpha)}
            hits = crossings(c.gamma_t, c.slope, c.slope_err, alpha)
            if not hits:
                cross_rows.append({**base, "crossing": 0, "reached": False,
                                   "gt_cross": np.nan, "gt_cross_err": np.nan,
                                   "ln_gt_err": np.nan, "direction": "",
                                   "reads": f"never, max {base['curve_max']:.3f} +- "
                                            f"{base['curve_max_err']:.3f} at gamma t = "
                                            f"{base['gt_at_max']:.3g}"})
            for i, h in enumerate(hits, 1):
                cross_rows.append({**base, "crossing": i, "reached": True, **h,
                                   "reads": f"{h['direction']} through {alpha} at gamma t = "
                                            f"{h['gt_cross']:.3g} +- {h['gt_cross_err']:.2g}"})
                if curve == "all":
                    ax.errorbar(h["gt_cross"], alpha,
                                xerr=[[h["gt_cross"] * (1 - np.exp(-h["ln_gt_err"]))],
                                      [h["gt_cross"] * (np.exp(h["ln_gt_err"]) - 1)]],
                                fmt="ro", ms=4, capsize=2)
    ax.set_xscale("log")
    ax.set_xlabel(r"$\gamma t$ (t in units of $\sigma\sqrt{m/\epsilon}$)")
    ax.set_title(f"rho = {rho}: largest fit-window alpha {best[1]['alpha']:.3f} "
                 f"(gamma = {best[0]:g})", fontsize=9)
    ax.legend(fontsize=6)
axes[0, 0].set_ylabel(r"local slope $-d\ln T / d\ln t$")
fig.suptitle("Table II on its master curve: local slope of every gamma, band over all "
             f"replicas ({sm.params.fidelity})", fontsize=9)

master = pd.concat(curves, ignore_index=True)
master = master[["rho"] + [c for c in master.columns if c != "rho"]]
cross = pd.DataFrame(cross_rows)
prov = {"runs": [run_summary(a) for reps in runs.values() for _, a, _ in reps],
        "fidelity": sm.params.fidelity,
        "method": "granular1d.paper.windows.master_slope / crossings; band: Student-t 68 % "
                  "half-width of the mean over replicas; crossing error: delta method",
        "window_bound": "a least-squares slope of ln T on ln t over any window is a "
                        "positively weighted mean of the local slope in it "
                        "(granular1d.paper.windows.secant_weights): no window exceeds the peak"}
write_table(master, sm.output.master, sm.output.master_meta, artifact="table2_master", **prov)
write_table(cross, sm.output.crossings, sm.output.crossings_meta, artifact="table2_crossings",
            **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="table2_master", **prov)
print(cross.to_string())
