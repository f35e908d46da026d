"""How a result's error shrinks with what it costs: averaging time, replicas, time step.

Statistical error against averaging time, from runs that already exist:
- ``subwindow_errors``: a number that is a time average (of T, or a ratio of sums such as
  energy per boundary event) over the stationary part of R replicas. Each replica's part is
  cut into disjoint windows of b samples; the standard deviation of all window values
  over sqrt(R) is the error of an R-replica estimate averaged over b samples per replica.
  Windows shorter than the correlation time underestimate it; ``n_over_tau`` says where
  a level stands. With b the whole part and R >= 2 it is the replica standard error.
- ``error_vs_groups``: a number estimated per replica or from a replica-mean curve (a
  cooling exponent, a local slope's peak): the spread of the estimate over disjoint
  groups of n replicas, n = 1, 2, 4, ...: its error with n replicas.
Both should fall as (total averaging time)^-1/2 once windows are well above the
correlation time; ``fit_error_slope`` measures the exponent (weighted least squares of
ln err on ln time, scipy) with its confidence interval, over the levels ``fit_levels``
picks (windows >= 20 tau_int; else the three longest, flagged).

Time-step error: ``drift_rate``, the secular drift of a conserved energy (least-squares
slope of E(t), error from block slopes), used by ``timestep_rows`` (scene timestep_soft:
energy drift between reflecting walls and mean T under the stochastic wall against h);
``compare`` sets one estimate at two time steps side by side (difference and its error),
``jackknife`` gives the replica error of an estimate made from a replica-mean curve.
"""

import math

import numpy as np
from scipy import optimize, stats

from .analysis import block_average, replica_mean

# Fitted levels: windows at least this many integrated autocorrelation times long (on
# AR(1) series the 95 % interval then covers -1/2 in 93 % of cases, 87 % at 10: the
# shorter windows underestimate the error by ~tau / window).
FIT_MIN_N_OVER_TAU = 20.0


def window_values(x, b, weights=None):
    """Values of the disjoint windows of b samples of x (from its start; the remainder
    dropped): means, or sum(x) / sum(weights) per window (a ratio estimator)."""
    m = x.size // b
    xs = x[: m * b].reshape(m, b).sum(axis=1)
    ws = np.full(m, float(b)) if weights is None else weights[: m * b].reshape(m, b).sum(axis=1)
    return xs / ws


def _tau_int(x, weights=None):
    """Integrated autocorrelation time in samples (blocking; 0.5 for < 4 samples)."""
    v = x if weights is None else x / np.where(weights > 0, weights, np.nan)
    v = v[np.isfinite(v)]
    return block_average(v)["tau_int_est"] if v.size >= 4 else 0.5


def subwindow_errors(series, weights=None, smallest=8):
    """Error of the replica mean of window averages against the window length.

    series: per-replica 1-D arrays of the averaged part (transient excluded), sampled
    evenly; weights: None (plain means) or per-replica arrays of the same lengths (window
    value sum(series) / sum(weights)). For b = n, n // 2, n // 4, ... >= smallest (n the
    shortest part), while at least 2 windows exist in all: err = std of every window value
    (ddof 1) / sqrt(R), err_rel_unc = 1 / sqrt(2 (windows - 1)) (a standard deviation's
    own relative error). Rows {n_samples, n_windows, n_replicas, mean, err, err_rel_unc,
    n_over_tau}, longest first; n_over_tau = b / tau_int (mean over replicas).
    """
    series = [np.asarray(s, dtype=float) for s in series]
    weights = None if weights is None else [np.asarray(w, dtype=float) for w in weights]
    R = len(series)
    n = min(s.size for s in series)
    tau = float(np.mean([_tau_int(s, None if weights is None else weights[r])
                         for r, s in enumerate(series)]))
    rows = []
    b = n
    while b >= max(1, smallest):
        values = np.concatenate([window_values(s, b, None if weights is None else weights[r])
                                 for r, s in enumerate(series)])
        if values.size >= 2:
            rows.append({"n_samples": int(b), "n_windows": int(values.size), "n_replicas": R,
                         "mean": float(values.mean()),
                         "err": float(values.std(ddof=1) / math.sqrt(R)),
                         "err_rel_unc": 1.0 / math.sqrt(2.0 * (values.size - 1)),
                         "n_over_tau": b / tau})
        b //= 2
    return rows


def error_vs_groups(items, estimate):
    """Error of an estimate made from n replicas, from disjoint groups: for n = 1, 2, 4, ...
    while at least 2 groups remain, the standard deviation (ddof 1) of estimate(group)
    over the groups. Rows {n_replicas, mean, err, err_rel_unc, n_groups}, fewest first."""
    rows = []
    n = 1
    while len(items) // n >= 2:
        g = len(items) // n
        values = np.array([estimate(items[k * n:(k + 1) * n]) for k in range(g)], dtype=float)
        values = values[np.isfinite(values)]
        if values.size >= 2:
            rows.append({"n_replicas": n, "mean": float(values.mean()),
                         "err": float(values.std(ddof=1)),
                         "err_rel_unc": 1.0 / math.sqrt(2.0 * (values.size - 1)),
                         "n_groups": int(values.size)})
        n *= 2
    return rows


