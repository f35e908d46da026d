"""Fig. 4's statistics: centre of mass, density tenths and verdicts of the rigid inelastic
gas, per replica and over replicas (rule fig4 reads runs, calls `fig4_table`, plots).

Per replica, over the averaging window t >= t_eq (the scene sets t_eq = t_end / 2):
  com_mean   time average of <x>(t); com_rms its rms fluctuation about that average;
  frac_right fraction of the particles in the right-most tenth of the box (X/L > 0.4),
             from the time-averaged density profile (uniform gas: 0.1);
  T_mean     time average of T = (1/N) sum v^2;
  tenths     fraction of the particles in each tenth of the box (uniform: 0.1 each);
  period     mean-crossing period of <x>(t): 2 x window / number of crossings of its mean
             (given for (c) and the variant, whose oscillations the text compares);
  t_coll     mean time between two collisions of one particle, N t_end / (2 collisions).
  t_sys      mean time between two collisions anywhere in the system, t_end / collisions.
  t_free     the kinetic mean free time at the window's temperature, L / (N sqrt(T_mean)).
  t_wall     mean time between two arrivals at the left wall, t_end / left-wall hits.
  drift      com_mean over the first half of the window minus that over the second half;
  T_drift    the same for T.

The period of <x> in each unit of "collision time" (the paper's variant: "about 16
collision times", a unit it does not define) is a column: period (the time unit
L sqrt(m / kB T_wall), our reading of the paper's own), period_in_collision_times (t_coll),
period_system_collision_times (t_sys), period_mean_free_times (t_free) and
period_wall_times (t_wall); unit_nearest_paper names the unit whose value is nearest the
paper's, in ln.
Every value is the mean over independent replicas with the replica standard error
(ddof = 1); steady = |drift| <= 3 standard errors (a drift test on the two half-window
means). MSER is not used here: the clump of (b) breaks up now and then (<x> dips to
~0.3 for a few time units, ~1/40 of the time) and MSER then puts the end of the
"transient" after the last dip, beyond half of the run, although <x> reached its level by
t ~ 300.

Rules of the verdicts (`RULES`, stated in the provenance as well):
  clump:   frac_right >= 0.5 (the majority of the particles in the right-most tenth,
           five times its uniform share); otherwise "no clump";
  uniform: every tenth's fraction within 3 x max(its standard error, sqrt(0.09 / (N R)))
           of 0.1. The second term is the spread of the replica mean of R uniform
           snapshots (binomial, p = 0.1), which bounds that of time averages of a uniform
           gas: it guards against a small or zero replica spread (frozen cooling state,
           lattice start whose replicas agree) calling a chance deviation significant;
  wall clump (soft gas, Fig. 5 (f), `wall_clump`): the right-most tenth holds at least
           SOFT_CLUMP_SHARE = 0.3 of the particles (three times its uniform share) and is
           the densest tenth. The rigid rule's majority cannot be met there: a tenth of the
           soft box (rho-bar = 0.2) close packed at spacing ~1.1 sigma holds ~0.45 of them;
  larger oscillation (variant row): osc_ratio = com_rms(variant) / com_rms(c) exceeds 1
           by more than 3 standard errors of the ratio.
"""

import numpy as np
import pandas as pd

from ..stats.analysis import replica_mean
from ..pipeline.collect import wall_seconds

CLUMP_FRACTION = 0.5
SOFT_CLUMP_SHARE = 0.3
N_SIGMA = 3.0
RULES = {
    "clump": f"frac_right >= {CLUMP_FRACTION} (majority in the right-most tenth)",
    "uniform": f"every tenth's fraction within {N_SIGMA} x max(err, sqrt(0.09 / (N R))) of 0.1",
    "wall_clump": f"soft: right-most tenth >= {SOFT_CLUMP_SHARE} of the particles and the "
                  "densest tenth",
    "larger_oscillation": f"com_rms(variant) / com_rms(c) - 1 > {N_SIGMA} err of the ratio",
    "steady": f"|drift| <= {N_SIGMA} err: replica-mean <x> over the two halves of the window",
    "errors": "replica standard error (ddof = 1) of per-replica time averages over t >= t_eq",
}
STATS = ("com_mean", "com_rms", "frac_right", "T_mean", "period", "t_coll", "t_sys", "t_free",
         "t_wall", "drift", "T_drift", *(f"tenth{k}" for k in range(10)))
