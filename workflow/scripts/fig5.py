"""Fig. 5: steady-state profiles T(X/L) and rho(X)/rho-bar of the inelastic soft gas,
wall particle + NH (a-c) and stochastic wall (d-f), gamma = 0.001, 0.01, 0.1 (rule fig5).

One long run per panel, recorded in segments. The steady state is found by the rule of
granular1d.steady.steady_window (MSER-5 on T(t), then a drift test of the window's two
halves); profiles and mean T are averaged over the segments from there on. A panel that
fails the rule is marked in the figure and in the table (`steady`, `reason`), and its
averages (over the rule's fallback window) are not steady-state values.
T_err: Flyvbjerg-Petersen blocking error of the window's mean T; z against the paper's
0.427(6) and 0.28(1) at gamma = 0.01 uses T_err and the paper's error as errors of means.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.analysis import z_score  # noqa: E402
from granular1d.collect import runs_by_case, wall_seconds  # noqa: E402
from granular1d.outputs import run_summary, save_figure, write_table  # noqa: E402
from granular1d.steady import steady_profiles, steady_window  # noqa: E402

sm = snakemake  # noqa: F821
PAPER_T = {"b": "nh_gamma_0.01_T", "e": "stochastic_gamma_0.01_T"}
LABEL = {"wall_particle_nh": "wall particle + NH", "stochastic": "stochastic wall"}
rule = sm.params.steady
runs = runs_by_case(sm.input.runs, sm.config)

rows, profile_rows, summaries = [], [], []
fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), constrained_layout=True, sharex=True)
fig_t, axes_t = plt.subplots(2, 3, figsize=(12, 5.5), constrained_layout=True)
for ax, ax_t, (panel, case) in zip(axes.flat, axes_t.flat, sm.params.panels.items()):
    if len(runs[case]) != 1:
        raise ValueError(f"fig5: case {case} has {len(runs[case])} replicas; the analysis "
                         "takes one long run per panel (errors from blocks)")
    (series, attrs, params), = runs[case]
    summaries.append(run_summary(attrs))
    w = steady_window(series["t"], series["T"], series["segment_t_start"],
                      z_max=rule["z_max"], min_segments=rule["min_segments"])
    prof = steady_profiles(series, w["first_segment"], params["N"])
    x, rho, T = prof["x"], prof["rho"], prof["T"]
    ref = sm.params.paper.get(PAPER_T.get(panel), {})
    right = x > 0.9
    rows.append({
        "panel": panel, "case": case, "thermostat": params["thermostat"],
        "gamma": params["gamma"], "N": params["N"], "rho": params["rho"],
        "T_mean": w["T_mean"], "T_err": w["T_err"], "T_err_plateau": w["T_plateau"],
        "steady": w["steady"], "reason": w["reason"], "t_steady": w["t_steady"],
        "t_mser": w["t_mser"], "t_end": series["segment_t_end"][-1],
        "drift_z": w["drift_z"], "drift_rel": w["drift_rel"],
        "steady_segments": w["n_segments"], "segments": series["segment_t_start"].size,
        "paper": ref.get("value", np.nan), "paper_err": ref.get("err", np.nan),
        "z": z_score(w["T_mean"], w["T_err"], ref["value"], ref["err"]) if ref else np.nan,
        "right_tenth_fraction": float(rho[right].sum() / rho.size),
        "rho_max": float(rho.max()),
        "T_first_bin": float(T[0]), "T_last_bin": float(T[-1]),
        "paper_says": sm.params.paper["panels"][panel],
        "sim_time": params["n_steps"] * params["h"], "wall_s": wall_seconds(runs[case]),
    })
    for k in range(x.size):
        profile_rows.append({"panel": panel, "case": case, "x": x[k], "rho": rho[k],
                             "rho_err": prof["rho_err"][k], "T": T[k],
                             "T_err": prof["T_err"][k]})

    title = f"({panel}) {LABEL[params['thermostat']]}, gamma = {params['gamma']:g}"
    ax.fill_between(x, T - prof["T_err"], T + prof["T_err"], color="C0", alpha=0.3)
    ax.plot(x, T, "C0-", label="T(X)")
    ax.set_ylim(bottom=0)
    ax.set_ylabel("T", color="C0")
    ax2 = ax.twinx()
    ax2.fill_between(x, rho - prof["rho_err"], rho + prof["rho_err"], color="C1", alpha=0.3)
    ax2.plot(x, rho, "C1-", label="rho(X)/rho")
    ax2.set_ylim(bottom=0)
    ax2.set_ylabel("rho(X) / rho", color="C1")
    status = (f"steady from t = {w['t_steady']:.3g}: T = {w['T_mean']:.3f} +- {w['T_err']:.3f}"
              if w["steady"] else f"NOT STEADY (see fig5.csv); T = {w['T_mean']:.3f}")
    ax.set_title(f"{title}\n{status}", fontsize=8, color="k" if w["steady"] else "red")
    ax_t.plot(series["t"], series["T"], lw=0.5)
    ax_t.axvspan(w["t_steady"], series["segment_t_end"][-1], color="C2" if w["steady"]
                 else "red", alpha=0.15, label="averaged window")
    ax_t.axvline(w["t_mser"], color="k", ls=":", lw=0.8, label="MSER-5")
    ax_t.set_title(title + ("" if w["steady"] else "  NOT STEADY"), fontsize=9)
    ax_t.set_xlabel("t")
    ax_t.set_ylabel("T(t)")
    ax_t.legend(fontsize=7)
for ax in axes[1]:
    ax.set_xlabel("X / L")

table = pd.DataFrame(rows)
prov = {"fidelity": sm.params.fidelity, "runs": summaries,
        "steady_rule": "granular1d.steady.steady_window: MSER-5 on T(t), whole segments "
                       f"after it (>= {rule['min_segments']}), halves of the window agree "
                       f"within z_max = {rule['z_max']} blocking errors",
        "error_method": "T_err: Flyvbjerg-Petersen blocking of T over the steady window; "
                        "profile errors: sem over the window's segments"}
write_table(table, sm.output.csv, sm.output.meta, artifact="fig5", **prov)
write_table(pd.DataFrame(profile_rows), sm.output.profiles, sm.output.profiles_meta,
            artifact="fig5_profiles", **prov)
fig.suptitle(f"Fig. 5: steady profiles, rho = 0.2, N = {rows[0]['N']} ({sm.params.fidelity})")
save_figure(fig, sm.output.png, sm.output.pdf, artifact="fig5", **prov)
fig_t.suptitle("T(t) of the Fig. 5 runs and the averaged window")
save_figure(fig_t, sm.output.running_png, sm.output.running_pdf, artifact="fig5_running_T",
            **prov)
print(table.to_string())
