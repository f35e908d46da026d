"""Collapse onset of the freely cooling rigid gas against N: onset.csv (a row per point),
onset_nmin.csv (the N where the collapsed fraction crosses 1/2, per detector tolerance and
cut time) and the figure, beside the paper's quoted N_min for e = 0.005 (config/paper.yaml).

Per point of the space (N, collapse_tol; granular1d.paper.onset.onset_table): the fraction of
replicas in which the engine detects inelastic collapse before t_end, with its
Clopper-Pearson 68 % interval (scipy), and the collapse times of those that did (median,
range; also in units of the Haff time 1 / C, C = granular1d.paper.cooling.haff_rate, rho = N / L).
The detector's tolerance is a column of the space: a collapse found at the same time with a
tolerance 1e4 times smaller (where the collision-rate backstop fires instead) is not an
artefact of it.
onset_nmin.csv: granular1d.paper.onset (logistic fit in ln N, its 68 % interval, the model-free
bracket, McNamara & Young's formula ln(2/e) / (2e)); the row with is_t_end and the
largest tolerance is the N_min estimate.
"""
import json
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.paper.onset import nmin_table, onset_summary, onset_table  # noqa: E402
from granular1d.pipeline.outputs import save_figure, write_table  # noqa: E402

sm = snakemake  # noqa: F821
docs = [json.loads(open(path).read()) for path in sm.input.runs]
points = [(d["params"], d["replicas"]) for d in docs]
table = onset_table(points, sm.params.N_min)
times = [(p["N"], p["collapse_tol"], r["t"]) for p, reps in points for r in reps
         if r["collapsed"]]
nmin = pd.DataFrame(nmin_table(points, sm.params.N_min))
onset = onset_summary(table, nmin, sm.params.N_min)
prov = {"artifact": "onset", "fidelity": sm.params.fidelity, "onset": onset,
        "points": [{"point": d["point"], "base_seed": d["base_seed"],
                    "git_commit": d["git_commit"], "package_version": d["package_version"]}
                   for d in docs]}
write_table(table, sm.output.csv, sm.output.meta, **prov)
write_table(nmin, sm.output.nmin_csv, sm.output.nmin_meta, **prov,
            column_meanings={"t_cut": "fractions count collapses at t <= t_cut (same runs)",
                     "N_half": "N where the logistic fit in ln N crosses 1/2 (NaN: undefined)",
                     "N_half_lo": "68 % interval (delta method)", "N_half_hi": "68 % interval",
                     "bracket_lo": "largest N whose 68 % Clopper-Pearson interval is below 1/2",
                     "bracket_hi": "smallest N whose interval is above 1/2",
                     "mcnamara_young_N": "ln(2/e) / (2e): the formula behind the quoted N_min"})
print(table.to_string())
print(nmin.to_string())
print(onset)

fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
for (tol, group), marker in zip(table.groupby("collapse_tol", sort=False), "os^"):
    ax0.errorbar(group.N, group.fraction, marker=marker, capsize=2, lw=0.8,
                 yerr=[group.fraction - group.fraction_lo, group.fraction_hi - group.fraction],
                 label=f"detector tolerance {tol:g}")
    pts = [(N, t) for N, tl, t in times if tl == tol]
    if pts:
        ax1.plot(*zip(*pts), marker, ms=3, alpha=0.6, label=f"tolerance {tol:g}")
# the same runs before earlier times (default tolerance): the crossing moves with t
early = nmin[(nmin.collapse_tol == nmin.collapse_tol.max()) & ~nmin.is_t_end]
for shade, row in zip(np.linspace(0.8, 0.4, len(early)), early.itertuples()):
    N = np.array(row.N_values.split(), dtype=float)
    frac = np.array(row.n_collapsed.split(), dtype=float) / np.array(row.n_replicas.split(),
                                                                      dtype=float)
    ax0.plot(N, frac, color=str(shade), lw=0.8, marker=".",
             label=f"before t = {row.t_cut:.0e}: 1/2 at "
                   + (f"{row.N_half:.0f}" if np.isfinite(row.N_half) else "n/a"))
if np.isfinite(onset["N_half"]):
    ax0.axvspan(onset["N_half_lo"], onset["N_half_hi"], color="C1", alpha=0.2, lw=0,
                label=f"fraction 1/2 at N = {onset['N_half']:.0f} "
                      f"[{onset['N_half_lo']:.0f}, {onset['N_half_hi']:.0f}]")
for ax in (ax0, ax1):
    ax.axvline(sm.params.N_min, color="k", ls="--", lw=0.8,
               label=f"paper: N_min = {sm.params.N_min}")
    ax.set_xscale("log")
    ax.set_xlabel("N")
ax0.set_ylabel(f"fraction collapsed before t = {onset['t_end']:g}")
ax0.legend(fontsize=7)
ax1.axhline(onset["t_end"], color="0.5", lw=0.8, label="t_end (no collapse above)")
ax1.set_yscale("log")
ax1.set_ylabel("time of collapse")
ax1.legend(fontsize=7)
fig.suptitle(f"Collapse onset of the cooling rigid gas, e = {table.e.iloc[0]} "
             f"({sm.params.fidelity} fidelity, {int(table.n_replicas.iloc[0])} replicas "
             "per point)", fontsize=10)
save_figure(fig, sm.output.png, sm.output.pdf, **prov)
