# The paper's published numbers (PRE 57, 1998), from its tables and text; docs/model.md
# gives the readings adopted where the scanned text is ambiguous.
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
  # alpha of T ~ t^-alpha, soft cooling; weak = gamma 0.001, strong = gamma 0.1 (docs/model.md, reading 5)
  - {rho: 0.2, gamma: 0.001, alpha: 1.16}
  - {rho: 0.2, gamma: 0.1, alpha: 1.39}
  - {rho: 0.83, gamma: 0.001, alpha: 1.90}
  - {rho: 0.83, gamma: 0.1, alpha: 1.59}
fig2:
  mean_ke_T: 0.62
fig5:
  # SPEC "Fig. 5 (a-f)": mean steady-state T at gamma = 0.01, rho = 0.2, N = 1000; the
  # "(6)" and "(1)" read as errors of the mean (as the soft Table I column)
  stochastic_gamma_0.01_T: {value: 0.427, err: 0.006}
  nh_gamma_0.01_T: {value: 0.28, err: 0.01}
  # what the text says of each panel (no number)
  panels:
    a: "wall particle + NH, gamma = 0.001: flat profiles, T equal to (d)"
    b: "wall particle + NH, gamma = 0.01: T = 0.28(1)"
    c: "wall particle + NH, gamma = 0.1: cools to T ~ 0, uniform density"
    d: "stochastic wall, gamma = 0.001: flat profiles, T equal to (a)"
    e: "stochastic wall, gamma = 0.01: T = 0.427(6)"
    f: "stochastic wall, gamma = 0.1: a clump at the right wall"
fig6:
  # SPEC "Fig. 6": ln T against X/L is a straight line over the left half (no number given)
  claim: "exponential temperature profiles, least-squares lines over the left half"
energy_loading:
  # SPEC "Energy loading (text)": the energy a particle gains per step from the boundary
  claim: "stochastic wall several orders of magnitude above the NH wall particle"
  # adopted reading of "several orders of magnitude": a ratio of at least 100
  min_ratio: 100
fig4:
  # Fig. 4 and its text print no numbers but the variant's period; `clump` is the paper's
  # reading of each panel, compared with the table's verdict.
  a_reflecting: {clump: false, reads: "stays near 0 (particles uniformly distributed)"}
  b_stochastic: {clump: true, reads: "moves to the right and stays: the extraordinary state"}
  c_stochastic: {clump: false, reads: "fluctuates about the centre, homogeneous density"}
  variant: {clump: false, reads: "oscillates with a greater amplitude and a long period (about 16 collision times), denser on the right, no clear clump; smaller velocities"}
  variant_period_collision_times: 16
  clustering_N_min_e0.005: 599  # McNamara & Young, quoted in the text