# the period's units: column -> replica statistic (module docstring)
PERIOD_UNITS = {"period_in_collision_times": "t_coll", "period_system_collision_times": "t_sys",
                "period_mean_free_times": "t_free", "period_wall_times": "t_wall"}
FIRST_COLUMNS = ["panel", "case", "e", "thermostat", "init", "com_mean", "com_err",
                 "frac_right", "frac_right_err", "T", "T_err", "verdict", "paper_verdict",
                 "agrees"]


def crossing_period(t, x):
    """2 x duration / number of crossings of the mean (a triangle wave: its period)."""
    above = x > x.mean()
    n = np.count_nonzero(above[1:] != above[:-1])
    return 2.0 * (t[-1] - t[0]) / n if n else np.nan


def replica_values(series, attrs, params):
    """The per-replica statistics of one run over t >= t_eq (see the module docstring)."""
    t, com = series["t"], series["com"]
    keep = t >= params["t_eq"]
    mid = 0.5 * (params["t_eq"] + params["t_end"])
    right = series["profile_x"] > 0.4
    counts = series["profile_counts"]
    tenths = counts.reshape(10, -1).sum(axis=1) / counts.sum()
    T_mean = series["T"][keep].mean()
    wall_hits = attrs.get("count_wall_hits_left", 0)
    return {
        "com_mean": com[keep].mean(),
        "com_rms": com[keep].std(),
        "frac_right": counts[right].sum() / counts.sum(),
        "T_mean": T_mean,
        "period": crossing_period(t[keep], com[keep]),
        "t_coll": params["N"] * params["t_end"] / (2.0 * attrs["count_collisions"]),
        "t_sys": params["t_end"] / attrs["count_collisions"],
        "t_free": params.get("L", 1.0) / (params["N"] * np.sqrt(T_mean)),
        "t_wall": params["t_end"] / wall_hits if wall_hits else np.nan,
        "drift": com[keep & (t < mid)].mean() - com[t >= mid].mean(),
        "T_drift": series["T"][keep & (t < mid)].mean() - series["T"][t >= mid].mean(),
        **{f"tenth{k}": tenths[k] for k in range(10)},
    }


def replica_summary(reps):
    """Replica mean and standard error of every statistic: {name, name_err}."""
    values = pd.DataFrame([replica_values(*rep) for rep in reps])
    out = {}
    for name in STATS:
        out[name], out[f"{name}_err"], _ = replica_mean(values[name])
    return out


def is_uniform(s, N, n_replicas):
    """(uniform, max deviation): the `uniform` rule on a replica summary."""
    deviation = np.array([abs(s[f"tenth{k}"] - 0.1) for k in range(10)])
    snapshot_sd = np.sqrt(0.09 / (N * n_replicas))
    tolerance = N_SIGMA * np.array([max(s[f"tenth{k}_err"], snapshot_sd) for k in range(10)])
    return bool(np.all(deviation <= tolerance)), float(deviation.max())


def wall_clump(s):
    """The soft `wall clump` rule on a summary with tenth0..tenth9 (fractions of the
    particles per tenth of the box): dict(clump, rule)."""
    share = np.array([s[f"tenth{k}"] for k in range(10)])
    clump = bool(share[9] >= SOFT_CLUMP_SHARE and share[9] >= share.max())
    return {"clump": clump, "rule": f"right-most tenth >= {SOFT_CLUMP_SHARE} of the particles "
                                    "and the densest tenth"}


def oscillation_ratio(variant, c):
    """com_rms(variant) / com_rms(c) with its propagated error, and the verdict."""
    ratio = variant["com_rms"] / c["com_rms"]
    err = ratio * np.hypot(variant["com_rms_err"] / variant["com_rms"],
                           c["com_rms_err"] / c["com_rms"])
    return ratio, err, "yes" if ratio - 1 > N_SIGMA * err else "no"


