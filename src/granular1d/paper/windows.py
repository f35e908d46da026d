"""How a cooling exponent depends on its fit window, and how a decay without a steady
state reaches a published value.

The soft gas's local slope -d ln T / d ln t never stays flat (Table II), so an exponent is
a property of its window. Two views make that visible:
- ``alpha_window_grid``: every case fitted over the SAME windows in gamma t (the curves
  collapse onto T = f(gamma t)), alpha per replica by ``fit.fit_power_law``, the replica
  mean with its standard error and a Student-t 68 % half-width (honest with few replicas);
- ``slope_crossing``: the gamma t at which the local slope of the replica-mean curve first
  equals a target alpha (linear interpolation between grid points in ln gamma t), or the
  largest slope reached when it never does.
``inverse_log_decay``: the rigid Gaussian wall has no steady state, 1/T grows like ln t; a
least-squares line 1/T = a + b ln t and the time at which it gives a target T.
Pure functions returning DataFrames or dicts.
"""

import math

import numpy as np
import pandas as pd
from scipy import stats

from ..stats.analysis import replica_mean
from ..stats.fit import fit_power_law, local_slope

__all__ = ["alpha_window_grid", "crossings", "inverse_log_decay", "inverse_log_decay_replicas",
           "master_slope", "max_window_alpha", "secant_weights", "slope_grid",
           "slope_crossing", "t_quantile_err"]


def t_quantile_err(sem, n, level=0.6827):
    """Half-width of the two-sided `level` interval of a mean of n replicas: sem times the
    Student-t quantile with n - 1 degrees of freedom (1.20 sem for n = 4, 1.08 for n = 8)."""
    if n < 2 or not np.isfinite(sem):
        return float("nan")
    return float(sem * stats.t.ppf(0.5 + level / 2, n - 1))


def alpha_window_grid(curves, gamma, windows_gamma_t, min_points=5):
    """alpha of T ~ t^-alpha over each window [g0, g1] in gamma t, for one case.

    curves: [(t, T), ...] independent replicas. A window extending past the shortest
    replica (or holding fewer than `min_points` samples) is reported with covered = False
    and NaN alpha, never fitted on a part. Returns a DataFrame with one row per window:
    gt_min, gt_max, covered, alpha, alpha_err (replica sem), alpha_ci68 (t-quantile
    half-width), n_replicas.
    """
    t_end = min(float(np.max(t)) for t, _ in curves)
    rows = []
    for g0, g1 in windows_gamma_t:
        lo, hi = g0 / gamma, g1 / gamma
        n_in = min(int(np.sum((t >= lo) & (t <= hi))) for t, _ in curves)
        # A run sampled up to the window's end (within 1 %, the sampling grid) covers it.
        covered = hi <= t_end * 1.01 and n_in >= min_points
        alpha = sem = ci = float("nan")
        n = len(curves)
        if covered:
            alphas = [fit_power_law(t, T, window=(lo, hi), diagnostics=False)["alpha"]
                      for t, T in curves]
            alpha, sem, n = replica_mean(alphas)
            ci = t_quantile_err(sem, n)
        rows.append({"gt_min": g0, "gt_max": g1, "covered": covered, "alpha": alpha,
                     "alpha_err": sem, "alpha_ci68": ci, "n_replicas": n})
    return pd.DataFrame(rows)


def slope_crossing(t, T, gamma, target, **slope_kw):
    """Where the local slope of (t, T) first reaches `target`, in gamma t.

    Returns dict(reached, gt_cross, slope_max, gt_at_max, gt_end): gt_cross by linear
    interpolation in ln gamma t between the two grid points that bracket the target (the
    slope rising through it or falling through it, whichever comes first); NaN when the
    slope never reaches it on the run's span (or the target is None / NaN: only the
    maximum). slope_kw go to ``fit.local_slope``.
    """
    tc, s = local_slope(t, T, **slope_kw)
    gt = gamma * tc
    k = int(np.argmax(s))
    out = {"slope_max": float(s[k]), "gt_at_max": float(gt[k]),
           "gt_end": float(gamma * np.max(t)), "reached": False, "gt_cross": float("nan")}
    if target is None or not np.isfinite(target):
        return out
    d = s - target
    hits = np.flatnonzero((d[:-1] == 0) | (np.sign(d[:-1]) != np.sign(d[1:])))
    if hits.size:
        i = int(hits[0])
        f = 0.0 if d[i] == d[i + 1] else d[i] / (d[i] - d[i + 1])
        lg = math.log(gt[i]) + f * (math.log(gt[i + 1]) - math.log(gt[i]))
        out.update(reached=True, gt_cross=float(math.exp(lg)))
    return out


