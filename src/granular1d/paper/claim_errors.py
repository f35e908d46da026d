"""The error of every number the report judges against averaging time and CPU seconds,
and the time-step checks of the cooling exponent and of Fig. 5 (e) (rule error_vs_cost).

Each claim is rebuilt from the run files its own artifact reads, with that artifact's
rule for the averaged part (transient excluded):
- Table I rigid: T over t >= t_eq; soft: T over the paper's 5e5 steps after each
  replica's MSER-5 truncation (granular1d.paper.temperatures); Fig. 2: T after eq_steps;
  Fig. 5: T over each replica's steady window (granular1d.paper.steady.steady_window);
  energy loading: energy per boundary event over the steady window's segments, the
  stochastic wall's over the wall particle's, per gamma. These are time averages:
  convergence.subwindow_errors (disjoint windows of the averaged part).
- Eq. (17): C / C_17 and alpha_free per replica (as granular1d.paper.cooling.eq17_table); Table II:
  alpha per replica over table2.csv's window, and the peak and the paper-alpha crossing of
  the local slope of the replica-mean curve (granular1d.paper.windows.slope_crossing). These are
  one number per replica or per replica set: convergence.error_vs_groups.
Rows of the long table: one per claim and level (avg_time = averaging time per replica,
avg_time_total = over all replicas of the estimate, sim_time and cpu_s with the
transient, CPU pro rata of the engine's work: steps of an adaptive soft run, collisions
of a cooling rigid gas, else time). ``fit_rows``: per claim the fitted slope of ln err
against ln avg_time_total with its 95 % interval, beside -1/2.
"""

import math

import numpy as np
import pandas as pd

from ..stats.analysis import NotEquilibratedError, equilibration_index, mean_curve, replica_mean
from ..pipeline.collect import cooling_curves
from ..stats.convergence import (compare, cpu_seconds, error_vs_groups, fit_error_slope, fit_levels,
                                 jackknife, run_length, subwindow_errors)
from .cooling import eq17_rate, free_law, haff_rate
from ..engine.walls import LABELS, THERMOSTATS
from ..stats.fit import fit_cooling_law, fit_power_law
from .steady import LOADING_PAIR, steady_window
from .windows import slope_crossing


def work_fraction(series, params, t):
    """Share of a run's engine work done by time t: soft adaptive runs by steps (from the
    recorded step h), rigid inelastic gases between reflecting walls by collisions
    (ln(1 + C t) / ln(1 + C t_end), Haff's law), otherwise by time."""
    t_run = run_length(params)
    if t >= t_run:
        return 1.0
    if params.get("h_mode") == "adaptive" and "h" in series:
        steps = np.concatenate([[0.0], np.cumsum(np.diff(series["t"]) / series["h"][1:])])
        return float(np.interp(t, series["t"], steps) / steps[-1])
    if params.get("thermostat") == "reflecting" and params.get("e", 0) > 0:
        C = haff_rate(params["N"] / params["L"], params["e"], params["T0"])
        return math.log1p(C * t) / math.log1p(C * t_run)
    return t / t_run


def _cpu(rep, t):
    series, attrs, params = rep
    return cpu_seconds(attrs) * work_fraction(series, params, t)


