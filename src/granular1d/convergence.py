"""How a result's error shrinks with what it costs: run length, replicas, time step.

Statistical error against simulated length, from runs that already exist: the error of
the replica mean of a stationary series is measured on prefixes of every replica's
series (``error_vs_length``: Flyvbjerg-Petersen blocking within each replica, combined
as sqrt(sum err_i^2) / R, and the standard error across replicas beside it). For a number
that is one value per replica (a cooling exponent), the error of an n-replica estimate is
the spread of the estimates over disjoint groups of n replicas (``error_vs_replicas``).
Both should fall as (simulated length)^-1/2 once the length is well above the correlation
time; the blocking error of a short prefix is a lower bound (``plateau`` False).

Time-step error (``drift_rate``): the secular drift of a conserved energy, as the
least-squares slope of E(t) with an error from the slopes of ``n_blocks`` consecutive
blocks (each much longer than the energy's fluctuation time).

``error_vs_cost_table`` (rule error_vs_cost), from run files that exist anyway:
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

import math

import numpy as np
import pandas as pd

from .analysis import NotEquilibratedError, block_average, equilibration_index, replica_mean
from .fit import fit_cooling_law, late_exponent


def prefix_lengths(n, smallest=32):
    """Prefix lengths smallest, 2 smallest, 4 smallest, ... < n, and n itself."""
    if n < smallest:
        return [n]
    out = []
    m = smallest
    while m < n:
        out.append(m)
        m *= 2
    return out + [n]


def error_vs_length(series, smallest=32):
    """Error of the replica mean of stationary series (one per replica, equal lengths) on
    prefixes of n samples: rows {n_samples, n_over_tau, mean, err_block, err_replica,
    plateau, n_replicas}. n_over_tau = n / tau_int, tau_int from blocking the full series
    (mean over replicas): below ~100 blocking underestimates the error (AR(1) test)."""
    series = [np.asarray(s, dtype=float) for s in series]
    n_max = min(s.size for s in series)
    tau = float(np.mean([block_average(s[:n_max])["tau_int_est"] for s in series]))
    rows = []
    for n in prefix_lengths(n_max, smallest):
        stats = [block_average(s[:n]) for s in series]
        mean, sem, R = replica_mean([b["mean"] for b in stats])
        rows.append({
            "n_samples": n,
            "n_over_tau": n / tau,
            "mean": mean,
            "err_block": math.sqrt(sum(b["err"] ** 2 for b in stats)) / R,
            "err_replica": sem,
            "plateau": all(b["plateau"] for b in stats),
            "n_replicas": R,
        })
    return rows


def error_vs_replicas(values):
    """Error of the mean of n replica values, from disjoint groups: for n = 1, 2, 4, ...
    while at least 2 groups remain, the standard deviation (ddof = 1) of the group means.
    Rows {n_replicas, mean, err_groups, n_groups}."""
    v = np.asarray(values, dtype=float)
    rows = []
    n = 1
    while v.size // n >= 2:
        groups = v[: (v.size // n) * n].reshape(-1, n).mean(axis=1)
        rows.append({"n_replicas": n, "mean": float(groups.mean()),
                     "err_groups": float(groups.std(ddof=1)), "n_groups": int(groups.size)})
        n *= 2
    return rows


def drift_rate(t, E, n_blocks=8):
    """Secular drift dE/dt of a series: (slope, error) with the slope from a straight-line
    fit and its error from the spread of the slopes of n_blocks consecutive blocks."""
    t = np.asarray(t, dtype=float)
    E = np.asarray(E, dtype=float)
    slope = float(np.polyfit(t, E, 1)[0])
    m = t.size // n_blocks
    if m < 3:
        return slope, math.nan
    slopes = [np.polyfit(t[k * m:(k + 1) * m], E[k * m:(k + 1) * m], 1)[0]
              for k in range(n_blocks)]
    return slope, float(np.std(slopes, ddof=1) / math.sqrt(n_blocks))


def cpu_seconds(attrs):
    """CPU seconds of a run's engine call (wall seconds for older run files)."""
    return attrs["cpu_s"] if "cpu_s" in attrs else attrs["wall_s"]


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
    """Rigid cooling exponent against the number of replicas (groups of 1, 2, 4, ...)."""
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
    """Energy drift (reflecting walls) and mean T (stochastic wall) per time step h."""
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


def error_vs_cost_table(rigid, soft, cooling, timestep, fit):
    """error_vs_cost.csv as a DataFrame: rigid and soft replicas ([(series, attrs,
    params)]) of Table I's stochastic wall, rigid cooling replicas (N = 100), the
    timestep scene's runs by case, and the cooling fit block (haff_window, late_window)."""
    t_eq = rigid[0][2]["t_eq"]
    rows = (stationary_rows("Table I rigid, stochastic wall: mean T", rigid,
                            int(np.searchsorted(rigid[0][0]["t"], t_eq)))
            + stationary_rows("Table I soft, stochastic wall: mean T", soft, soft_start(soft))
            + cooling_rows(cooling, fit) + timestep_rows(timestep))
    return pd.DataFrame(rows)
