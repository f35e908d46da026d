# Every artifact the pipeline makes, one entry per rule (the name is the rule's): its outputs
# under results/{fidelity}/ and what it shows. `rule all` (Snakefile), the artifact checks of
# tests/test_pipeline.py and the README's list are made from this table.
fig1:
  outputs: [figures/fig1.png, figures/fig1.pdf]
  shows: "Fig. 1: T(t) of the elastic rigid gas under the Gaussian, constant, frequency and stochastic walls"
fig2:
  outputs: [figures/fig2.png, figures/fig2.pdf]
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