def stationary_claim(claim, quantity, case, reps, parts, starts, dt, *, weights=None,
                     smallest=8, measure="T"):
    """(rows, summary) of a time average over `parts` (per replica, from time `starts`,
    dt per sample; weights: a ratio estimator's denominators)."""
    levels = subwindow_errors(parts, weights, smallest)
    R = len(parts)
    rows = [{"claim": claim, "measure": measure, "quantity": quantity, "case": case,
             "estimator": "sub-windows", "n_replicas": R, "n_estimates": lv["n_windows"],
             "avg_time": lv["n_samples"] * dt, "avg_time_total": R * lv["n_samples"] * dt,
             "sim_time": float(sum(s + lv["n_samples"] * dt for s in starts)),
             "cpu_s": float(sum(_cpu(rep, s + lv["n_samples"] * dt)
                                for rep, s in zip(reps, starts))),
             "value": lv["mean"], "err": lv["err"], "err_rel_unc": lv["err_rel_unc"],
             "n_over_tau": lv["n_over_tau"]} for lv in levels]
    values = [p.sum() / (p.size if weights is None else w.sum())
              for p, w in zip(parts, weights or parts)]
    value, sem, _ = replica_mean(values)
    full = {"claim": claim, "measure": measure, "quantity": quantity, "case": case,
            "estimator": "sub-windows", "n_replicas": R, "value": value, "err_full": sem,
            "err_full_source": "replica standard error" if R >= 2 else "",
            "avg_time_total_full": float(sum(p.size for p in parts) * dt),
            "cpu_s_full": float(sum(_cpu(rep, s + p.size * dt)
                                    for rep, s, p in zip(reps, starts, parts)))}
    return rows, full


def grouped_claim(claim, measure, quantity, case, reps, items, estimate, *, avg_time, t_needed,
                  full_err=None):
    """(rows, summary) of an estimate from replica sets: groups of n replicas (items, one
    per replica, estimate(list) -> number); avg_time per replica, t_needed the simulated
    time each replica must reach. full_err: the error of the all-replica estimate
    (default: the jackknife)."""
    levels = error_vs_groups(items, estimate)
    cpu_rep = float(np.mean([_cpu(rep, t_needed) for rep in reps]))
    rows = [{"claim": claim, "measure": measure, "quantity": quantity, "case": case,
             "estimator": "replica groups", "n_replicas": lv["n_replicas"],
             "n_estimates": lv["n_groups"], "avg_time": avg_time,
             "avg_time_total": lv["n_replicas"] * avg_time,
             "sim_time": lv["n_replicas"] * t_needed, "cpu_s": lv["n_replicas"] * cpu_rep,
             "value": lv["mean"], "err": lv["err"], "err_rel_unc": lv["err_rel_unc"],
             "n_over_tau": math.nan} for lv in levels]
    value, err = jackknife(items, estimate)
    if full_err is not None:
        err = full_err
    full = {"claim": claim, "measure": measure, "quantity": quantity, "case": case,
            "estimator": "replica groups", "n_replicas": len(items), "value": value,
            "err_full": err, "err_full_source": "replica standard error"
            if full_err is not None else "jackknife over replicas",
            "avg_time_total_full": len(items) * avg_time, "cpu_s_full": len(items) * cpu_rep}
    return rows, full


