"""Fig. 5's statistics over independent replicas: the steady window, the mean T with its
replica error, the steady and late profiles, and the numbers that decide the panels'
claims (rule fig5 reads the runs, calls `panel_stats`, tabulates and plots); Fig. 6's
exponential profiles over the same windows (`profiles_from`, `decay_length`).

Per panel (one case, R replicas on one sampling grid):
  window     the steady rule of ``steady.steady_window`` applied to the replica-mean T(t),
             its drift test with replica errors (R = 1: the run's own T(t), blocking);
             n_steady_replicas counts the replicas that pass the rule alone.
  T_mean     replica mean of each replica's time average over the window; T_err the
             Student-t 68 % half-width of that mean (``windows.t_quantile_err``: 1.20 sem
             for R = 4), T_sem the plain standard error. R = 1: Flyvbjerg-Petersen
             blocking of the window (a lower bound when it finds no plateau).
  profiles   rho(X)/rho-bar and T(X) over the window (``steady.steady_profiles`` per
             replica), their replica mean and t-quantile error (R = 1: sem over segments).
  late state the last `late_fraction` of the run (whole segments, at least one): the
             same profiles, T_late (replica mean and t error), tenths of the density
             (the fraction of particles per tenth of the box, uniform 0.1 each); the
             late exponent -d ln T / d ln t is the least-squares slope of ln T on ln t
             over the run's second half (per replica; replica mean and t error).
  flatness   T_drop = (T of the left-most tenth - T of the right-most tenth) / T_mean over
             the window, per replica (replica mean and t error); mirror_corr the Pearson
             correlation of the mean T(X) and rho(X) profiles (-1: mirror images, constant
             pressure rho T).
Rules of the claims (`RULES`, also in the provenance):
  flat:      |T_drop| <= FLAT_TOL (the temperature changes by at most 10 % across the box);
  equal:     |T_a - T_d| <= N_SIGMA x their combined t errors;
  uniform:   ``clump.is_uniform`` on the late tenths (each within 3 errors of 0.1);
  cools_to_zero: the late state still cools (late exponent > N_SIGMA errors above 0) and
             T_late <= COLD_T x T_wall, or, when a steady state exists, its T <= COLD_T x
             T_wall;
  clump:     ``clump.wall_clump`` on the late tenths.
"""

import math

import numpy as np

from ..stats.analysis import replica_mean
from .clump import N_SIGMA, is_uniform, wall_clump
from ..stats.fit import fit_exponential_profile
from .steady import steady_profiles, steady_window
from .windows import t_quantile_err

FLAT_TOL = 0.1
COLD_T = 0.1
RULES = {
    "window": "granular1d.paper.steady.steady_window on the replica-mean T(t)",
    "errors": "Student-t 68 % half-width of the replica mean (one replica: blocking)",
    "flat": f"|T_drop| <= {FLAT_TOL}, T_drop = (T(left tenth) - T(right tenth)) / T_mean",
    "equal": f"|difference| <= {N_SIGMA} x combined t errors",
    "uniform": "late tenths of the density each within 3 x max(err, sqrt(0.09 / (N R))) "
               "of 0.1 (granular1d.paper.clump.is_uniform)",
    "cools_to_zero": f"late exponent > {N_SIGMA} errors above 0 and T_late <= {COLD_T} "
                     f"T_wall (steady: T_mean <= {COLD_T} T_wall)",
}


def _stack(reps, name):
    arrays = [np.asarray(series[name], dtype=float) for series, _, _ in reps]
    if len({a.shape for a in arrays}) != 1:
        raise ValueError(f"replicas differ in the length of {name!r}: "
                         f"{sorted({a.shape for a in arrays})}")
    return np.stack(arrays)


def _mean_err(values):
    """(mean, t-quantile error, sem, n) of per-replica values (errors NaN for one)."""
    mean, sem, n = replica_mean(values)
    return mean, t_quantile_err(sem, n), sem, n


