"""Error against cost (rule error_vs_cost), from run files that exist anyway.

study "statistical": the error of three results against the simulated time (all replicas,
equilibration included) and the CPU seconds it cost (each run's cpu_s, pro rata of the
simulated time used). Table I's stochastic-wall temperatures (rigid, soft): the replica
mean of the time average over prefixes of the stationary part (rigid t >= t_eq; soft from
the latest MSER-5 truncation of the replicas); err_block = Flyvbjerg-Petersen blocking
within replicas combined over replicas (a lower bound at small n_over_tau), err_replica =
standard error across replicas (itself uncertain by ~1/sqrt(2 (R - 1))), err = the larger
of the two. CPU seconds: the process time of each run's engine call (`cpu_s`; `wall_s`
for files written before it was recorded, which overstates it on a loaded machine),
including ~0.3 s of loading the compiled kernel. Rigid
cooling exponent (N = 100, as in rule eq17: C from the Haff fit, alpha the slope of ln T
against ln(1 + C t) over C t >= late_window): err = the spread of the means of disjoint
groups of n replicas, n = 1, 2, 4, ...
study "time_step": the soft engine at several h (scene timestep_soft): the energy drift
per particle and unit time between reflecting walls (slope of E/N against t; error from
replicas, or from block slopes with one replica) and the mean T under the stochastic wall
from t >= t_eq (error as above), with the CPU seconds per unit of simulated time.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.analysis import (  # noqa: E402
    NotEquilibratedError,
    block_average,
    equilibration_index,
    replica_mean,
)
from granular1d.collect import runs_by_case  # noqa: E402
from granular1d.convergence import drift_rate, error_vs_length, error_vs_replicas  # noqa: E402
from granular1d.fit import fit_cooling_law, late_exponent  # noqa: E402
from granular1d.outputs import run_summary, save_figure, write_table  # noqa: E402

sm = snakemake  # noqa: F821


def cpu_seconds(attrs):
    """CPU seconds of a run's engine call (wall seconds for older run files)."""
    return attrs.get("cpu_s", attrs["wall_s"])


def run_length(params):
    """Simulated time of a run (rigid t_end; soft t_end or n_steps h)."""
    return params.get("t_end") or params["n_steps"] * params["h"]


def stationary_rows(quantity, reps, start_index):
    """Prefix rows of the time average of T from sample `start_index` on."""
    t = reps[0][0]["t"]
    dt = t[1] - t[0]
    t_run = run_length(reps[0][2])
    wall = np.array([cpu_seconds(a) for _, a, _ in reps])
    rows = []
    for r in error_vs_length([s["T"][start_index:] for s, _, _ in reps]):
        used = t[start_index] + r["n_samples"] * dt  # simulated per replica, transient included
        rows.append({
            "study": "statistical", "quantity": quantity, "h": reps[0][2].get("h", np.nan),
            "n_replicas": r["n_replicas"], "avg_time": r["n_samples"] * dt,
            "sim_time": used * len(reps), "cpu_s": float(np.sum(wall * used / t_run)),
            "cpu_s_per_unit_time": float(np.mean(wall) / t_run),
            "value": r["mean"], "err": max(r["err_block"], r["err_replica"]),
            "err_block": r["err_block"], "err_replica": r["err_replica"],
            "err_method": "larger of blocking and replica standard error"
                          if r["n_replicas"] >= 2 else "blocking",
            "n_over_tau": r["n_over_tau"],
            "plateau": r["plateau"],
        })
    return rows


def soft_start(reps):
    """Latest MSER-5 truncation over the replicas (half the series if none is found)."""
    out = []
    for s, _, _ in reps:
        try:
            out.append(equilibration_index(s["T"]))
        except NotEquilibratedError:
            out.append(len(s["T"]) // 2)
    return max(out)


def cooling_rows(reps, fit):
    p = reps[0][2]
    rho = p["N"] / p["L"]
    C_haff = 4 * rho * p["e"] * (1 - p["e"]) * np.sqrt(p["T0"] / np.pi)
    alphas = []
    for s, _, _ in reps:
        keep = s["t"] > 0
        t, T = s["t"][keep], s["T"][keep]
        C = fit_cooling_law(t, T, t_range=(0, fit["haff_window"] / C_haff))["C"]
        alphas.append(late_exponent(t, T, C, fit["late_window"]))
    wall = np.mean([cpu_seconds(a) for _, a, _ in reps])
    return [{
        "study": "statistical", "quantity": f"rigid cooling exponent alpha (N = {p['N']})",
        "h": np.nan, "n_replicas": r["n_replicas"], "avg_time": p["t_end"],
        "sim_time": r["n_replicas"] * p["t_end"], "cpu_s": r["n_replicas"] * wall,
        "cpu_s_per_unit_time": wall / p["t_end"], "value": r["mean"], "err": r["err_groups"],
        "err_replica": np.nan, "n_groups": r["n_groups"],
        "err_method": f"spread of {r['n_groups']} disjoint groups of replicas",
    } for r in error_vs_replicas(alphas)]


def timestep_rows(runs):
    rows = []
    for case, reps in runs.items():
        p = reps[0][2]
        t_run = run_length(p)
        wall = np.array([cpu_seconds(a) for _, a, _ in reps])
        base = {"study": "time_step", "h": p["h"], "n_replicas": len(reps),
                "avg_time": t_run, "sim_time": t_run * len(reps), "cpu_s": float(wall.sum()),
                "cpu_s_per_unit_time": float(wall.mean() / t_run), "case": case}
        if p["thermostat"] == "reflecting":
            fits = [drift_rate(s["t"], s["total"] / p["N"]) for s, _, _ in reps]
            value, sem, n = replica_mean([f[0] for f in fits])
            block = np.sqrt(np.sum([f[1] ** 2 for f in fits])) / n
            rows.append({**base, "quantity": "energy drift per particle and unit time "
                         "(elastic, reflecting walls)", "value": value,
                         "err": sem if n >= 2 else block, "err_replica": sem,
                         "err_method": "replica standard error" if n >= 2
                         else "block slopes (8 blocks, conservative)"})
        else:
            t_eq = p["t_eq"] if p.get("t_eq") else p["eq_steps"] * p["h"]
            stats = [block_average(s["T"][s["t"] >= t_eq]) for s, _, _ in reps]
            value, sem, n = replica_mean([b["mean"] for b in stats])
            rows.append({**base, "quantity": "mean T (stochastic wall, T_wall = 1)",
                         "value": value, "avg_time": t_run - t_eq,
                         "err": np.sqrt(np.sum([b["err"] ** 2 for b in stats])) / n,
                         "err_replica": sem, "err_method": "blocking within replicas",
                         "plateau": all(b["plateau"] for b in stats)})
    return sorted(rows, key=lambda r: (r["quantity"], r["h"]))


inputs = {k: runs_by_case(getattr(sm.input, k), sm.config) for k in ("rigid", "soft", "cooling",
                                                           "timestep")}
(rigid,), (soft,), (cooling,) = (list(inputs[k].values()) for k in ("rigid", "soft", "cooling"))
t_eq = rigid[0][2]["t_eq"]
rows = (stationary_rows("Table I rigid, stochastic wall: mean T", rigid,
                        int(np.searchsorted(rigid[0][0]["t"], t_eq)))
        + stationary_rows("Table I soft, stochastic wall: mean T", soft, soft_start(soft))
        + cooling_rows(cooling, sm.params.fit) + timestep_rows(inputs["timestep"]))
table = pd.DataFrame(rows)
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
