"""Steady temperatures of thermostatted runs: the averaging rules of Table I.

Per replica a time average of T(t):
- ``rigid_average``: from t >= t_eq (set in the config; the elastic Gaussian wall has no
  steady state, so its number depends on the run length);
- ``soft_average``: over the paper's 5e5 steps from the end of the transient found by
  MSER-5 (``analysis.equilibration_index``), fewer when the run is shorter.
``table1`` takes the mean over independent replicas with its standard error (``ours_err``)
beside the Flyvbjerg-Petersen error of the same mean from within-replica blocking
(``block_err``, a cross-check) and z = (ours - paper) / sqrt(ours_err^2 + paper_err^2), the
paper's +- taken as its error (the report's verdict uses our error only for the rigid
column, whose +- is an rms: ``rms`` is the fluctuation of the instantaneous T within a
replica's averaging span). ``T_max`` is the largest sampled T of any replica over its whole
run, t = 0 included: the bound of the constant wall, which returns every particle at speed
sqrt(T_wall) while elastic collisions only exchange velocities, so a gas started at T0 =
T_wall ends at T_wall; the column says whether its T ever rose above. ``scene`` and
``case`` name the runs of a row (the rigid and soft scenes share case names).
``rms_whole_run`` is ``rms`` over the whole run, the approach from t = 0 included.
Fig. 2 (``per_particle_T``, ``per_particle_summary``): the time average of each particle's
2 <KE_i> after eq_steps, per replica, and its replica mean; MSER (``transient_ended``) checks
that the transient ended before eq_steps. ``boundary_energy``: the energy the boundaries
hand the particles per step, per thermostat.
"""

import numpy as np
import pandas as pd

from ..stats.analysis import (NotEquilibratedError, block_average, equilibration_index,
                              replica_mean, z_score)
from ..pipeline.collect import wall_seconds


def unit_speed_fraction(series, params):
    """Fraction of final speeds equal to sqrt(T_wall) to round-off (the constant wall's
    signature), NaN without final velocities or for another thermostat."""
    if params.get("thermostat") != "constant" or "v_final" not in series:
        return np.nan
    speed = np.abs(series["v_final"])
    return float(np.isclose(speed, np.sqrt(params["T_wall"]), rtol=1e-12, atol=0.0).mean())


def highest_T(reps):
    """{T_max, t_at_T_max}: the largest sampled T of a case's replicas over their whole
    runs (t = 0 included) and when it was sampled."""
    T_max, t_at = max((float(s["T"][i]), float(s["t"][i]))
                      for s, _, _ in reps for i in [int(np.argmax(s["T"]))])
    return {"T_max": T_max, "t_at_T_max": t_at}


def rigid_average(series, params):
    """Time average of T from t_eq on, with its blocking error."""
    T = series["T"][series["t"] >= params["t_eq"]]
    return {"mean": T.mean(), "block_err": block_average(T)["err"],
            "avg_from_t": params["t_eq"], "equilibrated": True, "var": T.var()}


def soft_average(series, params, average_steps):
    """Time average of T over `average_steps` steps after the MSER-5 truncation (fewer when
    the run is shorter: avg_steps says how many); from the middle when MSER finds no end of
    the transient (equilibrated False)."""
    T = series["T"]
    try:
        start, equilibrated = equilibration_index(T), True
    except NotEquilibratedError:
        start, equilibrated = len(T) // 2, False
    T = T[start: start + average_steps // params["sample_every"]]
    return {"mean": T.mean(), "block_err": block_average(T)["err"],
            "avg_from_t": series["t"][start], "equilibrated": equilibrated,
            "avg_steps": T.size * params["sample_every"], "var": T.var()}


def temperature_rows(system, runs, paper, average):
    """One row per case ({case: [(series, attrs, params), ...]}) against paper[case]."""
    rows = []
    for case, reps in runs.items():
        stats = [average(series, params) for series, _, params in reps]
        ours, ours_err, n = replica_mean([s["mean"] for s in stats])
        ref = paper[case]
        row = {
            "system": system, "thermostat": case,
            "paper": ref["value"], "paper_err": ref["err"],
            "ours": ours, "ours_err": ours_err,
            "z": z_score(ours, ours_err, ref["value"], ref["err"]),
            "n_replicas": n,
            "sim_time": reps[0][1]["sim_time"],
            "wall_s": wall_seconds(reps),
            "block_err": np.sqrt(np.mean([s["block_err"] ** 2 for s in stats]) / n),
            "avg_from_t_max": max(s["avg_from_t"] for s in stats),
            "all_equilibrated": all(s["equilibrated"] for s in stats),
            "unit_speed_fraction": np.mean([unit_speed_fraction(s, p) for s, _, p in reps]),
            "paper_doubtful": ref.get("doubtful", ""),
            # rms fluctuation of the instantaneous T about each replica's mean: what the
            # rigid column's printed +- is (docs/model.md), to set beside it.
            "rms": np.sqrt(np.mean([s["var"] for s in stats])),
            **highest_T(reps),
            "rms_whole_run": np.sqrt(np.mean([np.var(s["T"]) for s, _, _ in reps])),
            "scene": reps[0][1].get("scene"), "case": case,
        }
        if "avg_steps" in stats[0]:
            row["avg_steps_min"] = min(s["avg_steps"] for s in stats)
        rows.append(row)
    return rows


def table1(rigid_runs, soft_runs, paper, soft_average_steps):
    """Table I as a DataFrame: rigid rows (t >= t_eq), then soft rows (MSER-5 + the
    paper's average length); `paper` is config/paper.yaml's table1 block."""
    return pd.DataFrame(
        temperature_rows("rigid", rigid_runs, paper["rigid"], rigid_average)
        + temperature_rows("soft", soft_runs, paper["soft"],
                           lambda s, p: soft_average(s, p, soft_average_steps)))


def boundary_energy(runs):
    """Kinetic energy the boundaries hand the particles per step, net and absolute: a row
    per case of {case: [(series, attrs, params), ...]}, replica means."""
    return [{"thermostat": case,
             "boundary_energy_per_step": np.mean([a["boundary_energy_per_step"]
                                                  for _, a, _ in reps]),
             "boundary_energy_abs_per_step": np.mean([a["boundary_energy_abs_per_step"]
                                                      for _, a, _ in reps]),
             "n_replicas": len(reps)} for case, reps in runs.items()]


def per_particle_T(runs):
    """Fig. 2: 2 <KE_i> = <v_i^2> of every particle of every replica (replicas x N), the
    per-particle temperature, whose mean over the particles is the system's T."""
    return np.array([2.0 * series["particle_ke"] for series, _, _ in runs])


def transient_ended(series, params):
    """Whether MSER-5 (``analysis.equilibration_index``) finds the end of the transient of
    T(t) by the run's eq_steps, where its averages start (False when it finds none)."""
    try:
        return equilibration_index(series["T"]) * params["sample_every"] <= params["eq_steps"]
    except NotEquilibratedError:
        return False


def per_particle_summary(per_particle, equilibrated):
    """fig2.csv's row from per_particle_T's array: the system mean T and the wall particle's
    T_1, each the replica mean with its standard error; N; all replicas equilibrated."""
    mean_T, mean_T_err, n = replica_mean(per_particle.mean(axis=1))
    first_T, first_T_err, _ = replica_mean(per_particle[:, 0])
    return {"mean_T": mean_T, "mean_T_err": mean_T_err, "first_T": first_T,
            "first_T_err": first_T_err, "n_replicas": n, "N": per_particle.shape[1],
            "equilibrated_by_mser": all(equilibrated)}
