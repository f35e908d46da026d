"""The steady state of a run recorded in segments (granular1d.engine.segments): where it starts,
and averages of T, profiles and boundary energy over it.

Steady-state rule (`steady_window`), on the running temperature T(t) of the whole run:
1. MSER-5 (`analysis.equilibration_index`) puts the end of the transient at t_mser. If it
   falls beyond half of the run (White's criterion, NotEquilibratedError) the run has not
   reached a steady state: the window falls back to the second half, flagged.
2. The window is the whole segments that start at or after t_mser (at least
   `min_segments` of them; fewer: the last `min_segments`, flagged). t_steady is its start.
3. Drift test on block means: the means of T over the first and the second half of the
   window must agree within `z_max` combined Flyvbjerg-Petersen errors
   (`analysis.block_average`, which allows for the correlation of T). MSER alone accepts
   a slow monotonic drift whose early part is far enough below the start; this catches it.
steady = (1) and (2) and (3) passed; `reason` names the first that failed.
With independent replicas (`T_replicas`, R >= 2 series on the grid of t, T their mean) the
rule runs on the replica mean and the drift test of (3) takes its error from the replicas:
each replica's second-half minus first-half mean, their mean against the Student-t 68 %
half-width of that mean (blocking errors of a series whose correlation time approaches the
window, as with the slow density modes of Fig. 5 at gamma = 0.001, are lower bounds).

Errors: T over the window by blocking (`T_err`); profiles bin by bin and boundary rates from
the spread of the window's segments (segments as blocks, sem over segments; valid when a
segment is longer than the correlation time, which the drift test's blocking also checks).

Energy loading (rule energy_loading): `loading_row` per run over its steady window,
`loading_ratios` stochastic wall / wall particle at each gamma with propagated errors.
"""

import math

import numpy as np
import pandas as pd

from ..engine.walls import THERMOSTATS
from ..stats.analysis import NotEquilibratedError, block_average, equilibration_index
from .windows import t_quantile_err

__all__ = ["boundary_rates", "energy_balance", "steady_profiles", "steady_window"]


