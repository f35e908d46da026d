"""Energy loading: what the boundary hands in, stochastic wall against wall particle + NH,
at each gamma of Fig. 5, over the steady windows found for Fig. 5 (rule energy_loading).

Per unit time (the input power), per boundary event (a wall hit; a step in contact with
the wall particle, the paper's "per step") and per contact with the wall particle (one
collision, many steps), each with its error (ratio estimators over the window's
segments, granular1d.steady.boundary_rates); events are counted over the same steps as
the energy. The energy balance (input = dissipation + dE/dt, granular1d.steady.
energy_balance) checks the bookkeeping; once it holds, dissipation + dE/dt is a second,
less noisy measure of the input per unit time (input_per_time_balance). Ratios
stochastic / NH with propagated errors.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.collect import runs_by_case  # noqa: E402
from granular1d.outputs import run_summary, save_figure, write_table  # noqa: E402
from granular1d.steady import boundary_rates, energy_balance  # noqa: E402

sm = snakemake  # noqa: F821
runs = runs_by_case(sm.input.runs, sm.config)
windows = pd.read_csv(sm.input.fig5).set_index("case")
EVENT = {"stochastic": ("wall hit", "hit"), "wall_particle_nh": ("contact step", "contact_step")}

rows, summaries = [], []
for case, reps in runs.items():
    (series, attrs, params), = reps
    summaries.append(run_summary(attrs))
    w = windows.loc[case]
    first = int(np.searchsorted(series["segment_t_start"], w["t_steady"] * (1 - 1e-12)))
    r = boundary_rates(series, first)
    b = energy_balance(series, first)
    event, key = EVENT[params["thermostat"]]
    rows.append({
        "case": case, "thermostat": params["thermostat"], "gamma": params["gamma"],
        "N": params["N"], "steady": bool(w["steady"]), "t_steady": w["t_steady"],
        "window_time": series["segment_t_end"][-1] - w["t_steady"], "T_mean": w["T_mean"],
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
    })
table = pd.DataFrame(rows).sort_values(["gamma", "thermostat"])


def ratio(a, da, b, db):
    q = a / b
    return q, abs(q) * np.hypot(da / a, db / b)


ratios = []
for gamma, grp in table.groupby("gamma"):
    st = grp[grp.thermostat == "stochastic"].iloc[0]
    nh = grp[grp.thermostat == "wall_particle_nh"].iloc[0]
    out = {"gamma": gamma, "steady_both": bool(st.steady and nh.steady)}
    for name, col, nh_col in (("per_time", "input_per_time", "input_per_time"),
                              ("per_time_balance", "input_per_time_balance",
                               "input_per_time_balance"),
                              ("per_event", "per_event", "per_event"),
                              ("hit_per_contact", "per_event", "per_contact")):
        q, dq = ratio(st[col], st[f"{col}_err"], nh[nh_col], nh[f"{nh_col}_err"])
        out[f"ratio_{name}"], out[f"ratio_{name}_err"] = q, dq
        out[f"log10_ratio_{name}"] = np.log10(q) if q > 0 else np.nan
    out["paper_claim"] = sm.params.paper["claim"]
    out["paper_min_ratio"] = sm.params.paper["min_ratio"]
    out["per_event_meets_claim"] = bool(out["ratio_per_event"] >= sm.params.paper["min_ratio"])
    ratios.append(out)
ratio_table = pd.DataFrame(ratios)

fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), constrained_layout=True)
for th, label, m in (("stochastic", "stochastic wall (per hit)", "o"),
                     ("wall_particle_nh", "wall particle + NH (per contact step)", "s")):
    g = table[table.thermostat == th]
    axes[0].errorbar(g.gamma, g.per_event, yerr=g.per_event_err, fmt=m + "-", label=label)
    axes[1].errorbar(g.gamma, g.input_per_time, yerr=g.input_per_time_err, fmt=m + "-",
                     label=th)
    axes[1].plot(g.gamma, g.dissipation_per_time, m, mfc="none", color="k", ms=9)
    axes[2].errorbar(g.gamma, g.balance_z, fmt=m, label=th)
g = table[table.thermostat == "wall_particle_nh"]
axes[0].errorbar(g.gamma, g.per_contact, yerr=g.per_contact_err, fmt="^:",
                 label="wall particle + NH (per contact)")
axes[0].set_ylabel("energy per boundary event")
axes[1].set_ylabel("input per unit time (open: dissipation)")
axes[2].axhspan(-2, 2, color="0.9")
axes[2].set_ylabel("energy balance residual / error")
for ax in axes:
    ax.set_xscale("log")
    ax.set_xlabel("gamma")
for ax in axes[:2]:
    ax.set_yscale("log")
    ax.legend(fontsize=7)
fig.suptitle(f"Energy loading, rho = 0.2, N = {table.N.iloc[0]} ({sm.params.fidelity}); "
             f"paper: {sm.params.paper['claim']}", fontsize=9)

prov = {"fidelity": sm.params.fidelity, "runs": summaries,
        "window": "steady windows of fig5.csv (t_steady)",
        "error_method": "ratio estimators over the window's segments (delta method); "
                        "dissipation: blocking; balance: sampling error of the dissipation"}
write_table(table, sm.output.csv, sm.output.meta, artifact="energy_loading", **prov)
write_table(ratio_table, sm.output.ratio, sm.output.ratio_meta,
            artifact="energy_loading_ratio", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="energy_loading", **prov)
print(table.to_string())
print(ratio_table.to_string())