def replica_profiles(reps, first, N):
    """Replica-mean rho and T profiles over segments first.. with their errors."""
    profs = [steady_profiles(series, first, N) for series, _, _ in reps]
    rho = np.stack([p["rho"] for p in profs])
    T = np.stack([p["T"] for p in profs])
    out = {"x": profs[0]["x"], "rho_reps": rho, "T_reps": T,
           "rho": rho.mean(axis=0), "T": np.nanmean(T, axis=0)}
    if len(reps) >= 2:
        n = len(reps)
        for name, a in (("rho", rho), ("T", T)):
            sem = np.nanstd(a, axis=0, ddof=1) / math.sqrt(n)
            out[f"{name}_err"] = np.array([t_quantile_err(s, n) for s in sem])
    else:
        out["rho_err"], out["T_err"] = profs[0]["rho_err"], profs[0]["T_err"]
    return out


def tenths(rho):
    """Fraction of the particles in each tenth of the box from a profile rho(X)/rho-bar
    on equal bins (a multiple of 10)."""
    rho = np.asarray(rho, dtype=float)
    if rho.shape[-1] % 10:
        raise ValueError(f"profile of {rho.shape[-1]} bins: needs a multiple of 10")
    return rho.reshape(*rho.shape[:-1], 10, -1).mean(axis=-1) / 10.0


def _tenth_T(rho, T):
    """Density-weighted T of the left-most and right-most tenth of one profile."""
    r, t = tenths(rho) * 10, np.asarray(T, dtype=float)
    nb = t.size // 10
    w = np.asarray(rho, dtype=float)
    left = np.nansum((w * t)[:nb]) / w[:nb].sum()
    right = np.nansum((w * t)[-nb:]) / w[-nb:].sum()
    return left, right, r


def late_exponent(t, T):
    """-d ln T / d ln t: minus the least-squares slope of ln T on ln t (t > 0, T > 0)."""
    ok = (t > 0) & (T > 0)
    if ok.sum() < 3:
        return math.nan
    return float(-np.polyfit(np.log(t[ok]), np.log(T[ok]), 1)[0])


def panel_stats(reps, z_max=3.0, min_segments=4, late_fraction=0.2):
    """The statistics of one panel's replicas (module docstring) as a flat dict plus the
    arrays 'window', 'profiles', 'late_profiles', 't', 'T_reps'."""
    series0, _, params = reps[0]
    t = np.asarray(series0["t"], dtype=float)
    T_reps = _stack(reps, "T")
    seg_start = np.asarray(series0["segment_t_start"], dtype=float)
    T_bar = T_reps.mean(axis=0)
    w = steady_window(t, T_bar, seg_start, z_max=z_max, min_segments=min_segments,
                      T_replicas=T_reps)
    n_steady = sum(bool(steady_window(t, T, seg_start, z_max=z_max,
                                      min_segments=min_segments)["steady"]) for T in T_reps)
    tol = 1e-9 * max(1.0, float(seg_start[-1]))
    in_window = t >= w["t_steady"] - tol
    R = len(reps)
    T_mean, T_err, T_sem, _ = _mean_err(T_reps[:, in_window].mean(axis=1))
    if R == 1:
        T_err = T_sem = w["T_err"]
        method = "blocking of one replica" + ("" if w["T_plateau"] else
                                              " (no plateau: a lower bound)")
    else:
        method = f"Student-t 68 % half-width of {R} replica means"
    N = params["N"]
    prof = replica_profiles(reps, w["first_segment"], N)
    n_seg = seg_start.size
    first_late = n_seg - max(1, int(round(late_fraction * n_seg)))
    late = replica_profiles(reps, first_late, N)
    in_late = t >= seg_start[first_late] - tol
    T_late, T_late_err, _, _ = _mean_err(T_reps[:, in_late].mean(axis=1))
    half = t >= 0.5 * t[-1]
    slope, slope_err, _, _ = _mean_err([late_exponent(t[half], T[half]) for T in T_reps])
    drops = []
    for rho_k, T_k, Tm in zip(prof["rho_reps"], prof["T_reps"], T_reps[:, in_window].mean(1)):
        left, right, _ = _tenth_T(rho_k, T_k)
        drops.append((left - right) / Tm)
    T_drop, T_drop_err, _, _ = _mean_err(drops)
    late_tenths = tenths(late["rho_reps"])
    summary = {}
    for k in range(10):
        summary[f"tenth{k}"], summary[f"tenth{k}_err"], _, _ = _mean_err(late_tenths[:, k])
        if R == 1:  # no replica spread: the segments' sem of the profile, summed per tenth
            nb = late["rho"].size // 10
            summary[f"tenth{k}_err"] = float(np.sqrt(np.sum(
                late["rho_err"][k * nb:(k + 1) * nb] ** 2)) / nb / 10.0)
    uniform, max_dev = is_uniform(summary, N, R)
    clump = wall_clump(summary)
    rho_c = prof["rho"] - prof["rho"].mean()
    T_c = prof["T"] - np.nanmean(prof["T"])
    norm = math.sqrt(np.nansum(rho_c**2) * np.nansum(T_c**2))
    mirror = float(np.nansum(rho_c * T_c) / norm) if norm > 0 else math.nan
    T_wall = params.get("T_wall", 1.0)
    still_cooling = bool(np.isfinite(slope_err) and slope > N_SIGMA * slope_err)
    cold = (T_mean if w["steady"] else T_late) <= COLD_T * T_wall
    return {
        "window": w, "profiles": prof, "late_profiles": late, "t": t, "T_reps": T_reps,
        "n_replicas": R, "n_steady_replicas": int(n_steady),
        "T_mean": T_mean, "T_err": T_err, "T_sem": T_sem, "err_method": method,
        "t_late": float(seg_start[first_late]), "T_late": T_late, "T_late_err": T_late_err,
        "late_exponent": slope, "late_exponent_err": slope_err,
        "still_cooling": still_cooling,
        "cools_to_zero": bool(cold and (w["steady"] or still_cooling)),
        "T_drop": T_drop, "T_drop_err": T_drop_err, "flat": bool(abs(T_drop) <= FLAT_TOL),
        "mirror_corr": mirror,
        "late_frac_right": summary["tenth9"], "late_frac_right_err": summary["tenth9_err"],
        "late_uniform": uniform, "late_max_tenth_deviation": max_dev,
        "late_rho_wall": float(late["rho"][-1]), "late_clump": clump["clump"],
        "late_clump_rule": clump["rule"],
        **{f"late_tenth{k}": summary[f"tenth{k}"] for k in range(10)},
    }