def panel_row(panel, case, s, reps, paper):
    """One row of fig4.csv from a replica summary `s` of the runs `reps` of `case`."""
    params = reps[0][2]
    uniform, max_dev = is_uniform(s, params["N"], len(reps))
    oscillating = panel == "c" or panel.startswith("variant")
    verdict = "clump" if s["frac_right"] >= CLUMP_FRACTION else "no clump"
    claim = paper.get(case)  # the variants at other e have no claim of the paper
    paper_verdict = ("clump" if claim["clump"] else "no clump") if claim else ""
    units = {col: s["period"] / s[unit] if oscillating else np.nan
             for col, unit in PERIOD_UNITS.items()}
    return {
        "panel": panel, "case": case, "e": params["e"], "thermostat": params["thermostat"],
        "init": params["init"],
        "com_mean": s["com_mean"], "com_err": s["com_mean_err"],
        "frac_right": s["frac_right"], "frac_right_err": s["frac_right_err"],
        "T": s["T_mean"], "T_err": s["T_mean_err"],
        "verdict": verdict, "paper_verdict": paper_verdict,
        "agrees": verdict == paper_verdict if claim else np.nan,
        "uniform": uniform, "max_tenth_deviation": max_dev,
        "com_rms": s["com_rms"], "com_rms_err": s["com_rms_err"],
        "period": s["period"] if oscillating else np.nan,
        "period_err": s["period_err"] if oscillating else np.nan,
        "collision_time": s["t_coll"], "system_collision_time": s["t_sys"],
        "mean_free_time": s["t_free"], "wall_time": s["t_wall"],
        **units,
        "period_in_collision_times_err": (units["period_in_collision_times"] * s["period_err"]
                                          / s["period"] if oscillating else np.nan),
        "osc_ratio_to_c": np.nan, "osc_ratio_err": np.nan, "larger_oscillation": "",
        "paper_period_in_collision_times": np.nan, "unit_nearest_paper": "",
        "t_avg_start": params["t_eq"], "t_end": params["t_end"],
        "drift": s["drift"], "drift_err": s["drift_err"],
        "steady": bool(abs(s["drift"]) <= N_SIGMA * s["drift_err"]),
        "T_drift": s["T_drift"], "T_drift_err": s["T_drift_err"],
        "T_steady": bool(abs(s["T_drift"]) <= N_SIGMA * s["T_drift_err"]),
        "collapse": params["collapse"], "n_replicas": len(reps),
        "wall_s": wall_seconds(reps), "paper_reads": claim["reads"] if claim else "",
    }


def fig4_table(runs, panels, paper):
    """(fig4.csv as a DataFrame, replica summaries by panel) from {case: [(series, attrs,
    params), ...]}, panels {panel: case} (a, b, c, variant) and paper.yaml's fig4 block."""
    stats = {panel: replica_summary(runs[case]) for panel, case in panels.items()}
    table = pd.DataFrame([panel_row(panel, case, stats[panel], runs[case], paper)
                          for panel, case in panels.items()])
    ratio, err, larger = oscillation_ratio(stats["variant"], stats["c"])
    vi = table.index[table.panel == "variant"][0]
    table.loc[vi, ["osc_ratio_to_c", "osc_ratio_err"]] = ratio, err
    table.loc[vi, "larger_oscillation"] = larger
    target = paper["variant_period_collision_times"]
    table.loc[vi, "paper_period_in_collision_times"] = target
    values = {"period": table.loc[vi, "period"],
              **{col: table.loc[vi, col] for col in PERIOD_UNITS}}
    finite = {col: v for col, v in values.items() if np.isfinite(v) and v > 0}
    if finite:
        table.loc[vi, "unit_nearest_paper"] = min(finite,
                                                  key=lambda c: abs(np.log(finite[c] / target)))
    table = table[FIRST_COLUMNS + [c for c in table.columns if c not in FIRST_COLUMNS]]
    return table, stats
