"""Cooling laws: the window policy of Table II and the rigid Eq. (17) / Haff check.

- ``alpha_fit``: the exponent alpha of T ~ t^-alpha from a case's replicas over ONE common
  window: the scene's `window_gamma_t` when given (in units of gamma t), else the automatic
  rule of ``fit.power_law_window`` (longest stretch where the local slope is flat within
  rel_tol), else, with `fallback: last_decade`, the run's last decade.
- ``table2``: alpha per soft case with its replica error, the window systematic alpha_sys
  and the local slope's spread inside the window (``fit.slope_spread``), against the paper.
- ``haff_rate``: C of T = T0 / (1 + C t)^2 for 1D point particles cooling homogeneously
  from ideal-gas positions: dT/dt = -8 rho e (1 - e) T^(3/2) / sqrt(pi), so
  C = 4 rho e (1 - e) sqrt(T0 / pi); ``eq17_rate`` is Eq. (17) as printed, 2 e rho U0
  (U0 the mean speed at t = 0), sqrt(2) (1 - e) times slower for a Maxwellian start.
- ``eq17_table``: per rigid case C fitted while the gas cools homogeneously
  (t <= haff_window / C_haff), alpha as the slope of ln T against ln(1 + C t) over
  C t >= late_window (``fit.late_exponent``; alpha_sys its change from a start ten times
  later), and a straight line in ln T - ln t over the automatic window (biased low).
  alpha_free is the exponent the report judges: T0 / (1 + t / tau)^alpha fitted per replica
  with T0, tau and alpha free over C_haff t >= free_window to the run's end
  (``fit.fit_cooling_law_free``: no bias from a tau fixed early), its error the replicas'
  standard error, alpha_free_sys its change when the window starts ten times later.
  Beside it, whether the gas cools homogeneously with a drifting prefactor: the rate
  coefficient (d T^(-1/2) / dt over Haff's Maxwellian rate) over the window's first and the
  run's last decade, the Haff rate of the final speeds (``speed_factor``) and the ratio of
  the two at the end, the local exponent over the last decade and the spread of the gaps
  between neighbours (``gap_spread``: 1 for uniform scatter).
"""

import math

import numpy as np
import pandas as pd
from scipy import stats

from ..engine.cost import haff_rate  # the engine layer needs it too (the work estimate)
from ..stats.analysis import replica_mean, z_score
from ..pipeline.collect import cooling_curves, wall_seconds
from ..stats.fit import fit_cooling_law, fit_cooling_law_free, fit_power_law_replicas, late_exponent


def eq17_rate(rho, e, U0):
    """C of Eq. (17) as printed: 2 e rho U0."""
    return 2.0 * e * rho * U0


def alpha_fit(curves, gamma, fit_cfg):
    """fit.fit_power_law_replicas over the window the policy picks (module docstring);
    the result's window_source names the rule that chose it. ValueError when none fits."""
    cfg = dict(fit_cfg)
    fixed = cfg.pop("window_gamma_t", None)
    fallback = cfg.pop("fallback", None)
    window = None if fixed is None else (fixed[0] / gamma, fixed[1] / gamma)
    source = "config window_gamma_t" if fixed else "automatic flat local slope"
    try:
        res = fit_power_law_replicas(curves, window=window, **cfg)
    except ValueError:
        if window is not None or fallback != "last_decade":
            raise
        t_end = curves[0][0][-1]
        res = fit_power_law_replicas(curves, window=(t_end / 10, t_end), **cfg)
        source = "last decade (no flat local slope)"
    return {**res, "window_source": source}


