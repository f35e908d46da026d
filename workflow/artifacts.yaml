# Every artifact the pipeline makes, one entry per rule (the name is the rule's): its outputs
# under results/{fidelity}/ and what it shows. `rule all` (Snakefile), the report's sections,
# the artifact checks of tests/test_pipeline.py and `granular1d artifacts` are made from this
# table; the Snakefile holds the rules to it (granular1d.pipeline.artifacts.check).
fig1:
  outputs: [figures/fig1.png, figures/fig1.pdf, tables/fig1.csv, tables/fig1.provenance.json]
  shows: "Fig. 1: T(t) of the elastic rigid gas under the Gaussian, constant, frequency and stochastic walls"
fig2:
  outputs: [figures/fig2.png, figures/fig2.pdf, tables/fig2.csv, tables/fig2.provenance.json]
  shows: "Fig. 2: per-particle temperature of the soft gas beside a Gaussian wall"
table1:
  outputs: [tables/table1.csv, tables/table1.provenance.json]
  shows: "Table I: final temperature per thermostat, rigid and soft, beside the paper's"
table2:
  outputs: [tables/table2.csv, tables/table2.provenance.json]
  shows: "Table II: soft cooling exponents alpha with their fit windows"
fig3:
  outputs: [figures/fig3.png, figures/fig3.pdf]
  shows: "Fig. 3: ln T against ln t of soft cooling with the fitted line"
local_slope:
  outputs: [figures/local_slope.png, figures/local_slope.pdf]
  shows: "the local cooling exponent against gamma t behind Table II"
eq17:
  outputs: [tables/eq17.csv, tables/eq17.provenance.json, figures/eq17.png, figures/eq17.pdf]
  shows: "rigid cooling against Eq. (17) and the Haff rate"
velocity_dist:
  outputs: [tables/velocity_dist.csv, tables/velocity_dist.provenance.json,
            figures/velocity_dist.png, figures/velocity_dist.pdf]
  shows: "velocity distributions at the end of cooling, soft beside rigid"
wall_particle:
  outputs: [tables/wall_particle.csv, tables/wall_particle.provenance.json,
            figures/wall_particle.png, figures/wall_particle.pdf]
  shows: "the Nose-Hoover wall particle's velocities against the Maxwellian; boundary energy per step"
gaussian_wall:
  outputs: [tables/gaussian_wall.csv, tables/gaussian_wall.provenance.json,
            figures/gaussian_wall.png, figures/gaussian_wall.pdf]
  shows: "the elastic Gaussian wall's slow cooling, 1/T = a + b ln t, beside Table I's Gaussian entry"
table2_windows:
  outputs: [tables/table2_windows.csv, tables/table2_windows.provenance.json,
            tables/table2_slope.csv, tables/table2_slope.provenance.json]
  shows: "Table II on common gamma t windows and where the local slope crosses the paper's alpha"
table2_master:
  outputs: [tables/table2_master.csv, tables/table2_master.provenance.json,
            tables/table2_crossings.csv, tables/table2_crossings.provenance.json,
            figures/table2_master.png, figures/table2_master.pdf]
  shows: "Table II on its master curve: the local slope against gamma t of all gamma together, every crossing of the paper's alphas"
table2_peak:
  outputs: [tables/table2_peak.csv, tables/table2_peak.provenance.json]
  shows: "Table II, rho = 0.83: the local slope's peak against N and the step bound (the referee target adds N = 4000, fixed h, exponent 3/2)"
fig4:
  outputs: [tables/fig4.csv, tables/fig4.provenance.json, figures/fig4.png, figures/fig4.pdf]
  shows: "Fig. 4: the rigid inelastic gas's centre of mass and profiles: clump (extraordinary state) or uniform"
fig5:
  outputs: [tables/fig5.csv, tables/fig5.provenance.json, tables/fig5_profiles.csv,
            tables/fig5_profiles.provenance.json, tables/fig5_claims.csv,
            tables/fig5_claims.provenance.json, figures/fig5.png, figures/fig5.pdf,
            figures/fig5_running_T.png, figures/fig5_running_T.pdf]
  shows: "Fig. 5: steady temperature profiles of the dissipative soft gas over replicas, and the table deciding each panel's claim"
fig5_exponent:
  outputs: [tables/fig5_exponent.csv, tables/fig5_exponent.provenance.json,
            figures/fig5_exponent.png, figures/fig5_exponent.pdf]
  shows: "Fig. 5 (e) with the dissipation exponent 3/2 beside the adopted 1/2: the evidence for the reading"
fig6:
  outputs: [tables/fig6.csv, tables/fig6.provenance.json, figures/fig6.png, figures/fig6.pdf]
  shows: "Fig. 6: steady density profiles of the dissipative soft gas"
energy_loading:
  outputs: [tables/energy_loading.csv, tables/energy_loading.provenance.json,
            tables/energy_loading_ratio.csv, tables/energy_loading_ratio.provenance.json,
            figures/energy_loading.png, figures/energy_loading.pdf]
  shows: "the energy each boundary hands in, per event, per contact and per unit time, against the dissipation"
onset:
  outputs: [tables/onset.csv, tables/onset.provenance.json, tables/onset_nmin.csv,
            tables/onset_nmin.provenance.json, figures/onset.png, figures/onset.pdf]
  shows: "collapse onset of the cooling rigid gas at e = 0.005 against N: the fraction collapsed before t, and the N where it crosses 1/2 (the paper's quoted N_min = 599)"
stability:
  outputs: [tables/stability.csv, tables/stability.provenance.json, figures/stability.png,
            figures/stability.pdf]
  shows: "stiff and extreme cases of both engines: stable, or a clear error"
error_vs_cost:
  outputs: [tables/error_vs_cost.csv, tables/error_vs_cost.provenance.json,
            tables/error_vs_cost_fits.csv, tables/error_vs_cost_fits.provenance.json,
            tables/timestep_checks.csv, tables/timestep_checks.provenance.json,
            figures/error_vs_cost.png, figures/error_vs_cost.pdf,
            figures/timestep_checks.png, figures/timestep_checks.pdf]
  shows: "the error of every judged number against averaging time and CPU seconds, its fitted slope beside -1/2; the time-step checks (soft engine, cooling h_max, Fig. 5 (e) h)"
report:
  outputs: [report/report.md, report/report.html]
  shows: "the comparison report: our number beside the paper's, its error, cost and verdict"
