# The paper's published numbers (PRE 57, 1998), as restated in shared/paper/SPEC.md.
# value +- err as printed; `doubtful` marks entries the scan may have misread and
# `alternatives` the readings it may hide (the report calls a match 'ambiguous in scan').
table1:
  soft_average_steps: 500000  # "averaged over 5x10^5 steps after equilibration"
  rigid:
    gaussian: {value: 0.15, err: 0.05}
    stochastic: {value: 1.08, err: 0.14, doubtful: "1.08 may be 1.00 or 1.03 misread",
                  alternatives: [1.00, 1.03]}
    constant: {value: 1.08, err: 0.03, doubtful: "1.08 may be 1.00 or 1.03 misread",
                  alternatives: [1.00, 1.03]}
    frequency_a: {value: 1.08, err: 0.13, doubtful: "1.08 may be 1.00 or 1.03 misread",
                  alternatives: [1.00, 1.03]}
    frequency_b: {value: 1.02, err: 0.09}
  soft:
    gaussian: {value: 0.62, err: 0.02}
    stochastic: {value: 0.98, err: 0.02}
    constant: {value: 0.507, err: 0.005}
    frequency_a: {value: 1.01, err: 0.012}
    frequency_b: {value: 0.49, err: 0.02}
    wall_particle_nh: {value: 0.99, err: 0.01}
table2:
  # alpha of T ~ t^-alpha, soft cooling; weak = gamma 0.001, strong = gamma 0.1 (SPEC reading)
  - {rho: 0.2, gamma: 0.001, alpha: 1.16}
  - {rho: 0.2, gamma: 0.1, alpha: 1.39}
  - {rho: 0.83, gamma: 0.001, alpha: 1.90}
  - {rho: 0.83, gamma: 0.1, alpha: 1.59}
fig2:
  mean_ke_T: 0.62
fig5:
  stochastic_gamma_0.01_T: {value: 0.427, err: 0.006}
  nh_gamma_0.01_T: {value: 0.28, err: 0.01}