def table2(runs, paper, fit_cfg):
    """Table II as a DataFrame, sorted by (rho, gamma); `paper` is config/paper.yaml's
    table2 list. z against the paper's value (no error bar given) uses
    hypot(alpha_err, alpha_sys)."""
    ref_of = {(row["rho"], row["gamma"]): row["alpha"] for row in paper}
    rows = []
    for case, reps in runs.items():
        params = reps[0][2]
        rho, gamma = params["rho"], params["gamma"]
        curves = cooling_curves(reps)
        try:
            res = alpha_fit(curves, gamma, fit_cfg)
        except ValueError as err:  # no window: say so rather than fit garbage
            res = {key: np.nan for key in ("alpha", "alpha_err", "alpha_sys", "slope_spread",
                                           "t_min", "t_max")}
            res.update(err_method="none", window_source=f"no window: {err}")
        ref = ref_of.get((rho, gamma), np.nan)
        rows.append({
            "system": "soft", "rho": rho, "gamma": gamma, "paper_alpha": ref,
            "alpha": res["alpha"], "alpha_err": res["alpha_err"],
            "z": z_score(res["alpha"], np.hypot(res["alpha_err"], res["alpha_sys"]), ref, 0.0),
            "fit_t_min": res["t_min"], "fit_t_max": res["t_max"], "n_replicas": len(reps),
            "wall_s": wall_seconds(reps), "fit_gt_min": gamma * res["t_min"],
            "fit_gt_max": gamma * res["t_max"], "gt_end": gamma * reps[0][0]["t"][-1],
            "alpha_sys": res["alpha_sys"], "slope_spread": res["slope_spread"],
            "err_method": res["err_method"], "window_source": res["window_source"],
            "case": case,
        })
    return pd.DataFrame(rows).sort_values(["rho", "gamma"])


K_GAUSS = 8.0 / math.sqrt(math.pi)  # Maxwellian <|v_i - v_j|^3> / T^(3/2)


def speed_factor(v):
    """The homogeneous cooling rate of a rigid gas between reflecting walls with the speeds
    |v| over Haff's Maxwellian rate: a pair of speeds a, b meets once per flight with
    relative speed |a - b| and once with a + b, so the rate is the mean over pairs of
    (|a - b|^3 + (a + b)^3) / 2, over T^(3/2) and K_GAUSS (1 for a Maxwellian)."""
    a = np.abs(np.asarray(v, dtype=float))
    A, B = a[:, None], a[None, :]
    g = 0.5 * (np.abs(A - B) ** 3 + (A + B) ** 3)
    np.fill_diagonal(g, 0.0)
    return float(g.sum() / (a.size * (a.size - 1)) / np.mean(a * a) ** 1.5 / K_GAUSS)


def rate_factor(t, T, C_haff, T0, t_range):
    """d T^(-1/2) / dt over t_range (a straight line: Haff's law is one) over Haff's
    Maxwellian rate C_haff / sqrt(T0): the rate coefficient the gas cools with there."""
    sel = (t >= t_range[0]) & (t <= t_range[1])
    return float(stats.linregress(t[sel], T[sel] ** -0.5).slope * math.sqrt(T0) / C_haff)


def gap_spread(x, L):
    """var / mean^2 of the gaps between neighbours and walls: 1 for particles scattered
    uniformly at random (exponential gaps), more when they cluster."""
    gaps = np.diff(np.concatenate([[-0.5 * L], np.sort(x), [0.5 * L]]))
    return float(gaps.var() / gaps.mean() ** 2)


def free_law(C, curves, t_start):
    """fit.fit_cooling_law_free of every replica over t >= t_start (to the run's end), tau
    started at 1 / C of that replica."""
    return [fit_cooling_law_free(t, T, t_range=(t_start, math.inf), tau0=1.0 / c)
            for c, (t, T) in zip(C, curves)]


