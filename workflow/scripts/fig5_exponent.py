"""Fig. 5 (e) at the dissipation exponent 3/2 beside the adopted 1/2 (rule fig5_exponent):
the evidence for reading the scan's garbled exponent as 1/2.

Both cases: stochastic wall, rho = 0.2, gamma = 0.01, replicas recorded in segments; the
statistics of granular1d.paper.panels (steady window on the replica-mean T(t), replica errors),
the exponential decay length of T(X) over the left half (granular1d.stats.fit.
fit_exponential_profile, as Fig. 6) and z of the mean T against the paper's (config/paper.yaml).
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.stats.analysis import z_score  # noqa: E402
from granular1d.pipeline.collect import runs_by_case, wall_seconds  # noqa: E402
from granular1d.stats.fit import fit_exponential_profile  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402
from granular1d.paper.panels import panel_stats  # noqa: E402

sm = snakemake  # noqa: F821
rule, ref = sm.params.steady, sm.params.paper
runs = {**runs_by_case(sm.input.half, sm.config), **runs_by_case(sm.input.three_halves, sm.config)}
rows, summaries = [], []
fig, (ax_T, ax_rho) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
for i, (case, reps) in enumerate(sorted(runs.items(), key=lambda kv: kv[1][0][2]["dis_exponent"])):
    p = reps[0][2]
    summaries += [run_summary(a) for _, a, _ in reps]
    st = panel_stats(reps, z_max=rule["z_max"], min_segments=rule["min_segments"],
                     late_fraction=rule["late_fraction"])
    prof, w = st["profiles"], st["window"]
    x = prof["x"]
    row = {"case": case, "dis_exponent": p["dis_exponent"], "thermostat": p["thermostat"],
           "gamma": p["gamma"], "N": p["N"], "rho": p["rho"], "n_replicas": st["n_replicas"],
           "T_mean": st["T_mean"], "T_err": st["T_err"], "err_method": st["err_method"],
           "steady": w["steady"], "reason": w["reason"], "t_steady": w["t_steady"],
           "t_end": float(reps[0][0]["segment_t_end"][-1]),
           "paper": ref["value"], "paper_err": ref["err"],
           "z": z_score(st["T_mean"], st["T_err"], ref["value"], ref["err"]),
           "T_drop": st["T_drop"], "T_drop_err": st["T_drop_err"], "flat": st["flat"],
           "rho_max": float(prof["rho"].max()), "wall_s": wall_seconds(reps)}
    try:
        f = fit_exponential_profile(x, prof["T"], prof["T_err"], x_range=(0.0, 0.5))
        row.update(l=f["l"], l_err=f["l_err"], chi2_red=f["chi2_red"], fit_error="")
    except ValueError as err:  # a profile that does not decay has no length: say why
        row.update(l=np.nan, l_err=np.nan, chi2_red=np.nan, fit_error=str(err))
    rows.append(row)
    label = (f"p = {p['dis_exponent']:g}: T = {st['T_mean']:.3f} +- {st['T_err']:.3f}"
             + ("" if w["steady"] else " (NOT STEADY)"))
    for ax, name in ((ax_T, "T"), (ax_rho, "rho")):
        ax.fill_between(x, prof[name] - prof[f"{name}_err"], prof[name] + prof[f"{name}_err"],
                        color=f"C{i}", alpha=0.3, lw=0)
        ax.plot(x, prof[name], f"C{i}-", label=label)
ax_T.axhline(ref["value"], color="k", ls=":", lw=0.8, label=f"paper mean T {ref['value']}")
ax_T.set_ylabel("T (units of T_wall)")
ax_rho.set_ylabel("rho(X) / rho-bar")
for ax in (ax_T, ax_rho):
    ax.set_xlabel("X / L")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7)
fig.suptitle(f"Fig. 5 (e): dissipation -gamma D^p dD/dt, p = 1/2 against 3/2 (stochastic wall, "
             f"gamma = 0.01, N = {rows[0]['N']}, {sm.params.fidelity})", fontsize=9)
table = pd.DataFrame(rows)
prov = {"fidelity": sm.params.fidelity, "runs": summaries,
        "method": "granular1d.paper.panels.panel_stats; decay length over X/L in [0, 0.5]"}
write_table(table, sm.output.csv, sm.output.meta, artifact="fig5_exponent", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="fig5_exponent", **prov)
print(table.to_string())