def inverse_log_decay(t, T, target, t_min):
    """Fit 1/T = a + b ln t over t >= t_min and solve for the time where T = target.

    The elastic rigid gas next to a Gaussian wall has no steady state: its temperature
    keeps falling, and 1/T grows about linearly in ln t. Returns dict(a, a_err, b, b_err,
    t_min, t_max, t_target (exp((1/target - a) / b), extrapolated beyond t_max when
    larger), t_target_err (from the errors of a and b, their covariance neglected),
    observed (t_target inside the fitted span, not extrapolated), T_end (mean T over the
    last tenth of the span)).
    """
    t = np.asarray(t, dtype=float)
    T = np.asarray(T, dtype=float)
    sel = (t >= t_min) & (t > 0) & (T > 0)
    if sel.sum() < 3:
        raise ValueError(f"fewer than 3 points with t >= {t_min:g}")
    x, y = np.log(t[sel]), 1.0 / T[sel]
    res = stats.linregress(x, y)
    a, b = float(res.intercept), float(res.slope)
    lt = (1.0 / target - a) / b if b > 0 else float("nan")
    t_target = math.exp(lt) if np.isfinite(lt) and lt < 700 else float("inf")
    # d ln t* = -(da + ln t* db) / b
    lt_err = math.hypot(res.intercept_stderr, lt * res.stderr) / b if b > 0 else float("nan")
    last = t[sel] >= t[sel][0] + 0.9 * (t[sel][-1] - t[sel][0])
    return {"a": a, "a_err": float(res.intercept_stderr), "b": b, "b_err": float(res.stderr),
            "t_min": float(t[sel][0]), "t_max": float(t[sel][-1]), "t_target": t_target,
            "t_target_err": t_target * lt_err if np.isfinite(t_target) else float("nan"),
            "observed": bool(t_target <= t[sel][-1]), "T_end": float(T[sel][last].mean())}


def inverse_log_decay_replicas(curves, target, t_min):
    """``inverse_log_decay`` of the replica-mean curve, with errors from the replicas.

    One replica's residuals are correlated in time, so linregress's errors are too small;
    here a_err, b_err and t_target_err come from the spread of the same fit on each
    independent replica (standard error of a, b; t_target_err from the s.e. of
    ln t_target, t_target_err = t_target x s.e.(ln t*)). Returns the dict of
    ``inverse_log_decay`` plus n_replicas.
    """
    t = curves[0][0]
    T_mean = np.mean([T for _, T in curves], axis=0)
    out = inverse_log_decay(t, T_mean, target, t_min)
    fits = [inverse_log_decay(tt, TT, target, t_min) for tt, TT in curves]
    _, a_err, n = replica_mean([f["a"] for f in fits])
    _, b_err, _ = replica_mean([f["b"] for f in fits])
    _, lt_err, _ = replica_mean([math.log(f["t_target"]) for f in fits
                                 if 0 < f["t_target"] < math.inf])
    out.update(a_err=a_err, b_err=b_err, n_replicas=n,
               t_target_err=out["t_target"] * lt_err if np.isfinite(out["t_target"])
               else float("nan"))
    return out


def secant_weights(u):
    """Weights w_j >= 0 (sum 1) with which the least-squares slope of f on u, over the
    samples u_0 < ... < u_m, is the mean of the secant slopes (f_{j+1} - f_j) / (u_{j+1} -
    u_j): w_j = (u_{j+1} - u_j) sum_{i > j} (u_i - u-bar) / sum_i (u_i - u-bar)^2.

    Why: with f_i = f_0 + sum_{j < i} s_j du_j, the slope sum_i (u_i - u-bar) f_i / S
    regroups into sum_j s_j du_j sum_{i > j} (u_i - u-bar) / S; the tail sums of centred
    sorted values are >= 0, and the weights sum to sum_i (u_i - u-bar)(u_i - u_0) / S = 1.
    So a fit of ln T on ln t over ANY window is a positively weighted mean of the local
    slope inside it and can never exceed the local slope's largest value there."""
    u = np.asarray(u, dtype=float)
    if u.size < 2 or np.any(np.diff(u) <= 0):
        raise ValueError("need at least 2 strictly increasing abscissae")
    c = u - u.mean()
    tails = np.cumsum(c[::-1])[::-1][1:]  # sum_{i > j} c_i for j = 0 .. m - 1
    return np.diff(u) * tails / np.sum(c**2)


def max_window_alpha(t, T, min_decades=0.5, points_per_decade=10):
    """The largest least-squares exponent alpha = -slope of ln T on ln t over any window of
    at least `min_decades`, windows on the log bins of ``fit.local_slope`` (a grid of
    1 / points_per_decade decades). Returns dict(alpha, t_min, t_max)."""
    t, T = np.asarray(t, dtype=float), np.asarray(T, dtype=float)
    ok = (t > 0) & (T > 0)
    u, f = np.log(t[ok]), np.log(T[ok])
    edges = np.arange(math.floor(u[0] / math.log(10) * points_per_decade),
                      math.ceil(u[-1] / math.log(10) * points_per_decade) + 1)
    bins = edges * math.log(10) / points_per_decade
    k = np.searchsorted(u, bins)
    # prefix sums: every window's regression in O(1)
    cs = [np.concatenate([[0.0], np.cumsum(a)]) for a in (np.ones_like(u), u, f, u * u, u * f)]
    best = {"alpha": -math.inf, "t_min": math.nan, "t_max": math.nan}
    span = int(round(min_decades * points_per_decade))
    for i in range(k.size):
        for j in range(i + span, k.size):
            n, su, sf, suu, suf = (c[k[j]] - c[k[i]] for c in cs)
            if n < 3:
                continue
            den = n * suu - su * su
            if den <= 0:
                continue
            alpha = -(n * suf - su * sf) / den
            if alpha > best["alpha"]:
                best = {"alpha": float(alpha), "t_min": float(math.exp(bins[i])),
                        "t_max": float(math.exp(bins[j]))}
    return best