def eq17_table(runs, fit_cfg):
    """The Eq. (17) check per rigid case as a DataFrame (module docstring); `fit_cfg` holds
    haff_window, late_window and free_window."""
    rows = []
    for case, reps in runs.items():
        p = reps[0][2]
        rho = p["N"] / p["L"]
        curves = cooling_curves(reps)
        C_haff = haff_rate(rho, p["e"], p["T0"])
        t_fit = fit_cfg["haff_window"] / C_haff
        C = [fit_cooling_law(t, T, t_range=(0, t_fit))["C"] for t, T in curves]
        C17 = [eq17_rate(rho, p["e"], a["U0"]) for _, a, _ in reps]
        C_mean, C_err, n = replica_mean(C)
        ratio, ratio_err, _ = replica_mean(np.divide(C, C17))
        late = fit_cfg["late_window"]
        alpha, alpha_err, _ = replica_mean([late_exponent(t, T, c, late)
                                            for c, (t, T) in zip(C, curves)])
        alpha_later = replica_mean([late_exponent(t, T, c, 10 * late)
                                    for c, (t, T) in zip(C, curves)])[0]
        alpha_sys = abs(alpha - alpha_later)
        t_free = fit_cfg["free_window"] / C_haff
        free = free_law(C, curves, t_free)
        a_free, a_free_err, _ = replica_mean([f["alpha"] for f in free])
        a_free_sys = abs(a_free - replica_mean([f["alpha"] for f in
                                                free_law(C, curves, 10 * t_free)])[0])
        tau, tau_err, _ = replica_mean([f["tau"] for f in free])
        # the homogeneous-cooling check: the rate coefficient over the window's first and
        # last decades, the Haff rate of the final speeds, the local exponent at the end
        t_end = p["t_end"]
        first = replica_mean([rate_factor(t, T, C_haff, p["T0"], (t_free, 10 * t_free))
                              for t, T in curves])
        last = replica_mean([rate_factor(t, T, C_haff, p["T0"], (t_end / 10, t_end))
                             for t, T in curves])
        speeds = replica_mean([speed_factor(s["v_final"]) for s, _, _ in reps])
        homogeneous = replica_mean([rate_factor(t, T, C_haff, p["T0"], (t_end / 10, t_end))
                                    / speed_factor(s["v_final"])
                                    for (t, T), (s, _, _) in zip(curves, reps)])
        alpha_last = replica_mean([late_exponent(t, T, 1.0 / f["tau"], t_end / 10 / f["tau"])
                                   for f, (t, T) in zip(free, curves)])
        gaps = replica_mean([gap_spread(s["x_final"], p["L"]) for s, _, _ in reps])
        try:
            pw = fit_power_law_replicas(curves)
        except ValueError:  # no flat window for the straight line: report none
            pw = {"alpha": np.nan, "alpha_err": np.nan, "t_min": np.nan, "t_max": np.nan}
        rows.append({
            "system": "rigid", "N": p["N"], "e": p["e"], "alpha": alpha,
            "alpha_err": alpha_err, "alpha_sys": alpha_sys,
            "z_alpha": (alpha - 2.0) / np.hypot(alpha_err, alpha_sys),
            "alpha_expected": 2.0, "alpha_line": pw["alpha"], "alpha_line_err": pw["alpha_err"],
            "alpha_window_Ct_min": late, "haff_fit_t_max": t_fit, "C": C_mean, "C_err": C_err,
            "C_eq17": float(np.mean(C17)), "ratio_to_eq17": ratio, "ratio_err": ratio_err,
            "C_haff": C_haff, "ratio_to_haff": C_mean / C_haff,
            "eq17_holds": bool(abs(ratio - 1) < 3 * ratio_err), "fit_t_min": pw["t_min"],
            "fit_t_max": pw["t_max"], "n_replicas": n, "wall_s": wall_seconds(reps),
            "case": case,
            "alpha_free": a_free, "alpha_free_err": a_free_err, "alpha_free_sys": a_free_sys,
            "z_free": (a_free - 2.0) / np.hypot(a_free_err, a_free_sys),
            "tau_free": tau, "tau_free_err": tau_err,
            "C_tau_free": float(np.mean([c * f["tau"] for c, f in zip(C, free)])),
            "free_window_Ct_min": fit_cfg["free_window"],
            "rate_first": first[0], "rate_first_err": first[1],
            "rate_last": last[0], "rate_last_err": last[1],
            "speed_rate_end": speeds[0], "speed_rate_end_err": speeds[1],
            "rate_to_speeds_end": homogeneous[0], "rate_to_speeds_end_err": homogeneous[1],
            "alpha_last_decade": alpha_last[0], "alpha_last_decade_err": alpha_last[1],
            "gap_spread_end": gaps[0], "gap_spread_end_err": gaps[1],
        })
    return pd.DataFrame(rows)
