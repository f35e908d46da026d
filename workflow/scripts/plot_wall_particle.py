"""The wall particle's velocity against the Maxwellian, and the energy a particle gains
per step from each boundary (soft, Table I runs).

Nose-Hoover on one degree of freedom is known to be non-ergodic; the histogram shows
whether the tethered wall particle samples the Maxwellian at T_wall here
(granular1d.stats.modes.maxwellian_check). Boundary energy: net and absolute kinetic energy handed
to the particles per step (granular1d.paper.temperatures.boundary_energy).
"""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import stats  # noqa: E402

from granular1d.pipeline.collect import runs_by_case  # noqa: E402
from granular1d.stats.modes import maxwellian_check  # noqa: E402
from granular1d.pipeline.outputs import run_summary, save_figure, write_table  # noqa: E402
from granular1d.paper.temperatures import boundary_energy  # noqa: E402

sm = snakemake  # noqa: F821
runs = runs_by_case(sm.input.runs, sm.config)
nh = runs[sm.params.nh_case]
T_wall = nh[0][2]["T_wall"]
counts = np.sum([s["wall_v_hist"] for s, _, _ in nh], axis=0).astype(float)
check = maxwellian_check(counts, nh[0][0]["wall_v_hist_edges"], T_wall)
v2, kurt, chi2 = check["v2"], check["kurtosis"], check["chi2_per_bin"]

fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
ax.errorbar(check["centres"], check["density"], yerr=check["density_err"], fmt="o", ms=3,
            label="wall particle (NH)")
ax.plot(check["centres"], stats.norm(scale=np.sqrt(T_wall)).pdf(check["centres"]), "k--",
        label=f"Maxwellian, T = {T_wall}")
ax.set_xlabel(r"wall particle velocity [$\sqrt{\epsilon/m}$]")
ax.set_ylabel(r"probability density [$\sqrt{m/\epsilon}$]")
ax.set_title(f"<v^2> = {v2:.3f}, <v^4>/<v^2>^2 = {kurt:.2f} (Maxwellian 3), "
             f"chi2/bin = {chi2:.2f}", fontsize=9)
ax.legend(fontsize=8)

rows = boundary_energy(runs)
rows.append({"thermostat": "wall particle velocity", "v2": v2, "kurtosis": kurt,
             "chi2_per_bin": chi2})
table = pd.DataFrame(rows)
prov = {"runs": [run_summary(a) for reps in runs.values() for _, a, _ in reps]}
write_table(table, sm.output.csv, sm.output.meta, artifact="wall_particle", **prov)
save_figure(fig, sm.output.png, sm.output.pdf, artifact="wall_particle", v2=v2,
            kurtosis=kurt, **prov)
print(table.to_string())
