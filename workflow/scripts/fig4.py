"""Fig. 4 and fig4.csv: centre of mass, density profile and temperature of the rigid
inelastic gas, N = 100: (a) e = 0.005 reflecting walls, (b) e = 0.005 stochastic wall,
(c) e = 1e-7 stochastic wall, and the text's variant (as c, evenly spaced start with only
the left-most particle moving).

Per replica, over the averaging window t >= t_eq (the scene sets t_eq = t_end / 2):
  com_mean   time average of <x>(t); com_rms its rms fluctuation about that average;
  frac_right fraction of the particles in the right-most tenth of the box (X/L > 0.4),
             from the time-averaged density profile (uniform gas: 0.1);
  T_mean     time average of T = (1/N) sum v^2;
  tenths     fraction of the particles in each tenth of the box (uniform: 0.1 each);
  period     mean-crossing period of <x>(t): 2 x window / number of crossings of its mean
             (given for (c) and the variant, whose oscillations the text compares);
  t_coll     mean time between two collisions of one particle, N t_end / (2 collisions).
  drift      com_mean over the first half of the window minus that over the second half.
Every value is the mean over independent replicas with the replica standard error
(ddof = 1); steady = |drift| <= 3 standard errors (a drift test on the two half-window
means). MSER is not used here: the clump of (b) breaks up now and then (<x> dips to
~0.3 for a few time units, ~1/40 of the time) and MSER then puts the end of the
"transient" after the last dip, beyond half of the run, although <x> reached its level by
t ~ 300.

Rules of the verdicts (stated in the provenance as well):
  clump:   frac_right >= 0.5 (the majority of the particles in the right-most tenth,
           five times its uniform share); otherwise "no clump";
  uniform: every tenth's fraction within 3 x max(its standard error, sqrt(0.09 / (N R)))
           of 0.1. The second term is the spread of the replica mean of R uniform
           snapshots (binomial, p = 0.1), which bounds that of time averages of a uniform
           gas: it guards against a small or zero replica spread (frozen cooling state,
           lattice start whose replicas agree) calling a chance deviation significant;
  larger oscillation (variant row): osc_ratio = com_rms(variant) / com_rms(c) exceeds 1
           by more than 3 standard errors of the ratio.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import signal  # noqa: E402

from granular1d.analysis import replica_mean  # noqa: E402
from granular1d.collect import runs_by_case, wall_seconds  # noqa: E402
from granular1d.outputs import run_summary, save_figure, write_table  # noqa: E402

sm = snakemake  # noqa: F821
PANELS = dict(sm.params.panels)  # panel -> case
PAPER = sm.params.paper
CLUMP_FRACTION = 0.5
N_SIGMA = 3.0
RULES = {
    "clump": f"frac_right >= {CLUMP_FRACTION} (majority in the right-most tenth)",
    "uniform": f"every tenth's fraction within {N_SIGMA} x max(err, sqrt(0.09 / (N R))) of 0.1",
    "larger_oscillation": f"com_rms(variant) / com_rms(c) - 1 > {N_SIGMA} err of the ratio",
    "steady": f"|drift| <= {N_SIGMA} err: replica-mean <x> over the two halves of the window",
    "errors": "replica standard error (ddof = 1) of per-replica time averages over t >= t_eq",
}
runs = runs_by_case(sm.input.runs, sm.config)


def crossing_period(t, x):
    """2 x duration / number of crossings of the mean (a triangle wave: its period)."""
    above = x > x.mean()
    n = np.count_nonzero(above[1:] != above[:-1])
    return 2.0 * (t[-1] - t[0]) / n if n else np.nan


def replica_values(series, attrs, params):
    t, com = series["t"], series["com"]
    keep = t >= params["t_eq"]
    mid = 0.5 * (params["t_eq"] + params["t_end"])
    right = series["profile_x"] > 0.4
    counts = series["profile_counts"]
    tenths = counts.reshape(10, -1).sum(axis=1) / counts.sum()
    return {
        "com_mean": com[keep].mean(),
        "com_rms": com[keep].std(),
        "frac_right": counts[right].sum() / counts.sum(),
        "T_mean": series["T"][keep].mean(),
        "period": crossing_period(t[keep], com[keep]),
        "t_coll": params["N"] * params["t_end"] / (2.0 * attrs["count_collisions"]),
        "drift": com[keep & (t < mid)].mean() - com[t >= mid].mean(),
        **{f"tenth{k}": tenths[k] for k in range(10)},
    }


def summary(case):
    reps = runs[case]
    values = pd.DataFrame([replica_values(*rep) for rep in reps])
    out = {}
    for name in ("com_mean", "com_rms", "frac_right", "T_mean", "period", "t_coll", "drift",
                 *(f"tenth{k}" for k in range(10))):
        out[name], out[f"{name}_err"], _ = replica_mean(values[name])
    return out


rows = []
stats = {panel: summary(case) for panel, case in PANELS.items()}
for panel, case in PANELS.items():
    s, params = stats[panel], runs[case][0][2]
    clump = s["frac_right"] >= CLUMP_FRACTION
    deviation = np.array([abs(s[f"tenth{k}"] - 0.1) for k in range(10)])
    snapshot_sd = np.sqrt(0.09 / (params["N"] * len(runs[case])))
    tolerance = N_SIGMA * np.array([max(s[f"tenth{k}_err"], snapshot_sd) for k in range(10)])
    uniform = bool(np.all(deviation <= tolerance))
    oscillating = panel in ("c", "variant")
    row = {
        "panel": panel, "case": case, "e": params["e"], "thermostat": params["thermostat"],
        "init": params["init"],
        "com_mean": s["com_mean"], "com_err": s["com_mean_err"],
        "frac_right": s["frac_right"], "frac_right_err": s["frac_right_err"],
        "T": s["T_mean"], "T_err": s["T_mean_err"],
        "verdict": "clump" if clump else "no clump",
        "paper_verdict": "clump" if PAPER[case]["clump"] else "no clump",
        "uniform": uniform, "max_tenth_deviation": float(deviation.max()),
        "com_rms": s["com_rms"], "com_rms_err": s["com_rms_err"],
        "period": s["period"] if oscillating else np.nan,
        "period_err": s["period_err"] if oscillating else np.nan,
        "collision_time": s["t_coll"],
        "period_in_collision_times": s["period"] / s["t_coll"] if oscillating else np.nan,
        "osc_ratio_to_c": np.nan, "osc_ratio_err": np.nan, "larger_oscillation": "",
        "paper_period_in_collision_times": np.nan,
        "t_avg_start": params["t_eq"], "t_end": params["t_end"],
        "drift": s["drift"], "drift_err": s["drift_err"],
        "steady": bool(abs(s["drift"]) <= N_SIGMA * s["drift_err"]),
        "collapse": params["collapse"], "n_replicas": len(runs[case]),
        "wall_s": wall_seconds(runs[case]), "paper_reads": PAPER[case]["reads"],
    }
    row["agrees"] = row["verdict"] == row["paper_verdict"]
    rows.append(row)
table = pd.DataFrame(rows)
variant, c = stats["variant"], stats["c"]
ratio = variant["com_rms"] / c["com_rms"]
ratio_err = ratio * np.hypot(variant["com_rms_err"] / variant["com_rms"],
                             c["com_rms_err"] / c["com_rms"])
vi = table.index[table.panel == "variant"][0]
table.loc[vi, ["osc_ratio_to_c", "osc_ratio_err"]] = ratio, ratio_err
table.loc[vi, "larger_oscillation"] = "yes" if ratio - 1 > N_SIGMA * ratio_err else "no"
table.loc[vi, "paper_period_in_collision_times"] = PAPER["variant_period_collision_times"]
table = table[["panel", "case", "e", "thermostat", "init", "com_mean", "com_err", "frac_right",
               "frac_right_err", "T", "T_err", "verdict", "paper_verdict", "agrees"]
              + [col for col in table.columns if col not in {
                  "panel", "case", "e", "thermostat", "init", "com_mean", "com_err",
                  "frac_right", "frac_right_err", "T", "T_err", "verdict", "paper_verdict",
                  "agrees"}]]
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
colors = {"a": "C0", "b": "C3", "c": "C2", "variant": "C1"}
for ax, (panel, case) in zip(axes[0], PANELS.items()):
    series = runs[case][0][0]
    ax.plot(series["t"], series["com"], lw=0.3, color=colors[panel], rasterized=True)
    ax.axvspan(runs[case][0][2]["t_eq"], series["t"][-1], color="0.93", zorder=0)
    ax.set_ylim(-0.5, 0.5)
    ax.set_title(f"{titles[panel]}\nverdict: {table.verdict[table.panel == panel].iloc[0]}",
                 fontsize=9)
    ax.set_xlabel("t")
axes[0, 0].set_ylabel(r"$\langle x \rangle$")

ax = axes[1, 0]
for panel in ("c", "variant"):
    series = runs[PANELS[panel]][0][0]
    near_end = series["t"] >= series["t"][-1] - 20.0
    ax.plot(series["t"][near_end], series["com"][near_end], lw=0.8, color=colors[panel],
            label=f"{panel}: rms {stats[panel]['com_rms']:.4f}")
ax.set_xlabel("t (last 20 time units)")
ax.set_ylabel(r"$\langle x \rangle$")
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
           label=f"paper: 16 collision times of the variant ({paper_period:.2f})")
ax.set_xlabel("frequency")
ax.set_ylabel(r"PSD of $\langle x \rangle$ (Welch, replica mean)")
ax.legend(fontsize=6)

ax = axes[1, 2]
for panel, case in PANELS.items():
    profile = np.mean([s["profile_density"] for s, _, _ in runs[case]], axis=0)
    ax.step(runs[case][0][0]["profile_x"], profile, where="mid", color=colors[panel],
            lw=0.9, label=panel)
ax.axvspan(0.4, 0.5, color="0.93", zorder=0)
ax.set_yscale("log")
ax.set_xlabel("X / L")
ax.set_ylabel(r"$\rho(X) / \bar\rho$ ($t \geq t_{eq}$)")
ax.legend(fontsize=7)

ax = axes[1, 3]
for panel, case in PANELS.items():
    series = runs[case][0][0]
    ax.loglog(series["t"][1:], series["T"][1:], lw=0.6, color=colors[panel], label=panel,
              rasterized=True)
ax.set_xlabel("t")
ax.set_ylabel("T")
ax.legend(fontsize=7)
fig.suptitle(f"Fig. 4: rigid inelastic gas, N = {runs[PANELS['a']][0][2]['N']} "
             f"({sm.params.fidelity} fidelity, replica 0 in the top row)", fontsize=10)
save_figure(fig, sm.output.png, sm.output.pdf, **provenance,
            table=table[["panel", "com_mean", "com_err", "frac_right", "verdict"]]
            .to_dict("records"))