def difference(a, b):
    """(a - b, combined error, z) of two panels' T_mean with their T_err."""
    d = a["T_mean"] - b["T_mean"]
    err = math.hypot(a["T_err"], b["T_err"])
    return d, err, d / err if err > 0 else math.nan


def profiles_from(reps, t_steady):
    """``replica_profiles`` over the segments from the one that starts at t_steady (Fig. 6:
    the steady window found for Fig. 5)."""
    series, _, params = reps[0]
    first = int(np.searchsorted(series["segment_t_start"], t_steady * (1 - 1e-12)))
    return replica_profiles(reps, first, params["N"])


def decay_length(x, T, T_err, x_range, L):
    """Fig. 6's exponential T(X) = T0 exp(-X / l) on x = X/L in `x_range`
    (``fit.fit_exponential_profile``, weighted by T_err, absolute_sigma) of one profile in
    a box of length L. Returns (columns, fit): slope = d ln T / d(X/L) = -1/l with
    slope_err = l_err / l^2, l and l_err in units of L, l_err_scaled = l_err x
    sqrt(max(chi2_red, 1)) (allowing for a misfit of the straight line), l_abs = l L, T0,
    chi2_red, n_points; a profile that cannot be fitted (e.g. does not decay) gives NaN
    lengths, fit None and fit_error saying why."""
    try:
        f = fit_exponential_profile(x, T, T_err, x_range=x_range)
    except ValueError as err:
        return {"slope": np.nan, "l": np.nan, "l_err": np.nan, "fit_error": str(err)}, None
    return {"slope": -1.0 / f["l"], "slope_err": f["l_err"] / f["l"] ** 2,
            "l": f["l"], "l_err": f["l_err"],
            "l_err_scaled": f["l_err"] * np.sqrt(max(f["chi2_red"], 1.0)),
            "l_abs": f["l"] * L, "l_abs_err": f["l_err"] * L,
            "T0": f["T0"], "T0_err": f["T0_err"], "chi2_red": f["chi2_red"],
            "n_points": f["n_points"], "fit_error": ""}, f
