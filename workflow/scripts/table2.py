"""Table II: cooling exponent alpha of T ~ t^-alpha per density and dissipation (soft).

One common fit window per case, from the replica-mean curve: the scene's
`fit.<fidelity>.window_gamma_t` when given (in units of gamma t), else the documented
automatic rule of granular1d.fit.power_law_window (longest stretch where the local slope
is flat within rel_tol), else (`fallback: last_decade`) the run's last decade in gamma t.
alpha per replica by linear regression of ln T on ln t in the window; alpha and its
error from the replicas (granular1d.fit.fit_power_law_replicas). alpha_sys is the
window systematic (|alpha - alpha over the inner half of the window|, fit module) and
slope_spread the range of the local slope inside the window: where the slope drifts,
alpha is set by the window, not by statistics. z against the paper's value (no error
bar given) uses hypot(alpha_err, alpha_sys).
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.analysis import z_score  # noqa: E402
from granular1d.collect import cooling_curves, mean_curve, runs_by_case, wall_seconds  # noqa: E402
from granular1d.fit import fit_power_law_replicas, local_slope  # noqa: E402
from granular1d.outputs import run_summary, write_table  # noqa: E402

sm = snakemake  # noqa: F821
fit_cfg = dict(sm.params.fit)
fixed = fit_cfg.pop("window_gamma_t", None)
fallback = fit_cfg.pop("fallback", None)
paper = {(row["rho"], row["gamma"]): row["alpha"] for row in sm.params.paper}

rows = []
runs = runs_by_case(sm.input.runs, sm.config)
for case, reps in runs.items():
    params = reps[0][2]
    rho, gamma = params["rho"], params["gamma"]
    window = None if fixed is None else (fixed[0] / gamma, fixed[1] / gamma)
    curves = cooling_curves(reps)
    source = "config window_gamma_t" if fixed else "automatic flat local slope"
    try:
        try:
            res = fit_power_law_replicas(curves, window=window, **fit_cfg)
        except ValueError:
            if window is not None or fallback != "last_decade":
                raise
            t_end = curves[0][0][-1]
            res = fit_power_law_replicas(curves, window=(t_end / 10, t_end), **fit_cfg)
            source = "last decade (no flat local slope)"
        alpha, alpha_err, alpha_sys = res["alpha"], res["alpha_err"], res["alpha_sys"]
        t_min, t_max, method = res["t_min"], res["t_max"], res["err_method"]
        tc, slope = local_slope(*mean_curve(curves))
        inside = (tc >= t_min) & (tc <= t_max)
        spread = float(np.ptp(slope[inside])) if inside.sum() > 1 else np.nan
    except ValueError as err:  # no window: say so rather than fit garbage
        alpha = alpha_err = alpha_sys = spread = t_min = t_max = np.nan
        method, source = "none", f"no window: {err}"
    ref = paper.get((rho, gamma), np.nan)
    rows.append({
        "system": "soft", "rho": rho, "gamma": gamma, "paper_alpha": ref,
        "alpha": alpha, "alpha_err": alpha_err,
        "z": z_score(alpha, np.hypot(alpha_err, alpha_sys), ref, 0.0),
        "fit_t_min": t_min, "fit_t_max": t_max, "n_replicas": len(reps),
        "wall_s": wall_seconds(reps), "fit_gt_min": gamma * t_min, "fit_gt_max": gamma * t_max,
        "gt_end": gamma * reps[0][0]["t"][-1], "alpha_sys": alpha_sys,
        "slope_spread": spread, "err_method": method, "window_source": source,
        "case": case,
    })
table = pd.DataFrame(rows).sort_values(["rho", "gamma"])
write_table(table, sm.output.csv, sm.output.meta, artifact="table2", fidelity=sm.params.fidelity,
            fit=sm.params.fit, runs=[run_summary(a) for reps in runs.values() for _, a, _ in reps],
            reading="weak = gamma 0.001, strong = gamma 0.1 (SPEC); gamma 0.01 shown as well")
print(table.to_string())