def error_vs_replicas(values):
    """error_vs_groups of the mean of per-replica values (err_groups = err)."""
    v = list(np.asarray(values, dtype=float))
    return [{**r, "err_groups": r["err"]} for r in error_vs_groups(v, np.mean)]


def fit_levels(n_over_tau, min_points=3):
    """Boolean mask of the levels to fit and whether they are all asymptotic: the levels
    with n_over_tau >= FIT_MIN_N_OVER_TAU, or (fewer than min_points of them) the
    min_points longest, flagged False."""
    n_over_tau = np.asarray(n_over_tau, dtype=float)
    mask = n_over_tau >= FIT_MIN_N_OVER_TAU
    if mask.sum() >= min_points:
        return mask, True
    order = np.argsort(-n_over_tau, kind="stable")[:min_points]
    mask = np.zeros(n_over_tau.size, dtype=bool)
    mask[order] = True
    return mask, False


def fit_error_slope(x, err, rel_unc, level=0.95):
    """Slope of ln err against ln x by generalised least squares (scipy curve_fit with a
    covariance matrix, absolute), with its `level` confidence interval: slope +- z
    slope_err, slope_err inflated by sqrt(chi2_red) when the points scatter more than their
    errors (a curved line). Covariance: the levels are nested (a window of 2b samples is
    the mean of two of b; a group of 2n replicas the mean of two of n), which makes ln err
    of a coarser level the finer one's plus an independent step: cov_jk = min(var_j,
    var_k), var = rel_unc^2 (for Gaussian windows: corr = sqrt(n_coarse / n_fine)).
    Coverage measured on AR(1) series (tests/test_convergence.py). dict(slope, slope_err,
    ci_lo, ci_hi, chi2_red, n_points, intercept); NaN with fewer than 2 points."""
    x, err, rel_unc = (np.asarray(a, dtype=float) for a in (x, err, rel_unc))
    ok = (x > 0) & (err > 0) & np.isfinite(err) & (rel_unc > 0)
    x, err, rel_unc = x[ok], err[ok], rel_unc[ok]
    nan = {"slope": math.nan, "slope_err": math.nan, "ci_lo": math.nan, "ci_hi": math.nan,
           "chi2_red": math.nan, "n_points": int(x.size), "intercept": math.nan}
    if x.size < 2 or np.ptp(np.log(x)) == 0:
        return nan
    lx, ly = np.log(x), np.log(err)
    var = rel_unc**2
    cov = np.minimum.outer(var, var)  # nested levels: ln err is a random walk in level
    popt, pcov = optimize.curve_fit(lambda u, a, s: a + s * u, lx, ly, p0=(ly[0], -0.5),
                                    sigma=cov, absolute_sigma=True)
    dof = x.size - 2
    resid = ly - popt[0] - popt[1] * lx
    chi2_red = float(resid @ np.linalg.solve(cov, resid) / dof) if dof > 0 else math.nan
    se = math.sqrt(pcov[1, 1]) * (math.sqrt(max(1.0, chi2_red)) if dof > 0 else 1.0)
    z = stats.norm.ppf(0.5 + level / 2)
    return {"slope": float(popt[1]), "slope_err": se, "ci_lo": float(popt[1] - z * se),
            "ci_hi": float(popt[1] + z * se), "chi2_red": chi2_red, "n_points": int(x.size),
            "intercept": float(popt[0])}


def jackknife(items, estimate):
    """(estimate(items), jackknife standard error over leave-one-out subsets)."""
    full = float(estimate(items))
    n = len(items)
    if n < 2:
        return full, math.nan
    loo = np.array([estimate(items[:k] + items[k + 1:]) for k in range(n)], dtype=float)
    return full, float(math.sqrt((n - 1) / n * np.sum((loo - loo.mean()) ** 2)))


def compare(quantity, a, b, **extra):
    """Row of a time-step check: estimates a and b ({h, value, err, n_replicas, cpu_s}),
    their difference b - a with its error (independent runs) and z."""
    diff = b["value"] - a["value"]
    diff_err = math.hypot(a["err"], b["err"])
    return {"quantity": quantity, **{f"{k}_a": v for k, v in a.items()},
            **{f"{k}_b": v for k, v in b.items()}, "diff": diff, "diff_err": diff_err,
            "z": diff / diff_err if diff_err > 0 else math.nan,
            "rel_diff": diff / a["value"] if a["value"] else math.nan, **extra}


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
            stats_ = [block_average(s["T"][s["t"] >= t_eq]) for s, _, _ in reps]
            value, sem, n = replica_mean([b["mean"] for b in stats_])
            rows.append({**base, "quantity": "mean T (stochastic wall, T_wall = 1)",
                         "value": value, "avg_time": t_run - t_eq,
                         "err": np.sqrt(np.sum([b["err"] ** 2 for b in stats_])) / n,
                         "err_replica": sem, "err_method": "blocking within replicas",
                         "plateau": all(b["plateau"] for b in stats_)})
    return sorted(rows, key=lambda r: (r["quantity"], r["h"]))
