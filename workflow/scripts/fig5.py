"""Fig. 5: steady-state profiles T(X/L) and rho(X)/rho-bar of the inelastic soft gas,
wall particle + NH (a-c) and stochastic wall (d-f), gamma = 0.001, 0.01, 0.1 (rule fig5),
and the table of the panels' claims (fig5_claims.csv).

Each panel's replicas are recorded in segments. Statistics in granular1d.paper.panels: the steady
window by the rule of granular1d.paper.steady.steady_window on the replica-mean T(t); the mean T
and the profiles over it with replica errors (Student-t 68 % half-widths; a panel of one
replica: blocking); the late state (the run's last `late_fraction`) for the claims about
where the gas ends (c: cools to T ~ 0 with uniform density; f: a clump at the right wall).
A panel that fails the steady rule is marked in the figure and in the table (`steady`,
`reason`), and its window averages are not steady-state values.
z against the paper's mean T at gamma = 0.01 (config/paper.yaml, fig5) uses T_err and the
paper's error as errors of means.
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
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402
from granular1d.paper.panels import RULES, difference, panel_stats  # noqa: E402
from granular1d.engine.walls import LABELS  # noqa: E402

sm = snakemake  # noqa: F821
PAPER_T = {"b": "nh_gamma_0.01_T", "e": "stochastic_gamma_0.01_T"}
rule = sm.params.steady
runs = runs_by_case(sm.input.runs, sm.config)

rows, profile_rows, summaries, stats = [], [], [], {}
fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), constrained_layout=True, sharex=True)
fig_t, axes_t = plt.subplots(2, 3, figsize=(12, 5.5), constrained_layout=True)
for ax, ax_t, (panel, case) in zip(axes.flat, axes_t.flat, sm.params.panels.items()):
    reps = runs[case]
    params = reps[0][2]
    summaries += [run_summary(a) for _, a, _ in reps]
    st = stats[panel] = panel_stats(reps, z_max=rule["z_max"], min_segments=rule["min_segments"],
                                    late_fraction=rule["late_fraction"])
    w, prof = st["window"], st["profiles"]
    x, rho, T = prof["x"], prof["rho"], prof["T"]
    ref = sm.params.paper.get(PAPER_T.get(panel), {})
    right = x > 0.9
    t_end = float(reps[0][0]["segment_t_end"][-1])
    rows.append({
        "panel": panel, "case": case, "thermostat": params["thermostat"],
        "gamma": params["gamma"], "N": params["N"], "rho": params["rho"],
        "T_mean": st["T_mean"], "T_err": st["T_err"], "T_sem": st["T_sem"],
        "err_method": st["err_method"], "n_replicas": st["n_replicas"],
        "T_err_plateau": bool(w["T_plateau"]) if st["n_replicas"] == 1 else True,
        "steady": w["steady"], "reason": w["reason"], "t_steady": w["t_steady"],
        "n_steady_replicas": st["n_steady_replicas"],
        "t_mser": w["t_mser"], "t_end": t_end,
        "drift_z": w["drift_z"], "drift_rel": w["drift_rel"],
        "steady_segments": w["n_segments"], "segments": reps[0][0]["segment_t_start"].size,
        "paper": ref.get("value", np.nan), "paper_err": ref.get("err", np.nan),
        "z": z_score(st["T_mean"], st["T_err"], ref["value"], ref["err"]) if ref else np.nan,
        "right_tenth_fraction": float(rho[right].sum() / rho.size),
        "rho_max": float(rho.max()),
        "T_first_bin": float(T[0]), "T_last_bin": float(T[-1]),
        "T_drop": st["T_drop"], "T_drop_err": st["T_drop_err"], "flat": st["flat"],
        "mirror_corr": st["mirror_corr"],
        "t_late": st["t_late"], "T_late": st["T_late"], "T_late_err": st["T_late_err"],
        "late_exponent": st["late_exponent"], "late_exponent_err": st["late_exponent_err"],
        "still_cooling": st["still_cooling"], "cools_to_zero": st["cools_to_zero"],
        "late_frac_right": st["late_frac_right"],
        "late_frac_right_err": st["late_frac_right_err"],
        "late_rho_wall": st["late_rho_wall"], "late_clump": st["late_clump"],
        "late_uniform": st["late_uniform"],
        "late_max_tenth_deviation": st["late_max_tenth_deviation"],
        **{f"late_tenth{k}": st[f"late_tenth{k}"] for k in range(10)},
        "paper_says": sm.params.paper["panels"][panel],
        "sim_time": params["n_steps"] * params["h"], "wall_s": wall_seconds(reps),
    })
    late = st["late_profiles"]
    for k in range(x.size):
        profile_rows.append({"panel": panel, "case": case, "x": x[k], "rho": rho[k],
                             "rho_err": prof["rho_err"][k], "T": T[k],
                             "T_err": prof["T_err"][k], "late_rho": late["rho"][k],
                             "late_rho_err": late["rho_err"][k], "late_T": late["T"][k],
                             "late_T_err": late["T_err"][k]})

    title = f"({panel}) {LABELS[params['thermostat']]}, gamma = {params['gamma']:g}"
    ax.fill_between(x, T - prof["T_err"], T + prof["T_err"], color="C0", alpha=0.3)
    ax.plot(x, T, "C0-", label="T(X)")
    ax.set_ylim(bottom=0)
    ax.set_ylabel("T", color="C0")
    ax2 = ax.twinx()
    ax2.fill_between(x, rho - prof["rho_err"], rho + prof["rho_err"], color="C1", alpha=0.3)
    ax2.plot(x, rho, "C1-", label="rho(X)/rho")
    if not w["steady"]:  # where the gas ends up: the late state's density
        ax2.plot(x, late["rho"], "C1:", lw=1, label=f"late (t >= {st['t_late']:.3g})")
        ax2.legend(fontsize=6, loc="upper center")
    ax2.set_ylim(bottom=0)
    ax2.set_ylabel("rho(X) / rho", color="C1")
    status = (f"steady from t = {w['t_steady']:.3g}: T = {st['T_mean']:.3g} +- {st['T_err']:.2g}"
              if w["steady"] else f"NOT STEADY (see fig5.csv); T = {st['T_mean']:.3g}")
    ax.set_title(f"{title}, {st['n_replicas']} replicas\n{status}", fontsize=8,
                 color="k" if w["steady"] else "red")
    for T_k in st["T_reps"]:
        ax_t.plot(st["t"], T_k, lw=0.4, alpha=0.5)
    ax_t.plot(st["t"], st["T_reps"].mean(axis=0), "k-", lw=0.8, label="replica mean")
    ax_t.axvspan(w["t_steady"], t_end, color="C2" if w["steady"] else "red", alpha=0.15,
                 label="averaged window")
    ax_t.axvline(w["t_mser"], color="k", ls=":", lw=0.8, label="MSER-5")
    ax_t.set_xscale("log")
    if params["gamma"] >= 0.1:
        ax_t.set_yscale("log")
    ax_t.set_title(title + ("" if w["steady"] else "  NOT STEADY"), fontsize=9)
    ax_t.set_xlabel("t")
    ax_t.set_ylabel("T(t)")
    ax_t.legend(fontsize=7)
for ax in axes[1]:
    ax.set_xlabel("X / L")


def claim(name, panel, quantity, ours, err, paper, *, holds, rule_text, evidence):
    r = rows["abcdef".index(panel[0])]
    return {"claim": name, "panel": panel, "quantity": quantity, "ours": ours, "ours_err": err,
            "paper": paper, "holds": bool(holds), "rule": rule_text,
            "steady": bool(all(rows["abcdef".index(p)]["steady"] for p in panel.split("="))),
            "t_end": r["t_end"], "n_replicas": r["n_replicas"], "evidence": evidence}


diff, diff_err, diff_z = difference(stats["a"], stats["d"])
a, c, d, f = (stats[k] for k in "acdf")
claims = [
    claim("a_equals_d", "a=d", "T_a - T_d", diff, diff_err, 0.0,
          holds=abs(diff_z) <= 3.0, rule_text=RULES["equal"],
          evidence=f"T_a = {a['T_mean']:.4f} +- {a['T_err']:.4f}, T_d = {d['T_mean']:.4f} +- "
                   f"{d['T_err']:.4f}: difference {diff:.4f} +- {diff_err:.4f} "
                   f"({diff_z:.1f} errors)"),
    claim("a_flat", "a", "T_drop", a["T_drop"], a["T_drop_err"], 0.0, holds=a["flat"],
          rule_text=RULES["flat"],
          evidence=f"T drops by {a['T_drop']:.3f} +- {a['T_drop_err']:.3f} of T_mean "
                   f"across the box; mirror_corr {a['mirror_corr']:.2f}"),
    claim("d_flat", "d", "T_drop", d["T_drop"], d["T_drop_err"], 0.0, holds=d["flat"],
          rule_text=RULES["flat"],
          evidence=f"T drops by {d['T_drop']:.3f} +- {d['T_drop_err']:.3f} of T_mean "
                   f"across the box; mirror_corr {d['mirror_corr']:.2f}"),
    claim("c_cools_to_zero", "c", "T_late", c["T_late"], c["T_late_err"], 0.0,
          holds=c["cools_to_zero"], rule_text=RULES["cools_to_zero"],
          evidence=f"T = {c['T_late']:.2g} +- {c['T_late_err']:.2g} over t >= "
                   f"{c['t_late']:.3g}; over the second half T ~ t^-a, a = "
                   f"{c['late_exponent']:.2f} +- {c['late_exponent_err']:.2f}"
                   f"; steady: {rows[2]['steady']}"),
    claim("c_uniform_density", "c", "late_max_tenth_deviation", c["late_max_tenth_deviation"],
          np.nan, 0.0, holds=c["late_uniform"], rule_text=RULES["uniform"],
          evidence="late tenths " + ", ".join(f"{c[f'late_tenth{k}']:.3f}" for k in range(10))),
    claim("f_clump_right_wall", "f", "late_frac_right", f["late_frac_right"],
          f["late_frac_right_err"], np.nan, holds=f["late_clump"],
          rule_text=f["late_clump_rule"],
          evidence=f"right-most tenth holds {f['late_frac_right']:.3f} +- "
                   f"{f['late_frac_right_err']:.3f} of the particles over t >= "
                   f"{f['t_late']:.3g}; density at the wall {f['late_rho_wall']:.2f} x mean"),
]
for panel in "be":
    r = rows["abcdef".index(panel)]
    claims.append(claim(f"{panel}_T", panel, "T_mean", r["T_mean"], r["T_err"], r["paper"],
                        holds=abs(r["z"]) <= 3.0, rule_text="|z| <= 3 (errors of the mean)",
                        evidence=f"T = {r['T_mean']:.4f} +- {r['T_err']:.4f} "
                                 f"({r['err_method']}) against {r['paper']} +- "
                                 f"{r['paper_err']}: z = {r['z']:.1f}"))

table = pd.DataFrame(rows)
prov = {"fidelity": sm.params.fidelity, "runs": summaries,
        "steady_rule": "granular1d.paper.steady.steady_window on the replica-mean T(t): MSER-5, "
                       f"whole segments after it (>= {rule['min_segments']}), halves of the "
                       f"window agree within z_max = {rule['z_max']} blocking errors",
        "error_method": "T_err: Student-t 68 % half-width of the replica mean of the window "
                        "averages (one replica: Flyvbjerg-Petersen blocking); profile errors "
                        "the same over replicas (one replica: sem over the window's segments)",
        "late_state": f"the last {rule['late_fraction']} of each run (whole segments)",
        "rules": RULES}
write_table(table, sm.output.csv, sm.output.meta, artifact="fig5", **prov)
write_table(pd.DataFrame(profile_rows), sm.output.profiles, sm.output.profiles_meta,
            artifact="fig5_profiles", **prov)
write_table(pd.DataFrame(claims), sm.output.claims, sm.output.claims_meta,
            artifact="fig5_claims", **prov)
fig.suptitle(f"Fig. 5: steady profiles, rho = 0.2, N = {rows[0]['N']} ({sm.params.fidelity})")
save_figure(fig, sm.output.png, sm.output.pdf, artifact="fig5", **prov)
fig_t.suptitle("T(t) of the Fig. 5 replicas (thin), their mean and the averaged window")
save_figure(fig_t, sm.output.running_png, sm.output.running_pdf, artifact="fig5_running_T",
            **prov)
print(table.to_string())
print(pd.DataFrame(claims).to_string())
