"""Error against cost (rule error_vs_cost): granular1d.paper.claim_errors (its docstring says how
each claim is rebuilt and measured) and granular1d.stats.convergence; this script reads runs,
writes the three tables and draws the two figures."""
import sys
import textwrap

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.paper import claim_errors as ce  # noqa: E402
from granular1d.pipeline.collect import runs_by_case  # noqa: E402
from granular1d.stats.convergence import timestep_rows  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402

sm = snakemake  # noqa: F821
RIGID_T = r"$L\sqrt{m/k_BT_{wall}}$"
SOFT_T = r"$\sigma\sqrt{m/\epsilon}$"

names = ("table1_rigid", "table1_soft", "fig2", "cooling_rigid", "cooling_soft", "fig5",
         "timestep", "timestep_cooling", "timestep_fig5")
runs = {k: runs_by_case(getattr(sm.input, k), sm.config) for k in names}
table2 = pd.read_csv(sm.input.table2)

claims = (ce.table1_claims(runs["table1_rigid"], runs["table1_soft"],
                           sm.params.soft_average_steps)
          + ce.fig2_claims(runs["fig2"])
          + ce.eq17_claims(runs["cooling_rigid"], sm.params.eq17_fit)
          + ce.table2_claims(runs["cooling_soft"], table2, sm.params.paper_table2)
          + ce.fig5_claims(runs["fig5"], sm.params.fig5_rule)
          + ce.energy_loading_claims(runs["fig5"], sm.params.fig5_rule))
fits, levels = ce.fit_rows(claims)
levels.insert(0, "study", "statistical")
table = pd.concat([levels, pd.DataFrame(timestep_rows(runs["timestep"]))], ignore_index=True)
checks = pd.DataFrame(
    ce.cooling_timestep_checks(runs["cooling_soft"], runs["timestep_cooling"], table2,
                               sm.params.paper_table2)
    + ce.fig5_timestep_checks(runs["timestep_fig5"], sm.params.fig5_reference))
pd.set_option("display.width", 250)
print(fits[["claim", "quantity", "value", "err_full", "slope", "ci_lo", "ci_hi",
            "asymptotic", "cpu_s_full"]].to_string())
print(checks.to_string())

# ---------------------------------------------------------------- error against cost
SOFT_ARTIFACTS = ("table1.soft", "fig2", "fig5", "energy_loading", "table2")


def soft(claim):
    return claim.startswith(SOFT_ARTIFACTS)


fig, axes = plt.subplots(2, 3, figsize=(18, 10.5), constrained_layout=True,
                         gridspec_kw={"width_ratios": [1, 1, 1.25]})
