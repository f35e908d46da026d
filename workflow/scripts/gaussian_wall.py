"""The rigid Gaussian wall has no steady state: T against ln t (rule gaussian_wall).

Table I's runs of the Gaussian wall (elastic rigid gas, N = 100): the replica-mean T(t)
against ln t, the line 1/T = a + b ln t over t >= t_eq (granular1d.paper.windows, errors from the
replicas), and the time at which it gives the paper's T = 0.15 (observed when the data
reach it, else extrapolated along the fitted line).
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.pipeline.collect import runs_by_case  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402
from granular1d.paper.windows import inverse_log_decay_replicas  # noqa: E402

sm = snakemake  # noqa: F821
reps = runs_by_case(sm.input.runs, sm.config)[sm.params.case]
p = reps[0][2]
target = sm.params.paper["value"]
curves = [(s["t"], s["T"]) for s, _, _ in reps]
fit = inverse_log_decay_replicas(curves, target, p["t_eq"])
table = pd.DataFrame([{"thermostat": sm.params.case, "paper": target, **fit,
                       "t_eq": p["t_eq"], "N": p["N"]}])

t = curves[0][0]
T = np.mean([T for _, T in curves], axis=0)
keep = t > 0
fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
Ts = np.array([T for _, T in curves])
err = Ts.std(axis=0, ddof=1) / np.sqrt(len(curves)) if len(curves) > 1 else 0 * T
ax.fill_between(np.log(t[keep]), (T - err)[keep], (T + err)[keep], color="C0", alpha=0.3,
                lw=0)
ax.plot(np.log(t[keep]), T[keep], lw=0.6,
        label=f"replica mean ({fit['n_replicas']} replicas, band: s.e.)")
lt_hi = np.log(t[-1])
if np.isfinite(fit["t_target"]):
    lt_hi = max(lt_hi, min(np.log(fit["t_target"]) * 1.05, 3 * np.log(t[-1])))
grid = np.linspace(np.log(p["t_eq"]), lt_hi, 200)
ax.plot(grid, 1 / (fit["a"] + fit["b"] * grid), "k--", lw=0.8,
        label=f"1/T = {fit['a']:.2f} + {fit['b']:.3f} ln t")
ax.axhline(target, color="C3", lw=0.8, label=f"paper {target}")
if np.isfinite(fit["t_target"]):
    ax.axvline(np.log(fit["t_target"]), color="C3", ls=":", lw=0.8,
               label=f"T = {target} at t = {fit['t_target']:.3g}")
ax.set_xlabel(r"ln (t / $t_0$)")
ax.set_ylabel(r"T / $T_{wall}$")
ax.set_title(f"Rigid elastic gas, N = {p['N']}, Gaussian wall: no steady state", fontsize=10)
ax.legend(fontsize=8)
prov = {"runs": [run_summary(a) for _, a, _ in reps], "fidelity": sm.params.fidelity}
write_table(table, sm.output.csv, sm.output.meta, artifact="gaussian_wall", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="gaussian_wall", **prov)
print(table.to_string())