def steady_window(t, T, seg_start, z_max=3.0, min_segments=4, T_replicas=None):
    """Where the steady state starts (module docstring, rule 1-3).

    t, T: the sampled temperature of the whole run; seg_start: start times of the segments;
    T_replicas: optional (R, len(t)) replicas whose mean is T (module docstring).
    Returns dict(steady, reason, t_mser, t_steady, first_segment, n_segments, drift_z,
    drift_rel, T_mean, T_err, T_plateau, n_samples).
    """
    t, T, seg_start = (np.asarray(a, dtype=float) for a in (t, T, seg_start))
    n_seg = seg_start.size
    reasons = []
    try:
        t_mser = float(t[equilibration_index(T)])
    except NotEquilibratedError:
        reasons.append("MSER: transient not over by half of the run")
        t_mser = float(t[T.size // 2])
    first = int(np.searchsorted(seg_start, t_mser - 1e-9 * max(1.0, abs(t_mser))))
    if n_seg - first < min_segments:
        if not reasons:
            reasons.append(f"fewer than {min_segments} segments after the transient")
        first = max(0, n_seg - min_segments)
    t_steady = float(seg_start[first])
    in_window = t >= t_steady - 1e-9 * max(1.0, t_steady)
    window = T[in_window]
    half = window.size // 2
    reps = None if T_replicas is None else np.asarray(T_replicas, dtype=float)[:, in_window]
    if reps is not None and reps.shape[0] >= 2:
        drifts = reps[:, half:].mean(axis=1) - reps[:, :half].mean(axis=1)
        drift = float(drifts.mean())
        err = t_quantile_err(float(drifts.std(ddof=1)) / math.sqrt(drifts.size), drifts.size)
        drift_z = drift / err if err > 0 else math.inf
        short = f" ({drifts.size} replicas' halves)"
    else:
        a, b = block_average(window[:half]), block_average(window[half:])
        drift = b["mean"] - a["mean"]
        drift_z = drift / math.hypot(a["err"], b["err"]) if a["err"] or b["err"] else math.inf
        short = "" if a["plateau"] and b["plateau"] else (
            " (blocking errors without a plateau, lower bounds: the window is short for the"
            " correlation time of T)")
    if not abs(drift_z) < z_max:
        reasons.append(f"drift: second-half mean differs by {drift_z:.1f} sigma{short}")
    whole = block_average(window)
    return {
        "steady": not reasons,
        "reason": "; ".join(reasons) if reasons else "",
        "t_mser": t_mser,
        "t_steady": t_steady,
        "first_segment": first,
        "n_segments": n_seg - first,
        "drift_z": float(drift_z),
        "drift_rel": float(drift / whole["mean"]) if whole["mean"] else math.nan,
        "T_mean": whole["mean"],
        "T_err": whole["err"],
        "T_plateau": whole["plateau"],
        "n_samples": int(window.size),
    }


def _sem(values):
    values = np.asarray(values, dtype=float)
    return values.std(axis=0, ddof=1) / math.sqrt(values.shape[0])


def steady_profiles(series, first, N):
    """rho(X)/rho-bar and T(X) over segments first.. of a run recorded with `profiles`.

    Sums over the window's segments: counts c_kb and v^2 sums (profile_T x counts) per bin
    b; rho_b = (sum_k c_kb) nb / (N sum_k n_k) with n_k the samples of segment k (so the
    mean of rho over bins is 1 by construction), T_b = sum v^2 / sum c. Errors: sem of the
    per-segment values over the window's segments (T_err NaN where a segment's bin was empty).
    Returns dict(x, rho, rho_err, T, T_err, n_segments).
    """
    counts = np.asarray(series["segment_profile_counts"][first:], dtype=float)
    v2 = counts * np.asarray(series["segment_profile_T"][first:], dtype=float)
    samples = np.asarray(series["segment_count_n_samples"][first:], dtype=float)
    nb = counts.shape[1]
    rho_k = counts * nb / (N * samples[:, None])
    with np.errstate(invalid="ignore", divide="ignore"):
        T_k = np.where(counts > 0, v2 / counts, np.nan)
        T = np.where(counts.sum(axis=0) > 0, v2.sum(axis=0) / counts.sum(axis=0), np.nan)
    return {
        "x": np.asarray(series["segment_profile_x"][0], dtype=float),
        "rho": counts.sum(axis=0) * nb / (N * samples.sum()),
        "rho_err": _sem(rho_k),
        "T": T,
        "T_err": _sem(T_k),
        "n_segments": counts.shape[0],
    }


def _ratio(num, den):
    """Ratio estimator sum(num) / sum(den) over blocks and its delta-method error."""
    num, den = np.asarray(num, dtype=float), np.asarray(den, dtype=float)
    m = num.size
    if den.sum() <= 0:
        return math.nan, math.nan
    r = num.sum() / den.sum()
    resid = num - r * den
    err = math.sqrt(np.sum(resid**2) / (m * (m - 1))) / den.mean() if m > 1 else math.nan
    return float(r), float(err)


# The events boundary_rates divides the boundary energy by: the engine's count (soft,
# boundary_*) -> (key of its columns per_<key>, n_<key>s; the event's name in
# energy_loading.csv). A thermostat's own event is its registry entry's (walls.THERMOSTATS).
BOUNDARY_EVENTS = {"boundary_wall_hits": ("hit", "wall hit"),
                   "boundary_contact_steps": ("contact_step", "contact step"),
                   "boundary_contacts": ("contact", "contact")}


def boundary_rates(series, first):
    """Energy the boundary hands in over segments first.. of a `boundary_energy` run.

    Per unit time (sum of energy / sum of time), per wall hit, per contact step with the
    wall particle and per contact (begun), each a ratio over the window's segments with its
    delta-method error (segments as independent blocks). Events counted over the same
    steps as the energy (soft counts "boundary_*"). NaN where an event kind never occurred.
    """
    energy = series["segment_boundary_energy_total"][first:]
    out = {"n_segments": int(energy.size)}
    out["rate"], out["rate_err"] = _ratio(energy, series["segment_boundary_time"][first:])
    for count, (name, _) in BOUNDARY_EVENTS.items():
        n = series[f"segment_count_{count}"][first:]
        out[f"per_{name}"], out[f"per_{name}_err"] = _ratio(energy, n)
        out[f"n_{name}s"] = int(np.sum(n))
    return out


def energy_balance(series, first):
    """Boundary input against the contacts' dissipation over segments first.. .

    Energy conservation of the particles over the window: E_in - D - dE = 0, with E_in the
    boundary energy of the window's segments, D = sum over segments k of (mean sampled
    `dissipation` power in k) x its duration, and dE the change of the particles' sampled
    energy (`particle_energy`: without the wall particle, whose energy is not the
    boundary's input) from the window's first sample to the first sample after it (so the
    run's last segment is left out). The fluxes fluctuate together, so the residual's error is the
    sampling error of D alone, estimated per segment from the two interleaved half-grids of
    samples: delta_k = (D_k(even samples) - D_k(odd samples)) / 2, error sqrt(sum delta_k^2).
    Rates: input (ratio estimator, `boundary_rates`) and dissipation (blocking error of the
    sampled power, the physical fluctuation of the rate); dE_dt_err = sqrt(2) x the rms
    of the particles' energy over the window / its duration (two end samples further apart
    than the energy's correlation time). Returns dict(input, input_err, dissipation,
    dissipation_err, dE_dt, dE_dt_err, residual, residual_err, z, n_segments), rates per
    unit time.
    """
    starts = np.asarray(series["segment_t_start"], dtype=float)
    t, total, dis = series["t"], series["particle_energy"], series["dissipation"]
    tol = 1e-9 * max(1.0, starts[-1])
    idx = np.searchsorted(t, starts - tol)  # first sample of each segment
    e_in = d_sum = var = 0.0
    for k in range(first, starts.size - 1):
        part, dt = dis[idx[k]:idx[k + 1]], t[idx[k + 1]] - t[idx[k]]
        d_sum += part.mean() * dt
        var += (0.5 * (part[0::2].mean() - part[1::2].mean()) * dt) ** 2
        e_in += series["segment_boundary_energy_total"][k]
    a, b = idx[first], idx[-1]
    duration = t[b] - t[a]
    resid = (e_in - d_sum - (total[b] - total[a])) / duration
    err = math.sqrt(var) / duration
    rates = boundary_rates(series, first)
    power = block_average(dis[t >= starts[first] - tol])
    return {"input": rates["rate"], "input_err": rates["rate_err"],
            "dissipation": power["mean"], "dissipation_err": power["err"],
            "dE_dt": float((total[b] - total[a]) / duration),
            "dE_dt_err": float(math.sqrt(2.0) * np.std(total[a:b + 1]) / duration),
            "residual": float(resid), "residual_err": float(err),
            "z": float(resid / err) if err > 0 else math.nan,
            "n_segments": int(starts.size - 1 - first)}


def loading_row(case, series, params, window):
    """energy_loading.csv's row of one run over its steady window (a fig5.csv row:
    t_steady, steady, T_mean): input per time, event and contact, the energy balance."""
    first = int(np.searchsorted(series["segment_t_start"], window["t_steady"] * (1 - 1e-12)))
    r = boundary_rates(series, first)
    b = energy_balance(series, first)
    key, event = BOUNDARY_EVENTS[THERMOSTATS[params["thermostat"]].event]
    return {
        "case": case, "thermostat": params["thermostat"], "gamma": params["gamma"],
        "N": params["N"], "steady": bool(window["steady"]), "t_steady": window["t_steady"],
        "window_time": series["segment_t_end"][-1] - window["t_steady"],
        "T_mean": window["T_mean"],
        "input_per_time": r["rate"], "input_per_time_err": r["rate_err"],
        "event": event, "per_event": r[f"per_{key}"], "per_event_err": r[f"per_{key}_err"],
        "n_events": r[f"n_{key}s"],
        "per_contact": r["per_contact"], "per_contact_err": r["per_contact_err"],
        "n_contacts": r["n_contacts"],
        "dissipation_per_time": b["dissipation"], "dissipation_per_time_err":
            b["dissipation_err"], "dE_dt": b["dE_dt"], "dE_dt_err": b["dE_dt_err"],
        "balance_residual": b["residual"], "balance_residual_err": b["residual_err"],
        "balance_z": b["z"],
        # the same input per unit time from the balance: dissipation + dE/dt, less noisy
        # than the boundary's own lumps of energy in a steady window
        "input_per_time_balance": b["dissipation"] + b["dE_dt"],
        "input_per_time_balance_err": np.hypot(b["dissipation_err"], b["dE_dt_err"]),
    }


def combine_loading_rows(rows):
    """One energy_loading row from the rows of a case's replicas (same window): each
    number the replica mean; each error (a column with an `_err` partner) the larger of
    the Student-t 68 % error of that mean and sqrt(sum err_i^2) / R; counts summed."""
    if len(rows) == 1:
        return dict(rows[0])
    R = len(rows)
    frame = pd.DataFrame(rows)
    out = dict(rows[0])
    for col in frame.columns:
        if col.endswith("_err") or not pd.api.types.is_numeric_dtype(frame[col]) \
                or frame[col].dtype == bool:
            continue
        if col.startswith("n_"):
            out[col] = int(frame[col].sum())
            continue
        out[col] = float(frame[col].mean())
        if f"{col}_err" in frame:
            spread = t_quantile_err(float(frame[col].std(ddof=1)) / math.sqrt(R), R)
            within = float(np.sqrt(np.nansum(frame[f"{col}_err"] ** 2))) / R
            out[f"{col}_err"] = max(spread, within)
    out["n_replicas"] = R
    return out


def ratio(a, da, b, db):
    """a / b with the propagated error of independent a and b."""
    q = a / b
    return q, abs(q) * np.hypot(da / a, db / b)


# The energy loading's ratio (the paper's claim): numerator, denominator, each per its own
# boundary event (walls.THERMOSTATS, event).
LOADING_PAIR = ("stochastic", "wall_particle_nh")


def loading_ratios(table, paper):
    """Stochastic wall / wall particle + NH at each gamma of an energy_loading table: per
    time (boundary and balance), per event, per hit against per contact; the paper's
    claim ({claim, min_ratio}) read per event."""
    out = []
    for gamma, grp in table.groupby("gamma"):
        st, nh = (grp[grp.thermostat == th].iloc[0] for th in LOADING_PAIR)
        row = {"gamma": gamma, "steady_both": bool(st.steady and nh.steady)}
        for name, col, nh_col in (("per_time", "input_per_time", "input_per_time"),
                                  ("per_time_balance", "input_per_time_balance",
                                   "input_per_time_balance"),
                                  ("per_event", "per_event", "per_event"),
                                  ("hit_per_contact", "per_event", "per_contact")):
            q, dq = ratio(st[col], st[f"{col}_err"], nh[nh_col], nh[f"{nh_col}_err"])
            row[f"ratio_{name}"], row[f"ratio_{name}_err"] = q, dq
            row[f"log10_ratio_{name}"] = np.log10(q) if q > 0 else np.nan
        row["paper_claim"] = paper["claim"]
        row["paper_min_ratio"] = paper["min_ratio"]
        row["per_event_meets_claim"] = bool(row["ratio_per_event"] >= paper["min_ratio"])
        out.append(row)
    return pd.DataFrame(out)
