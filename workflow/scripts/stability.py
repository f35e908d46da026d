"""Table and figure of the stability cases (rule stability; granular1d.paper.stability).

Left: the soft engine's energy drift per particle and unit time against h (elastic,
reflecting walls, cases with a fixed h), with an h^2 line through h = 0.002. Right: each
case's outcome. The script stops (no table) if a case came out as garbage: that is an
engine bug to fix, never a row to publish.
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granular1d.pipeline.outputs import save_figure, write_table  # noqa: E402
from granular1d.paper.stability import (  # noqa: E402
    ACCURACY_TOL, STATUSES, cases_from_config, run_stability)

sm = snakemake  # noqa: F821
cases = cases_from_config(sm.params.block)
tol = sm.params.block.get("accuracy_tol", ACCURACY_TOL)
table = pd.DataFrame(run_stability(cases, seed=sm.params.seed, accuracy_tol=tol))
print(table.to_string())
garbage = table[table.status == "garbage"]
if len(garbage):
    raise SystemExit(f"garbage results (engine detection to fix): {garbage[['case', 'message']]}")

table["h"] = [cases[c]["params"].get("h", 0.002) if e == "soft" else np.nan
              for c, e in zip(table.case, table.engine)]
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 0.22 * len(table) + 1.5),
                             constrained_layout=True, gridspec_kw={"width_ratios": [1, 1.3]})
drift = table[table.case.str.startswith("soft_h_") & table.energy_drift.notna()]
ax.loglog(drift.h, drift.energy_drift.abs(), "o", label="|energy drift|")
ref = drift[np.isclose(drift.h, 0.002)]
if len(ref):
    hs = np.geomspace(drift.h.min(), drift.h.max())
    ax.loglog(hs, ref.energy_drift.abs().iloc[0] * (hs / 0.002) ** 2, "k--", lw=0.8,
              label="h^2 through h = 0.002")
ax.set_xlabel("h")
ax.set_ylabel("energy drift per particle and unit time")
ax.set_title("Soft, elastic, reflecting walls, N = 100, rho = 0.83", fontsize=9)
ax.legend(fontsize=8)
colours = dict(zip(STATUSES, ("tab:green", "gold", "tab:blue", "tab:orange", "tab:purple",
                              "tab:brown", "tab:red")))
y = np.arange(len(table))[::-1]
for yi, row in zip(y, table.itertuples()):
    bx.plot(0, yi, "s", color=colours[row.status], ms=8)
    mark = "" if row.as_expected else "  (UNEXPECTED)"
    bx.text(0.04, yi, f"{row.case}: {row.status}{mark}", va="center", fontsize=7)
bx.set_xlim(-0.05, 1)
bx.set_ylim(-1, len(table))
bx.axis("off")
bx.set_title("Outcome of each case (before any work or during the run)", fontsize=9)
prov = {"fidelity": sm.params.fidelity, "seed": sm.params.seed, "cases": cases,
        "measures": "energy_drift: slope of total energy per particle against t (soft, "
                    "elastic, reflecting); energy_change: (E_end - E_0) / |E_0| (soft); "
                    "energy_balance: |E_end - (E_0 + wall - dissipated)| / exchanged (rigid); "
                    "event_rate: pair collisions (rigid) or wall hits (soft) per particle and "
                    "unit time; cpu_s: process time of the case"}
write_table(table, sm.output.csv, sm.output.meta, artifact="stability", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="stability", **prov)