def slope_grid(curves, gamma, points_per_decade=10, window_decades=0.5):
    """Each replica's local slope (``fit.local_slope``) on a common grid of gamma t (the
    points 10^(k / points_per_decade)), by linear interpolation in ln gamma t inside the
    replica's own range (NaN outside). Returns (gamma_t grid, array replicas x grid)."""
    per = []
    for t, T in curves:
        tc, s = local_slope(t, T, points_per_decade=points_per_decade,
                            window_decades=window_decades)
        per.append((np.log(gamma * tc), s))
    lo = min(u[0] for u, _ in per)
    hi = max(u[-1] for u, _ in per)
    step = math.log(10) / points_per_decade
    grid = np.arange(math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9) + 1) * step
    out = np.full((len(per), grid.size), np.nan)
    for r, (u, s) in enumerate(per):
        inside = (grid >= u[0] - 1e-12) & (grid <= u[-1] + 1e-12)
        out[r, inside] = np.interp(grid[inside], u, s)
    return np.exp(grid), out


def master_slope(cases, **slope_kw):
    """The local slope against gamma t of one density from every gamma together.

    cases: {gamma: curves}. Per grid point (``slope_grid``): `slope` the mean over every
    replica of every gamma that covers it, `slope_err` the Student-t 68 % half-width of
    that mean, `n` replicas, `n_gamma` gammas, `gamma_spread` the largest minus the
    smallest per-gamma mean (how well the curves collapse). Also one row set per gamma
    (curve = its gamma) with its own replicas. Returns a DataFrame with columns curve,
    gamma_t, slope, slope_err, n, n_gamma, gamma_spread."""
    grids = {g: slope_grid(c, g, **slope_kw) for g, c in cases.items()}
    step = {round(math.log10(x), 6) for gt, _ in grids.values() for x in gt}
    keys = sorted(step)
    rows = []
    table = {g: dict(zip((round(math.log10(x), 6) for x in gt), s.T)) for g, (gt, s) in
             grids.items()}
    for key in keys:
        per_gamma = {g: v[key][np.isfinite(v[key])] for g, v in table.items() if key in v}
        per_gamma = {g: v for g, v in per_gamma.items() if v.size}
        for g, v in per_gamma.items():
            rows.append(_slope_row(f"gamma={g:g}", 10**key, v, 1, 0.0))
        if per_gamma:
            every = np.concatenate(list(per_gamma.values()))
            means = [v.mean() for v in per_gamma.values()]
            rows.append(_slope_row("all", 10**key, every, len(per_gamma),
                                   float(max(means) - min(means))))
    return pd.DataFrame(rows)


def _slope_row(curve, gt, values, n_gamma, spread):
    mean, sem, n = replica_mean(values)
    return {"curve": curve, "gamma_t": float(gt), "slope": mean,
            "slope_err": t_quantile_err(sem, n), "n": n, "n_gamma": n_gamma,
            "gamma_spread": spread}


def crossings(gt, s, err, target):
    """Every crossing of a slope curve s(gamma t) with `target`.

    Each crossing by linear interpolation in ln gamma t between the bracketing grid
    points; its error by the delta method, d ln(gamma t) = err / |ds / d ln gamma t| (the
    curve's replica error over its local steepness; large near a peak). Returns a list of
    dicts (gt_cross, gt_cross_err, ln_gt_err, direction 'rising' / 'falling')."""
    gt, s, err = (np.asarray(a, dtype=float) for a in (gt, s, err))
    ok = np.isfinite(s)
    gt, s, err = gt[ok], s[ok], err[ok]
    u = np.log(gt)
    d = s - target
    out = []
    for i in np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0):
        f = d[i] / (d[i] - d[i + 1])
        lg = u[i] + f * (u[i + 1] - u[i])
        deriv = (s[i + 1] - s[i]) / (u[i + 1] - u[i])
        e = np.nanmax(err[i:i + 2])
        ln_err = e / abs(deriv) if deriv else math.inf
        out.append({"gt_cross": float(math.exp(lg)),
                    "gt_cross_err": float(math.exp(lg) * ln_err),
                    "ln_gt_err": float(ln_err),
                    "direction": "rising" if deriv > 0 else "falling"})
    return out
