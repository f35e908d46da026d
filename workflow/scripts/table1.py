"""Table I: mean final temperature per thermostat against the paper's (rule table1).

Per replica the time average of T(t) over t >= t_eq; ours = mean over independent
replicas, ours_err its standard error; z = (ours - paper) / sqrt(ours_err^2 + paper_err^2),
the paper's +- taken as its stated uncertainty.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.analysis import replica_mean, z_score  # noqa: E402
from granular1d.outputs import run_summary, write_table  # noqa: E402
from granular1d.store import read_run  # noqa: E402

sm = snakemake  # noqa: F821


def rigid_rows(paths, paper):
    runs = {}
    for path in paths:
        series, attrs, params = read_run(path)
        runs.setdefault(attrs["case"], []).append((series, attrs, params))
    rows = []
    for case, reps in runs.items():
        means, unit_fraction = [], []
        for series, _, params in reps:
            late = series["t"] >= params["t_eq"]
            means.append(series["T"][late].mean())
            speed = np.abs(series["v_final"])
            unit = np.isclose(speed, np.sqrt(params["T_wall"]), rtol=1e-12, atol=0.0)
            unit_fraction.append(unit.mean())
        ours, ours_err, n = replica_mean(means)
        ref = paper[case]
        rows.append({
            "system": "rigid", "thermostat": case,
            "paper": ref["value"], "paper_err": ref["err"],
            "ours": ours, "ours_err": ours_err,
            "z": z_score(ours, ours_err, ref["value"], ref["err"]),
            "n_replicas": n, "sim_time": reps[0][2]["t_end"],
            "wall_s": sum(a["wall_s"] for _, a, _ in reps),
            "avg_from_t": reps[0][2]["t_eq"],
            "unit_speed_fraction": float(np.mean(unit_fraction)) if case == "constant" else np.nan,
            "paper_doubtful": ref.get("doubtful", ""),
        })
    return rows, [run_summary(a) for reps in runs.values() for _, a, _ in reps]


rows, provenance_runs = rigid_rows(sm.input.rigid, sm.params.paper["rigid"])
table = pd.DataFrame(rows)
write_table(table, sm.output.csv, sm.output.meta, artifact="table1",
            fidelity=sm.params.fidelity, runs=provenance_runs,
            error_method="standard error of the mean over independent replicas")
print(table.to_string())
