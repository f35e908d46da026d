"""Fig. 3: ln T against ln t of soft cooling with the least-squares line in its window."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.stats.analysis import mean_curve  # noqa: E402
from granular1d.pipeline.collect import cooling_curves, runs_by_case  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure  # noqa: E402

sm = snakemake  # noqa: F821
runs = runs_by_case(sm.input.runs, sm.config)[sm.params.case]
row = pd.read_csv(sm.input.table2).set_index("case").loc[sm.params.case]
curves = cooling_curves(runs)
t, T = mean_curve(curves)

# Replica band: the standard error of ln T over the replicas, on the mean curve's grid.
lnT_reps = np.array([np.interp(np.log(t), np.log(tt), np.log(TT)) for tt, TT in curves])
band = lnT_reps.std(axis=0, ddof=1) / np.sqrt(len(curves)) if len(curves) > 1 else 0 * t

fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
ax.fill_between(np.log(t), np.log(T) - band, np.log(T) + band, color="C0", alpha=0.3, lw=0)
ax.plot(np.log(t), np.log(T), lw=1, label=f"mean of {len(curves)} replicas (band: s.e.)")
if np.isfinite(row.alpha):
    inside = (t >= row.fit_t_min) & (t <= row.fit_t_max)
    lnT0 = np.mean(np.log(T[inside]) + row.alpha * np.log(t[inside]))
    lt = np.log(t[inside])
    ax.plot(lt, lnT0 - row.alpha * lt, "k--",
            label=rf"fit: $\alpha$ = {row.alpha:.3f} $\pm$ {row.alpha_err:.3f}")
    ax.axvspan(np.log(row.fit_t_min), np.log(row.fit_t_max), color="0.9", zorder=0,
               label=f"fit window gamma t = {row.fit_gt_min:.3g}-{row.fit_gt_max:.3g}")
else:
    ax.text(0.5, 0.5, "no flat fit window found", transform=ax.transAxes, ha="center")
ax.set_xlabel(r"ln t  (t in $\sigma\sqrt{m/\epsilon}$)")
ax.set_ylabel(r"ln T  (T in $\epsilon/k_B$)")
ax.set_title(f"Soft cooling, N = {runs[0][2]['N']}, rho = {row.rho}, gamma = {row.gamma}"
             f" (paper alpha = {row.paper_alpha})", fontsize=10)
ax.legend(fontsize=8)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="fig3", alpha=float(row.alpha),
            alpha_err=float(row.alpha_err), window=[float(row.fit_t_min), float(row.fit_t_max)],
            runs=[run_summary(a) for _, a, _ in runs])
