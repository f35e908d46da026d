"""Fig. 4 and fig4.csv (rule fig4): the rigid inelastic gas, N = 100: (a) e = 0.005
reflecting walls, (b) e = 0.005 stochastic wall, (c) e = 1e-7 stochastic wall, and the
text's variant (as c, evenly spaced start with only the left-most particle moving).
The statistics and verdict rules are granular1d.paper.clump's; this script reads runs, writes
the table and draws the figure."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import signal  # noqa: E402

from granular1d.paper.clump import RULES, fig4_table  # noqa: E402
from granular1d.pipeline.collect import runs_by_case  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402

sm = snakemake  # noqa: F821
PANELS = dict(sm.params.panels)  # panel -> case
PAPER = sm.params.paper
runs = runs_by_case(sm.input.runs, sm.config)
table, stats = fig4_table(runs, PANELS, PAPER)
variant = stats["variant"]
ratio, ratio_err = table.set_index("panel").loc["variant", ["osc_ratio_to_c", "osc_ratio_err"]]
provenance = {"artifact": "fig4", "fidelity": sm.params.fidelity, "rules": RULES,
              "panels": PANELS,
              "runs": [run_summary(a) for reps in runs.values() for _, a, _ in reps]}
write_table(table, sm.output.csv, sm.output.meta, **provenance)
print(table.to_string())

# Figure: <x>(t) of the first replica per panel; a close look and the spectra of (c) and
# the variant; the density profiles; T(t).
fig, axes = plt.subplots(2, 4, figsize=(15, 6.8), constrained_layout=True)
titles = {"a": "(a) e = 0.005, reflecting walls", "b": "(b) e = 0.005, stochastic wall",
          "c": "(c) e = 1e-7, stochastic wall", "variant": "variant: as (c), one moving at t = 0"}
colors = {"a": "C0", "b": "C3", "c": "C2", "variant": "C1", "variant_e0.005": "C4",
          "variant_e1e-5": "C5"}


def replica_band(reps, key, edges):
    """Bin means of series[key] per replica over t-bins `edges`: (centres, replica mean,
    its standard error) (zero error with one replica; NaN in bins without samples)."""
    rows = []
    for s, _, _ in reps:
        idx = np.clip(np.searchsorted(edges, s["t"], side="right") - 1, 0, edges.size - 2)
        cnt = np.bincount(idx, minlength=edges.size - 1)
        total = np.bincount(idx, weights=s[key], minlength=edges.size - 1)
        rows.append(np.where(cnt > 0, total / np.maximum(cnt, 1), np.nan))
    rows = np.array(rows)
    err = rows.std(axis=0, ddof=1) / np.sqrt(len(rows)) if len(rows) > 1 else 0 * rows[0]
    return 0.5 * (edges[1:] + edges[:-1]), rows.mean(axis=0), err


for ax, (panel, case) in zip(axes[0], PANELS.items()):
    reps = runs[case]
    series = reps[0][0]
    ax.plot(series["t"], series["com"], lw=0.3, color=colors[panel], rasterized=True,
            label="replica 0")
    tb, mean, err = replica_band(reps, "com", np.linspace(0, series["t"][-1], 401))
    ax.fill_between(tb, mean - err, mean + err, color="k", alpha=0.3, lw=0)
    ax.plot(tb, mean, color="k", lw=0.6,
            label=f"mean of {len(reps)} replicas (bins of {tb[1] - tb[0]:.3g}; band: s.e.)")
    ax.axvspan(reps[0][2]["t_eq"], series["t"][-1], color="0.93", zorder=0)
    ax.set_ylim(-0.5, 0.5)
    ax.set_title(f"{titles[panel]}\nverdict: {table.verdict[table.panel == panel].iloc[0]}",
                 fontsize=9)
    ax.set_xlabel(r"t / $t_0$")
    ax.legend(fontsize=6, loc="lower right")
axes[0, 0].set_ylabel(r"$\langle x \rangle$ / L")

ax = axes[1, 0]
for panel in ("c", "variant"):
    series = runs[PANELS[panel]][0][0]
    near_end = series["t"] >= series["t"][-1] - 20.0
    ax.plot(series["t"][near_end], series["com"][near_end], lw=0.8, color=colors[panel],
            label=f"{panel}: rms {stats[panel]['com_rms']:.4f}")
ax.set_xlabel(r"t / $t_0$ (last 20 time units, replica 0)")
ax.set_ylabel(r"$\langle x \rangle$ / L")
ax.set_title(f"rms ratio variant / c = {ratio:.3f} +- {ratio_err:.3f}", fontsize=9)
ax.legend(fontsize=7)

ax = axes[1, 1]
for panel in ("c", "variant"):
    spectra = []
    for series, _, params in runs[PANELS[panel]]:
        keep = series["t"] >= params["t_eq"]
        dt = series["t"][1] - series["t"][0]
        f, psd = signal.welch(series["com"][keep] - series["com"][keep].mean(), fs=1.0 / dt,
                              nperseg=min(4096, keep.sum()))
        spectra.append(psd)
    ax.loglog(f[1:], np.mean(spectra, axis=0)[1:], lw=0.8, color=colors[panel],
              label=f"{panel}: mean-crossing period {stats[panel]['period']:.2f}")
    ax.axvline(1.0 / stats[panel]["period"], color=colors[panel], ls=":", lw=0.8)
paper_period = PAPER["variant_period_collision_times"] * variant["t_coll"]
ax.axvline(1.0 / paper_period, color="k", ls="--", lw=0.8,
           label=f"paper: {PAPER['variant_period_collision_times']:g} collision times of the "
                 f"variant ({paper_period:.2f})")
ax.set_xlabel(r"frequency [1 / $t_0$]")
ax.set_ylabel(r"PSD of $\langle x \rangle$ [$L^2 t_0$] (Welch, replica mean)")
ax.legend(fontsize=6)

ax = axes[1, 2]
for panel, case in PANELS.items():
    profiles = np.array([s["profile_density"] for s, _, _ in runs[case]])
    profile = profiles.mean(axis=0)
    x = runs[case][0][0]["profile_x"]
    ax.step(x, profile, where="mid", color=colors[panel], lw=0.9, label=panel)
    if len(profiles) > 1:
        err = profiles.std(axis=0, ddof=1) / np.sqrt(len(profiles))
        ax.fill_between(x, np.maximum(profile - err, profile * 1e-3), profile + err,
                        step="mid", color=colors[panel], alpha=0.25, lw=0)
ax.axvspan(0.4, 0.5, color="0.93", zorder=0)
ax.set_yscale("log")
ax.set_xlabel("X / L")
ax.set_ylabel(r"$\rho(X) / \bar\rho$ ($t \geq t_{eq}$; band: replica s.e.)")
ax.legend(fontsize=7)

ax = axes[1, 3]
for panel, case in PANELS.items():
    series = runs[case][0][0]
    tb, mean, err = replica_band(runs[case], "T", np.geomspace(series["t"][1],
                                                               series["t"][-1], 201))
    ax.fill_between(tb, np.maximum(mean - err, mean * 1e-3), mean + err, color=colors[panel],
                    alpha=0.3, lw=0)
    ax.loglog(tb, mean, lw=0.8, color=colors[panel],
              label=f"{panel}: mean of {len(runs[case])} (band: s.e.)")
ax.set_xlabel(r"t / $t_0$")
ax.set_ylabel(r"T / $T_{wall}$")
ax.legend(fontsize=7)
fig.suptitle(f"Fig. 4: rigid inelastic gas, N = {runs[PANELS['a']][0][2]['N']} "
             f"({sm.params.fidelity} fidelity, replica 0 in the top row)", fontsize=10)
save_figure(fig, sm.output.png, sm.output.pdf, **provenance,
            table=table[["panel", "com_mean", "com_err", "frac_right", "verdict"]]
            .to_dict("records"))