def table1_claims(rigid, soft, average_steps):
    """Table I's rows (granular1d.paper.temperatures' averaging rules)."""
    out = []
    for case, reps in rigid.items():
        p = reps[0][2]
        parts = [s["T"][s["t"] >= p["t_eq"]] for s, _, _ in reps]
        out.append(stationary_claim(f"table1.rigid.{case}", f"Table I rigid, {case}: mean T",
                                    case, reps, parts, [p["t_eq"]] * len(reps),
                                    p["sample_dt"]))
    for case, reps in soft.items():
        p = reps[0][2]
        parts, starts = [], []
        for s, _, _ in reps:
            try:
                start = equilibration_index(s["T"])
            except NotEquilibratedError:
                start = len(s["T"]) // 2
            parts.append(s["T"][start: start + average_steps // p["sample_every"]])
            starts.append(float(s["t"][start]))
        out.append(stationary_claim(f"table1.soft.{case}", f"Table I soft, {case}: mean T",
                                    case, reps, parts, starts, p["sample_every"] * p["h"]))
    return out


def fig2_claims(runs):
    """Fig. 2's system mean T (of T(t) after eq_steps; the figure's mean of 2<KE_i> is
    the same average over all steps)."""
    out = []
    for case, reps in runs.items():
        p = reps[0][2]
        t_eq = p["eq_steps"] * p["h"]
        parts = [s["T"][s["t"] > t_eq * (1 + 1e-12)] for s, _, _ in reps]
        out.append(stationary_claim("fig2.mean_ke_T", "Fig. 2: system mean T", case, reps,
                                    parts, [t_eq] * len(reps), p["sample_every"] * p["h"]))
    return out


def fig5_key(case):
    """config/paper.yaml's key of a Fig. 5 case's T: nh_gamma0.01 -> nh_gamma_0.01_T."""
    return case.replace("gamma", "gamma_", 1) + "_T"


def steady_windows(reps, rule):
    """steady_window of every replica (Fig. 5's rule, config fit block)."""
    return [steady_window(s["t"], s["T"], s["segment_t_start"], z_max=rule["z_max"],
                          min_segments=rule["min_segments"]) for s, _, _ in reps]


def fig5_claims(runs, rule):
    """Fig. 5's mean T of every panel over each replica's steady window."""
    out = []
    for case, reps in runs.items():
        p = reps[0][2]
        wins = steady_windows(reps, rule)
        parts = [s["T"][s["t"] >= w["t_steady"] * (1 - 1e-12)] for (s, _, _), w in
                 zip(reps, wins)]
        rows, full = stationary_claim(f"fig5.{fig5_key(case)}", f"Fig. 5 {case}: mean T "
                                      f"(steady window)", case, reps, parts,
                                      [w["t_steady"] for w in wins],
                                      p["sample_every"] * p["h"])
        full["steady"] = all(w["steady"] for w in wins)
        out.append((rows, full))
    return out


def _loading_parts(reps, rule):
    """Per replica: energies and event counts of the steady window's segments, its start
    and the segment duration."""
    wins = steady_windows(reps, rule)
    num, den, starts, dts = [], [], [], []
    for (s, _, p), w in zip(reps, wins):
        first = int(np.searchsorted(s["segment_t_start"], w["t_steady"] * (1 - 1e-12)))
        num.append(np.asarray(s["segment_boundary_energy_total"][first:], dtype=float))
        event = THERMOSTATS[p["thermostat"]].event
        den.append(np.asarray(s[f"segment_count_{event}"][first:], dtype=float))
        starts.append(w["t_steady"])
        dts.append(float(np.median(s["segment_t_end"] - s["segment_t_start"])))
    return num, den, starts, dts[0], all(w["steady"] for w in wins)


def energy_loading_claims(runs, rule):
    """Energy per boundary event, stochastic wall / wall particle + NH, at each gamma:
    windows of the same number of segments in both, relative errors combined."""
    by_gamma = {}
    for case, reps in runs.items():
        by_gamma.setdefault(reps[0][2]["gamma"], {})[reps[0][2]["thermostat"]] = reps
    out = []
    for gamma, pair in sorted(by_gamma.items()):
        if set(pair) != set(LOADING_PAIR):
            continue
        parts = {th: _loading_parts(pair[th], rule) for th in LOADING_PAIR}
        n = min(x.size for th in parts for x in parts[th][0])
        sizes = []
        while n >= 1:
            sizes.append(n)
            n //= 2
        lv = {th: {r["n_samples"]: r for r in
                   subwindow_errors(parts[th][0], parts[th][1], smallest=1)}
              for th in parts}
        dt = parts["stochastic"][3]
        rows = []
        for b in sizes:
            if not all(b in lv[th] for th in lv):
                continue
            st, nh = lv["stochastic"][b], lv["wall_particle_nh"][b]
            value = st["mean"] / nh["mean"]
            rel = math.hypot(st["err"] / st["mean"], nh["err"] / nh["mean"])
            R = st["n_replicas"]
            rows.append({"claim": "energy_loading", "measure": "ratio_per_event",
                         "case": f"gamma{gamma:g}",
                         "quantity": f"energy loading, gamma = {gamma:g}: per event, "
                                     f"{LABELS[LOADING_PAIR[0]]} / {LABELS[LOADING_PAIR[1]]}",
                         "estimator": "sub-windows", "n_replicas": R,
                         "n_estimates": min(st["n_windows"], nh["n_windows"]),
                         "avg_time": b * dt, "avg_time_total": R * b * dt,
                         "sim_time": float(sum(s + b * dt for th in parts
                                               for s in parts[th][2])),
                         "cpu_s": float(sum(_cpu(rep, s + b * dt) for th in parts
                                            for rep, s in zip(pair[th], parts[th][2]))),
                         "value": value, "err": abs(value) * rel,
                         "err_rel_unc": 1 / math.sqrt(2 * (min(st["n_windows"],
                                                               nh["n_windows"]) - 1)),
                         "n_over_tau": min(st["n_over_tau"], nh["n_over_tau"])})
        ratio = {th: np.mean([a.sum() / b_.sum() for a, b_ in zip(*parts[th][:2])])
                 for th in parts}
        full = {"claim": "energy_loading", "measure": "ratio_per_event",
                "case": f"gamma{gamma:g}",
                "quantity": rows[0]["quantity"] if rows else "", "estimator": "sub-windows",
                "n_replicas": len(pair["stochastic"]),
                "value": ratio["stochastic"] / ratio["wall_particle_nh"], "err_full": math.nan,
                "err_full_source": "",
                "avg_time_total_full": float(sum(x.size for x in parts["stochastic"][0]) * dt),
                "cpu_s_full": float(sum(_cpu(rep, run_length(rep[2])) for th in pair
                                        for rep in pair[th])),
                "steady": parts["stochastic"][4] and parts["wall_particle_nh"][4]}
        out.append((rows, full))
    return out


def eq17_claims(runs, fit):
    """C / C_17 and alpha_free (tau free) per replica, as granular1d.paper.cooling.eq17_table
    computes them."""
    out = []
    for case, reps in runs.items():
        p = reps[0][2]
        rho = p["N"] / p["L"]
        C_haff = haff_rate(rho, p["e"], p["T0"])
        t_fit = fit["haff_window"] / C_haff
        curves = cooling_curves(reps)
        C = [fit_cooling_law(t, T, t_range=(0, t_fit))["C"] for t, T in curves]
        ratio = [c / eq17_rate(rho, p["e"], a["U0"]) for c, (_, a, _) in zip(C, reps)]
        t_free = fit["free_window"] / C_haff
        alpha = [f["alpha"] for f in free_law(C, curves, t_free)]
        out.append(grouped_claim(f"eq17.prefactor.{case}", "C_ratio",
                                 f"Eq. (17) N = {p['N']}: C / C_17", case, reps, ratio,
                                 np.mean, avg_time=t_fit, t_needed=t_fit,
                                 full_err=replica_mean(ratio)[1]))
        out.append(grouped_claim(f"eq17.alpha.{case}", "alpha",
                                 f"rigid cooling N = {p['N']}: alpha", case, reps, alpha,
                                 np.mean, avg_time=p["t_end"] - t_free, t_needed=p["t_end"],
                                 full_err=replica_mean(alpha)[1]))
    return out


def _curve_stat(gamma, target, key):
    """estimate(list of (t, T)) -> slope_crossing(...)[key] of their mean curve."""
    def estimate(curves):
        return slope_crossing(*mean_curve(curves), gamma, target)[key]
    return estimate


def table2_claims(runs, table2, paper):
    """Table II per case: alpha per replica over table2.csv's window; the local slope's
    peak and (where the all-replica curve reaches it) the gamma t of the paper's alpha."""
    ref = {(r["rho"], r["gamma"]): r["alpha"] for r in paper}
    windows = table2.set_index("case")
    out = []
    for case, reps in runs.items():
        p = reps[0][2]
        curves = cooling_curves(reps)
        t_end = min(float(t[-1]) for t, _ in curves)
        key = f"table2.{case}"
        if case in windows.index and np.isfinite(windows.loc[case, "fit_t_min"]):
            lo, hi = windows.loc[case, ["fit_t_min", "fit_t_max"]]
            alphas = [fit_power_law(t, T, window=(lo, hi), diagnostics=False)["alpha"]
                      for t, T in curves]
            out.append(grouped_claim(key, "alpha_window", f"Table II {case}: alpha over gamma t "
                                     f"[{p['gamma'] * lo:.3g}, {p['gamma'] * hi:.3g}]", case,
                                     reps, alphas, np.mean, avg_time=hi - lo, t_needed=hi,
                                     full_err=replica_mean(alphas)[1]))
        target = ref.get((p["rho"], p["gamma"]), math.nan)
        peak = _curve_stat(p["gamma"], target, "slope_max")
        out.append(grouped_claim(key, "slope_max", f"Table II {case}: peak of the local slope",
                                 case, reps, curves, peak, avg_time=t_end, t_needed=t_end))
        cross = _curve_stat(p["gamma"], target, "gt_cross")
        if np.isfinite(cross(curves)):
            out.append(grouped_claim(key, "gt_cross", f"Table II {case}: gamma t where the "
                                     f"local slope reaches {target}", case, reps, curves, cross,
                                     avg_time=t_end, t_needed=t_end))
    return out


def fit_rows(claims):
    """One row per claim: the summary beside the fitted slope of ln err against ln
    avg_time_total (convergence.fit_levels, fit_error_slope); a one-replica claim's
    error is the fit's value at its whole averaging time when the slope is negative, else
    the longest window's (a lower bound; err_full_source says which)."""
    out, long_rows = [], []
    for rows, full in claims:
        if not rows:
            continue
        frame = pd.DataFrame(rows)
        if full["estimator"] == "sub-windows":
            mask, asymptotic = fit_levels(frame.n_over_tau.to_numpy())
        else:
            mask, asymptotic = np.ones(len(frame), dtype=bool), True
        frame["fitted"] = mask
        fit = fit_error_slope(frame.avg_time_total[mask], frame.err[mask],
                              frame.err_rel_unc[mask])
        row = {**full, **fit}
        # the same fit against CPU seconds (steeper: the transient is paid once)
        cpu = fit_error_slope(frame.cpu_s[mask], frame.err[mask], frame.err_rel_unc[mask])
        row.update({f"cpu_{k}": cpu[k] for k in ("slope", "ci_lo", "ci_hi")})
        if not np.isfinite(row["err_full"]) and fit["slope"] < 0:
            row["err_full"] = math.exp(fit["intercept"]
                                       + fit["slope"] * math.log(full["avg_time_total_full"]))
            row["err_full_source"] = "fit extrapolated to the whole window (one replica)"
        elif not np.isfinite(row["err_full"]):
            row["err_full"] = float(frame.err.iloc[0])
            row["err_full_source"] = ("longest measured window; the error does not fall "
                                      "with time: a lower bound (one replica)")
        row.update({
            "asymptotic": asymptotic,
            "n_over_tau_min_fitted": float(frame.n_over_tau[mask].min()),
            "avg_time_total_fit_min": float(frame.avg_time_total[mask].min()),
            "avg_time_total_fit_max": float(frame.avg_time_total[mask].max()),
            "minus_half_in_ci": bool(fit["ci_lo"] <= -0.5 <= fit["ci_hi"]),
            "time_factor_half_err": 2 ** (-1 / fit["slope"]) if fit["slope"] < 0
            else math.inf,
        })
        out.append(row)
        long_rows.append(frame)
    return pd.DataFrame(out), pd.concat(long_rows, ignore_index=True)


def check_same_physics(a, b, allowed):
    """ValueError naming every parameter but `allowed` where two runs differ."""
    diff = sorted(k for k in set(a) | set(b) if k not in allowed and a.get(k) != b.get(k))
    if diff:
        raise ValueError("time-step check: the runs differ in " + ", ".join(
            f"{k} ({a.get(k)!r} against {b.get(k)!r})" for k in diff))


def _estimate(h, reps, value, err, t_used):
    return {"h": h, "value": float(value), "err": float(err), "n_replicas": len(reps),
            "cpu_s": float(sum(_cpu(rep, t_used) for rep in reps))}


def cooling_timestep_checks(base, check, table2, paper):
    """Cooling at h_max of `check` (scene timestep_cooling) beside cooling_soft's runs of
    the same case (`base`), over their common span: alpha per replica over table2.csv's
    window (the common span's last decade when it does not fit), the local slope's peak
    and the paper-alpha crossing (jackknife errors)."""
    ref = {(r["rho"], r["gamma"]): r["alpha"] for r in paper}
    windows = table2.set_index("case")
    rows = []
    for case, reps_b in check.items():
        reps_a = base[case]
        pa, pb = reps_a[0][2], reps_b[0][2]
        check_same_physics(pa, pb, {"h_max", "t_end", "n_steps"})
        span = min(run_length(pa), run_length(pb))
        cut = [[(t[t <= span * (1 + 1e-9)], T[t <= span * (1 + 1e-9)])
                for t, T in cooling_curves(reps)] for reps in (reps_a, reps_b)]
        lo, hi = span / 10, span
        source = "last decade of the common span"
        if case in windows.index and windows.loc[case, "fit_t_max"] <= span * 1.001:
            lo, hi = windows.loc[case, ["fit_t_min", "fit_t_max"]]
            source = "table2.csv's window"
        g = pa["gamma"]
        extra = {"case": case, "check": "cooling h_max", "window_gamma_t":
                 f"[{g * lo:.3g}, {g * hi:.3g}] ({source})", "span_gamma_t": g * span}
        est = []
        for reps, curves, p in zip((reps_a, reps_b), cut, (pa, pb)):
            alphas = [fit_power_law(t, T, window=(lo, hi), diagnostics=False)["alpha"]
                      for t, T in curves]
            est.append(_estimate(p["h_max"], reps, *replica_mean(alphas)[:2], hi))
        rows.append(compare(f"{case}: alpha over gamma t {extra['window_gamma_t']}",
                            *est, **extra))
        target = ref.get((pa["rho"], g), math.nan)
        for key, what in (("slope_max", "peak of the local slope"),
                          ("gt_cross", f"gamma t where the local slope reaches {target}")):
            stat = _curve_stat(g, target, key)
            est = [_estimate(p["h_max"], reps, *jackknife(curves, stat), span)
                   for reps, curves, p in zip((reps_a, reps_b), cut, (pa, pb))]
            if all(np.isfinite(e["value"]) for e in est):
                rows.append(compare(f"{case}: {what}", *est, **extra))
    return rows


def fig5_timestep_checks(runs, reference):
    """Mean T over t >= t_eq of the same system (scene timestep_fig5) at two time steps,
    the larger (the pipeline's) first; `reference` is the Fig. 5 case's parameters."""
    by_h = sorted(runs.values(), key=lambda reps: -reps[0][2]["h"])
    pa, pb = by_h[0][0][2], by_h[-1][0][2]
    lengths = {"h", "n_steps", "t_end", "t_eq", "sample_dt", "sample_every", "eq_steps",
               "hist_bins"}
    check_same_physics(pa, pb, lengths)
    check_same_physics({k: v for k, v in reference.items() if k not in lengths},
                       {k: v for k, v in pa.items() if k in reference and k not in lengths},
                       set())
    est = []
    for reps in (by_h[0], by_h[-1]):
        p = reps[0][2]
        means = [s["T"][s["t"] >= p["t_eq"]].mean() for s, _, _ in reps]
        est.append(_estimate(p["h"], reps, *replica_mean(means)[:2], run_length(p)))
    return [compare(f"Fig. 5 (e) system: mean T over t = [{pa['t_eq']:g}, "
                    f"{run_length(pa):g}] from T0 = {pa['T0']:g}", *est,
                    check="Fig. 5 (e) h", case="stochastic_gamma0.01")]
