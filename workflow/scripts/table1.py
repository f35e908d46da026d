"""Table I: mean final temperature per thermostat against the paper's (rule table1).

Per replica a time average of T(t): rigid from t >= t_eq (set in the config; the
Gaussian wall has no steady state, so its number depends on the run length), soft over
5e5 steps from the end of the transient found by MSER-5 (analysis.equilibration_index).
ours = mean over independent replicas, ours_err its standard error; block_err is the
Flyvbjerg-Petersen error of the same mean from within-replica blocking, a cross-check.
z = (ours - paper) / sqrt(ours_err^2 + paper_err^2), the paper's +- taken as its error
(the report's verdict uses our error only for the rigid column, whose +- is an rms: `rms`
is the fluctuation of the instantaneous T within a replica's averaging span).
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.analysis import (  # noqa: E402
    NotEquilibratedError,
    block_average,
    equilibration_index,
    replica_mean,
    z_score,
)
from granular1d.collect import runs_by_case, wall_seconds  # noqa: E402
from granular1d.outputs import run_summary, write_table  # noqa: E402

sm = snakemake  # noqa: F821


def rigid_average(series, params):
    late = series["t"] >= params["t_eq"]
    T = series["T"][late]
    speed = np.abs(series["v_final"])
    unit = np.isclose(speed, np.sqrt(params["T_wall"]), rtol=1e-12, atol=0.0).mean()
    return {"mean": T.mean(), "block_err": block_average(T)["err"], "avg_from_t": params["t_eq"],
            "unit_speed_fraction": unit, "equilibrated": True, "var": T.var()}


def soft_average(series, params):
    """Average over the paper's 5e5 steps after the MSER truncation (fewer if the run is
    shorter, as in the quick profile: avg_steps says how many)."""
    T = series["T"]
    try:
        start, equilibrated = equilibration_index(T), True
    except NotEquilibratedError:
        start, equilibrated = len(T) // 2, False
    T = T[start: start + sm.params.soft_average_steps // params["sample_every"]]
    return {"mean": T.mean(), "block_err": block_average(T)["err"],
            "avg_from_t": series["t"][start], "equilibrated": equilibrated,
            "avg_steps": T.size * params["sample_every"], "var": T.var()}


def rows(system, runs, paper, average):
    out = []
    for case, reps in runs.items():
        stats = [average(series, params) for series, _, params in reps]
        ours, ours_err, n = replica_mean([s["mean"] for s in stats])
        ref = paper[case]
        params = reps[0][2]
        row = {
            "system": system, "thermostat": case,
            "paper": ref["value"], "paper_err": ref["err"],
            "ours": ours, "ours_err": ours_err,
            "z": z_score(ours, ours_err, ref["value"], ref["err"]),
            "n_replicas": n,
            "sim_time": params["t_end"] if system == "rigid" else params["n_steps"] * params["h"],
            "wall_s": wall_seconds(reps),
            "block_err": np.sqrt(np.mean([s["block_err"] ** 2 for s in stats]) / n),
            "avg_from_t_max": max(s["avg_from_t"] for s in stats),
            "all_equilibrated": all(s["equilibrated"] for s in stats),
            "unit_speed_fraction": (np.mean([s["unit_speed_fraction"] for s in stats])
                                    if case == "constant" and system == "rigid" else np.nan),
            "paper_doubtful": ref.get("doubtful", ""),
            # rms fluctuation of the instantaneous T about each replica's mean: what the
            # rigid column's printed +- is (SPEC), to set beside it.
            "rms": np.sqrt(np.mean([s["var"] for s in stats])),
        }
        if system == "soft":
            row["avg_steps_min"] = min(s["avg_steps"] for s in stats)
        out.append(row)
    return out


rigid_runs = runs_by_case(sm.input.rigid, sm.config)
soft_runs = runs_by_case(sm.input.soft, sm.config)
table = pd.DataFrame(rows("rigid", rigid_runs, sm.params.paper["rigid"], rigid_average)
                     + rows("soft", soft_runs, sm.params.paper["soft"], soft_average))
write_table(table, sm.output.csv, sm.output.meta, artifact="table1",
            fidelity=sm.params.fidelity,
            runs=[run_summary(a) for runs in (rigid_runs, soft_runs)
                  for reps in runs.values() for _, a, _ in reps],
            error_method="ours_err: standard error of the mean over independent replicas; "
                         "block_err: Flyvbjerg-Petersen blocking within replicas",
            equilibration="rigid: t >= t_eq from the config; soft: MSER-5 truncation")
print(table.to_string())