panels = [
    (axes[0, 0], lambda f: f.claim.str.startswith("table1.rigid"),
     f"averaging time, all replicas, t >= t_eq [{RIGID_T}]", "(a) Table I, rigid"),
    (axes[0, 1], lambda f: f.claim.str.startswith(("table1.soft", "fig2")),
     f"averaging time, all replicas, after the transient [{SOFT_T}]",
     "(b) Table I soft, Fig. 2"),
    (axes[0, 2], lambda f: f.claim.str.startswith(("fig5", "energy_loading")),
     f"averaging time, all replicas, steady window [{SOFT_T}]",
     "(c) Fig. 5 T, energy loading"),
    (axes[1, 0], lambda f: f.estimator == "replica groups",
     "replicas in the estimate (averaging time = replicas x window)",
     "(d) cooling: Eq. (17), Table II"),
]
stat = table[table.study == "statistical"]
for ax, select, xlabel, title in panels:
    sel = fits[select(fits)]
    for k, f in enumerate(sel.itertuples()):
        g = stat[(stat.claim == f.claim) & (stat.quantity == f.quantity) & (stat.case == f.case)]
        if g.empty:
            continue
        x = g.n_replicas if f.estimator == "replica groups" else g.avg_time_total
        scale = g.avg_time_total / x
        rel = g.err / abs(f.value)
        color = f"C{k % 10}"
        label = f.quantity.split(":")[0] if ":" in f.quantity else f.quantity
        label = f"{label}{'' if ':' not in f.quantity else ': ' + f.quantity.split(': ')[-1]}"
        ax.errorbar(x, rel, yerr=[rel * (1 - np.exp(-g.err_rel_unc)),
                                  rel * (np.exp(g.err_rel_unc) - 1)], fmt="o", ms=3,
                    color=color, lw=0.6,
                    mfc=color if f.asymptotic else "none",
                    label=f"{label[:44]}: {f.slope:.2f} [{f.ci_lo:.2f}, {f.ci_hi:.2f}]")
        if np.isfinite(f.slope):  # the fitted line over the fitted levels
            grid = np.geomspace(g.avg_time_total[g.fitted].min(),
                                g.avg_time_total[g.fitted].max(), 20)
            ax.plot(grid / scale.iloc[0], np.exp(f.intercept) * grid ** f.slope
                    / abs(f.value), color=color, lw=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("relative error of the estimate")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_title(title + "; legend: fitted slope [95 % CI]", fontsize=9)
    ax.legend(fontsize=5.5, ncol=1, framealpha=0.6)

ax = axes[1, 1]
for k, f in enumerate(fits.itertuples()):
    g = stat[(stat.claim == f.claim) & (stat.quantity == f.quantity) & (stat.case == f.case)]
    color = "C1" if soft(f.claim) else "C0"
    ax.loglog(g.cpu_s, g.err / abs(f.value), "-", lw=0.6, color=color, alpha=0.5)
    ax.loglog(f.cpu_s_full, f.err_full / abs(f.value), "o", ms=3, color=color)
ax.plot([], [], "C0o-", ms=3, label="rigid (Table I, Eq. 17)")
ax.plot([], [], "C1o-", ms=3, label="soft (Table I, Fig. 2, Table II, Fig. 5, energy loading)")
ax.plot([], [], "ko", ms=3, label="dots: the claim's own run (its error, its CPU)")
ax.set_xlabel("CPU seconds of the estimate (engine process time, pro rata of its work)")
ax.set_ylabel("relative error of the estimate")
ax.set_title("(e) every claim: error against CPU", fontsize=9)
ax.legend(fontsize=7)

ax = axes[1, 2]
order = fits.reset_index(drop=True)
y = np.arange(len(order))
ax.errorbar(order.slope, y, xerr=[order.slope - order.ci_lo, order.ci_hi - order.slope],
            fmt="none", ecolor="0.4", lw=0.8)
ax.scatter(order.slope.clip(-2.45, 0.95), y, s=12, c=np.where(order.asymptotic, "C0", "C3"),
           zorder=3)
ax.axvline(-0.5, color="k", ls="--", lw=0.8)
ax.set_yticks(y)
ax.set_yticklabels([q[:70] for q in order.quantity], fontsize=5.5)
ax.invert_yaxis()
ax.set_xlim(-2.5, 1.0)  # slopes outside are drawn at the edge: see the table
ax.set_xlabel("slope of ln error against ln averaging time (95 % CI)")
ax.set_title("(f) fitted slopes beside -1/2 (dashed); red: windows < 20 tau_int", fontsize=9)
fig.suptitle(f"Error against averaging time and CPU, every judged claim "
             f"({sm.params.fidelity} profile); open markers: claims fitted on windows "
             "shorter than 20 correlation times", fontsize=10)

# ---------------------------------------------------------------- time-step checks
fig_s, axs = plt.subplots(2, 2, figsize=(12, 8), constrained_layout=True)
step = table[table.study == "time_step"]
drift = step[step.quantity.str.startswith("energy drift", na=False)]
ax = axs[0, 0]
ax.errorbar(drift.h, drift.value, yerr=drift.err, fmt="o", label="energy drift")
if (drift.value > 0).all():
    ax.set_xscale("log")
    ax.set_yscale("log")
    ref = drift.iloc[np.argmin(np.abs(drift.h - 0.002))]
    hs = np.geomspace(drift.h.min(), drift.h.max())
    ax.plot(hs, ref.value * (hs / ref.h) ** 2, "k--", lw=0.8, label="h^2")
ax.set_xlabel(f"time step h [{SOFT_T}]")
ax.set_ylabel(r"dE/dt per particle [$\epsilon$ / " + SOFT_T + "]")
ax.set_title("(a) elastic soft gas, N = 100, rho = 0.83, reflecting walls", fontsize=9)
ax.legend(fontsize=8)
for r in drift.itertuples():
    ax.annotate(f"{r.cpu_s_per_unit_time * 1e3:.2g} ms CPU per unit t", (r.h, r.value),
                fontsize=7, textcoords="offset points", xytext=(4, -10))
ax = axs[0, 1]
meanT = step[step.quantity.str.startswith("mean T", na=False)]
ax.errorbar(meanT.h, meanT.value, yerr=meanT.err, fmt="o")
ax.set_xscale("log")
ax.set_xlabel(f"time step h [{SOFT_T}]")
ax.set_ylabel(r"mean T [$\epsilon/k_B$]")
ax.axhline(1.0, color="k", lw=0.6, ls=":", label="T_wall")
ax.set_title("(b) same system, stochastic wall (T_wall = 1)", fontsize=9)
ax.legend(fontsize=8)

ax = axs[1, 0]
cool = checks[checks.check == "cooling h_max"].reset_index(drop=True)
yy = np.arange(len(cool))
ax.errorbar(cool.rel_diff, yy, xerr=cool.diff_err / cool.value_a.abs(), fmt="o", ms=4)
ax.axvline(0, color="k", lw=0.6)
ax.set_yticks(yy)
ax.set_yticklabels([textwrap.fill(q.replace(" (table2.csv's window)", ""), 34)
                    for q in cool.quantity], fontsize=6.5)
ax.invert_yaxis()
ax.set_xlabel("(h_max 0.005 - h_max 0.01) / value at 0.01 (1 s.e. bars)")
ax.set_title("(c) soft cooling, gamma = 0.1: h_max 0.005 against 0.01", fontsize=9)

ax = axs[1, 1]
by_h = sorted(runs["timestep_fig5"].values(), key=lambda reps: -reps[0][2]["h"])
for reps, color in zip(by_h, ("C0", "C3")):
    t = reps[0][0]["t"]
    Ts = np.array([s["T"] for s, _, _ in reps])
    m = Ts.mean(axis=0)
    e = Ts.std(axis=0, ddof=1) / np.sqrt(len(reps)) if len(reps) > 1 else 0 * m
    ax.plot(t, m, color=color, lw=0.7, label=f"h = {reps[0][2]['h']:g} ({len(reps)} replicas)")
    ax.fill_between(t, m - e, m + e, color=color, alpha=0.25, lw=0)
f5 = checks[checks.check == "Fig. 5 (e) h"].iloc[0]
ax.axvspan(by_h[0][0][2]["t_eq"], by_h[0][0][0]["t"][-1], color="0.92", zorder=0)
ax.set_xlabel(f"t [{SOFT_T}]")
ax.set_ylabel(r"T [$\epsilon/k_B$] (band: replica s.e.)")
ax.set_title(f"(d) Fig. 5 (e) system, N = {by_h[0][0][2]['N']}: mean T in the shaded window\n"
             f"{f5.value_a:.4f} +- {f5.err_a:.4f} (h = {f5.h_a:g}), {f5.value_b:.4f} +- "
             f"{f5.err_b:.4f} (h = {f5.h_b:g})\ndifference {f5['diff']:+.4f} +- "
             f"{f5.diff_err:.4f}", fontsize=8)
ax.legend(fontsize=8)
fig_s.suptitle(f"Time-step checks ({sm.params.fidelity} profile)", fontsize=10)

prov = {"fidelity": sm.params.fidelity,
        "runs": [run_summary(a) for k in names for reps in runs[k].values()
                 for _, a, _ in reps],
        "columns_meaning": {
            "avg_time": "averaging time per replica (transient excluded; cooling: the fit "
                        "window, or the run for the local slope)",
            "avg_time_total": "avg_time summed over the replicas of the estimate (x of the fit)",
            "sim_time": "simulated time of those replicas, transient included",
            "cpu_s": "CPU seconds of that simulated time (engine process time, pro rata of "
                     "its work)",
            "err": "statistical error of an estimate of this size (sub-windows: std of "
                   "window values / sqrt(replicas); replica groups: std of group estimates)",
            "err_rel_unc": "relative standard error of err, 1 / sqrt(2 (estimates - 1))",
            "n_over_tau": "window / integrated autocorrelation time; the fit uses windows "
                          ">= 20"}}
write_table(table, sm.output.csv, sm.output.meta, artifact="error_vs_cost", **prov)
write_table(fits, sm.output.fits, sm.output.fits_meta, artifact="error_vs_cost_fits",
            fit="scipy.optimize.curve_fit of ln err = a + slope ln avg_time_total, sigma = "
                "err_rel_unc (absolute), CI 95 % normal, inflated by sqrt(chi2_red) > 1",
            **prov)
write_table(checks, sm.output.checks, sm.output.checks_meta, artifact="timestep_checks",
            **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="error_vs_cost", **prov)
save_figure(fig_s, sm.output.step_png, sm.output.step_pdf, artifact="timestep_checks", **prov)
