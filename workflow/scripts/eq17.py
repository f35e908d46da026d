"""Eq. (17) check: rigid cooling T(t) = T0 / (1 + C t)^2 against C = 2 e rho U0.

Per replica C from a least-squares fit over the homogeneous cooling stage,
t <= haff_window / C_haff (granular1d.fit.fit_cooling_law), and alpha two ways: the
slope of ln T against ln(1 + C t) over C t >= late_window (the asymptotic exponent; the
local slope of the Haff law in ln t, 2 C t / (1 + C t), is below 2 at any finite time;
alpha_sys = its change when the window starts ten times later),
and a straight line in ln T - ln t over the automatic power-law window (biased low).
Beside Eq. (17) as printed (U0 the mean speed at t = 0) stands the homogeneous-cooling
(Haff) rate of 1D point particles with ideal-gas positions:
dT/dt = -8 rho e (1 - e) T^(3/2) / sqrt(pi), i.e.
C_haff = 4 rho e (1 - e) sqrt(T0 / pi) = sqrt(2) (1 - e) x Eq. (17) for a Maxwellian start.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.analysis import replica_mean  # noqa: E402
from granular1d.collect import cooling_curves, mean_curve, runs_by_case, wall_seconds  # noqa: E402
from granular1d.fit import fit_cooling_law, fit_power_law_replicas, late_exponent  # noqa: E402
from granular1d.outputs import run_summary, save_figure, write_table  # noqa: E402

sm = snakemake  # noqa: F821
runs = runs_by_case(sm.input.runs, sm.config)
rows = []
fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
for case, reps in runs.items():
    p = reps[0][2]
    rho = p["N"] / p["L"]
    curves = cooling_curves(reps)
    C_haff = 4 * rho * p["e"] * (1 - p["e"]) * np.sqrt(p["T0"] / np.pi)
    t_fit = sm.params.fit["haff_window"] / C_haff
    C = [fit_cooling_law(t, T, t_range=(0, t_fit))["C"] for t, T in curves]
    C17 = [2 * p["e"] * rho * a["U0"] for _, a, _ in reps]
    C_mean, C_err, n = replica_mean(C)
    ratio, ratio_err, _ = replica_mean(np.divide(C, C17))
    late = sm.params.fit["late_window"]
    alpha, alpha_err, _ = replica_mean([late_exponent(t, T, c, late)
                                        for c, (t, T) in zip(C, curves)])
    # Window systematic: the same estimator from a start ten times later.
    alpha_sys = abs(alpha - replica_mean([late_exponent(t, T, c, 10 * late)
                                          for c, (t, T) in zip(C, curves)])[0])
    try:
        pw = fit_power_law_replicas(curves)
    except ValueError:  # no flat window for the straight line: report none
        pw = {"alpha": np.nan, "alpha_err": np.nan, "t_min": np.nan, "t_max": np.nan}
    holds = abs(ratio - 1) < 3 * ratio_err
    rows.append({
        "system": "rigid", "N": p["N"], "e": p["e"], "alpha": alpha, "alpha_err": alpha_err,
        "alpha_sys": alpha_sys,
        "z_alpha": (alpha - 2.0) / np.hypot(alpha_err, alpha_sys),
        "alpha_expected": 2.0, "alpha_line": pw["alpha"], "alpha_line_err": pw["alpha_err"],
        "alpha_window_Ct_min": late, "haff_fit_t_max": t_fit, "C": C_mean, "C_err": C_err,
        "C_eq17": float(np.mean(C17)), "ratio_to_eq17": ratio, "ratio_err": ratio_err,
        "C_haff": C_haff, "ratio_to_haff": C_mean / C_haff,
        "eq17_holds": bool(holds), "fit_t_min": pw["t_min"], "fit_t_max": pw["t_max"],
        "n_replicas": n, "wall_s": wall_seconds(reps), "case": case,
    })
    t, T = mean_curve(curves)
    line, = ax.loglog(t, T, lw=1, label=f"N = {p['N']}: simulation ({n} replicas)")
    ax.loglog(t, p["T0"] / (1 + np.mean(C17) * t) ** 2, ls="--", color=line.get_color(),
              lw=0.8, label=f"N = {p['N']}: Eq. (17), C = {np.mean(C17):.3g}")
    ax.loglog(t, p["T0"] / (1 + C_haff * t) ** 2, ls=":", color=line.get_color(), lw=0.8,
              label=f"N = {p['N']}: Haff, C = {C_haff:.3g}")
ax.set_xlabel("t")
ax.set_ylabel("T")
ax.set_title(f"Rigid cooling, e = {p['e']}, reflecting walls", fontsize=10)
ax.legend(fontsize=7)
table = pd.DataFrame(rows)
prov = {"runs": [run_summary(a) for reps in runs.values() for _, a, _ in reps],
        "fidelity": sm.params.fidelity}
write_table(table, sm.output.csv, sm.output.meta, artifact="eq17", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="eq17", **prov)
print(table.to_string())
