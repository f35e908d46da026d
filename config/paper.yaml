# The paper's published numbers and claims (PRE 57, 1998), each once: from its tables, figures
# and text. A mapping with a `rule` is a claim the report judges (docs/report.md: the fields,
# the rules, how to add one); the aggregation steps read the numbers (value, err, clump, ...)
# and never the report's fields. docs/model.md gives the readings adopted where the scanned
# text is ambiguous; `doubtful` marks entries the scan may have misread and `alternatives` the
# readings it may hide.
fig1:
  gaussian_cools:
    where: "Fig. 1(a)"
    says: "the Gaussian wall sets the temperature of the rigid gas below T_wall"
    pm: claim
    rule: below
    from: {ours: {table: table1, row: {system: rigid, thermostat: gaussian}}}
    args: {limit: 1.0}
  constant_unit_speed:
    where: "Fig. 1(b)"
    says: "the constant wall gives T = 1, but every speed becomes sqrt(T_wall): no equilibrium"
    pm: claim
    rule: every_speed_equal
    from: {ours: {table: table1, row: {system: rigid, thermostat: constant}}}
    args: {min_fraction: 0.99}
  stochastic_frequency_hold:
    where: "Fig. 1(c, d)"
    says: "the frequency and stochastic walls hold T = T_wall"
    pm: claim
    rule: each_holds
    from: {ours: {table: table1, row: {system: rigid, thermostat: [stochastic, frequency_a]}}}
    args: {target: 1.0}
table1:
  soft_average_steps: 500000  # a run setting: "averaged over 5x10^5 steps after equilibration"
  rigid:
    # the rigid column's "+-" is the rms of the instantaneous T (docs/model.md)
    gaussian:
      where: "Table I, rigid, Gaussian wall"
      says: "final temperature T"
      value: 0.15
      err: 0.05
      pm: spread
      rule: no_steady_state
      from:
        ours: {table: table1, row: {system: rigid, thermostat: gaussian}}
        decay: {table: gaussian_wall}
    stochastic:
      where: "Table I, rigid, stochastic wall"
      says: "final temperature T"
      value: 1.08
      err: 0.14
      doubtful: "1.08 may be 1.00 or 1.03 misread"
      alternatives: [1.00, 1.03]
      pm: spread
      rule: rms_spread_mean
      from: {ours: {table: table1, row: {system: rigid, thermostat: stochastic}}}
    constant:
      where: "Table I, rigid, constant wall"
      says: "final temperature T"
      value: 1.08
      err: 0.03
      doubtful: "1.08 may be 1.00 or 1.03 misread"
      alternatives: [1.00, 1.03]
      pm: spread
      rule: bounded_by_wall
      from: {ours: {table: table1, row: {system: rigid, thermostat: constant}}}
      args: {bound: 1.0}  # T_wall: the constant wall returns every speed as sqrt(T_wall)
    frequency_a:
      where: "Table I, rigid, frequency (a)"
      says: "final temperature T"
      value: 1.08
      err: 0.13
      doubtful: "1.08 may be 1.00 or 1.03 misread"
      alternatives: [1.00, 1.03]
      pm: spread
      rule: rms_spread_mean
      from: {ours: {table: table1, row: {system: rigid, thermostat: frequency_a}}}
    frequency_b:
      where: "Table I, rigid, frequency (b)"
      says: "final temperature T"
      value: 1.02
      err: 0.09
      pm: spread
      rule: rms_spread_mean
      from: {ours: {table: table1, row: {system: rigid, thermostat: frequency_b}}}
  soft:
    # the soft column's "+-" (0.005-0.02) is far below the rms of N = 100: an error of the mean
    gaussian: &soft_T
      where: "Table I, soft, Gaussian wall"
      says: "final temperature T"
      value: 0.62
      err: 0.02
      pm: mean
      rule: number
      from: {ours: {table: table1, row: {system: soft, thermostat: gaussian}}}
      args: {value: ours, err: ours_err, n: n_replicas, steady: all_equilibrated}
    stochastic:
      <<: *soft_T
      where: "Table I, soft, stochastic wall"
      value: 0.98
      err: 0.02
      from: {ours: {table: table1, row: {system: soft, thermostat: stochastic}}}
    constant:
      <<: *soft_T
      where: "Table I, soft, constant wall"
      value: 0.507
      err: 0.005
      from: {ours: {table: table1, row: {system: soft, thermostat: constant}}}
    frequency_a:
      <<: *soft_T
      where: "Table I, soft, frequency (a)"
      value: 1.01
      err: 0.012
      from: {ours: {table: table1, row: {system: soft, thermostat: frequency_a}}}
    frequency_b:
      <<: *soft_T
      where: "Table I, soft, frequency (b)"
      value: 0.49
      err: 0.02
      from: {ours: {table: table1, row: {system: soft, thermostat: frequency_b}}}
    wall_particle_nh:
      <<: *soft_T
      where: "Table I, soft, wall particle + NH"
      value: 0.99
      err: 0.01
      from: {ours: {table: table1, row: {system: soft, thermostat: wall_particle_nh}}}
fig2:
  mean_ke_T:
    where: "Fig. 2 and its text"
    says: "the system's mean temperature, T = 0.62"
    value: 0.62
    pm: digits
    rule: mean_of_replicas_or_same_system
    from:
      ours: {table: fig2}
      same_system: {table: table1, row: {system: soft, thermostat: gaussian}}
  no_equipartition:
    where: "Fig. 2"
    says: "the particle at the Gaussian wall is well below the mean: no equipartition"
    pm: claim
    rule: first_below_mean
    from: {ours: {table: fig2}}
table2:
  # alpha of T ~ t^-alpha, soft cooling; weak = gamma 0.001, strong = gamma 0.1 (docs/model.md)
  - &table2_alpha
    key: rho0.2_gamma0.001
    rho: 0.2
    gamma: 0.001
    alpha: 1.16
    where: "Table II, rho = 0.2, weak inelasticity"
    says: "cooling exponent alpha of T ~ t^-alpha"
    pm: window
    rule: master_curve_reaches
    from:
      master: {table: table2_crossings, row: {rho: 0.2, paper_gamma: 0.001, curve: all}}
      fit: {table: table2, row: {rho: 0.2, gamma: 0.001}}
  - <<: *table2_alpha
    key: rho0.2_gamma0.1
    gamma: 0.1
    alpha: 1.39
    where: "Table II, rho = 0.2, strong inelasticity"
    from:
      master: {table: table2_crossings, row: {rho: 0.2, paper_gamma: 0.1, curve: all}}
      fit: {table: table2, row: {rho: 0.2, gamma: 0.1}}
  - <<: *table2_alpha
    key: rho0.83_gamma0.001
    rho: 0.83
    alpha: 1.90
    printed: "1.90"
    where: "Table II, rho = 0.83, weak inelasticity"
    from:
      master: {table: table2_crossings, row: {rho: 0.83, paper_gamma: 0.001, curve: all}}
      fit: {table: table2, row: {rho: 0.83, gamma: 0.001}}
  - <<: *table2_alpha
    key: rho0.83_gamma0.1
    rho: 0.83
    gamma: 0.1
    alpha: 1.59
    where: "Table II, rho = 0.83, strong inelasticity"
    from:
      master: {table: table2_crossings, row: {rho: 0.83, paper_gamma: 0.1, curve: all}}
      fit: {table: table2, row: {rho: 0.83, gamma: 0.1}}
fig3:
  power_law:
    where: "Fig. 3"
    says: "after a transient, ln T falls linearly in ln t: soft cooling is a power law"
    pm: claim
    rule: power_law
    from:
      fit: {table: table2, row: {rho: 0.83, gamma: 0.001}}
      slope: {table: table2_slope, row: {rho: 0.83}}
    args: {max_spread: 0.05}  # adopted reading: the local slope constant to +-0.05
table2_windows:
  alpha_depends_on_gamma:
    where: "Table II"
    says: "at fixed density alpha depends on the inelasticity (weak against strong)"
    pm: claim
    rule: gamma_dependence
    section: table2
    from: {windows: {table: table2_windows}}
    args: {max_diff: 0.05}  # adopted: a collapse leaves differences far below the paper's 0.2-0.3
eq17:
  prefactor_N100: &eq17_rate
    where: "Eq. (17), rigid, N = 100"
    says: "rigid cooling follows T0 / (1 + 2 e rho U0 t)^2"
    pm: claim
    rule: rate_prefactor
    from: {ours: {table: eq17, row: {case: N100}}}
    args: {haff_tol: 0.05}
  prefactor_N200:
    <<: *eq17_rate
    where: "Eq. (17), rigid, N = 200"
    from: {ours: {table: eq17, row: {case: N200}}}
  alpha_N100: &eq17_alpha
    where: "Eq. (17), rigid, N = 100"
    says: "rigid cooling: T ~ t^-alpha with alpha = 2"
    value: 2
    pm: law
    rule: law_exponent
    from: {ours: {table: eq17, row: {case: N100}}}
    # the exponent of T0 / (1 + t / tau)^alpha with tau free; adopted reading of
    # "homogeneous cooling": the rate at the end within 2 % of the Haff rate of its speeds
    args: {value: alpha_free, err: alpha_free_err, sys: alpha_free_sys, homogeneous_tol: 0.02}
  alpha_N200:
    <<: *eq17_alpha
    where: "Eq. (17), rigid, N = 200"
    from: {ours: {table: eq17, row: {case: N200}}}
  soft_alpha_to_2:
    where: "text after Table II"
    says: "soft alpha approaches the rigid 2 at high density and weak inelasticity"
    value: 2
    pm: claim
    rule: approaches
    from: {slope: {table: table2_slope, row: {rho: 0.83, gamma: 0.001}}}
    args: {target: 2.0, tol: 0.1}  # adopted reading of "approaches": within 0.1
velocity_dist:
  no_bimodal:
    where: "text, Sec. V B"
    says: "soft cooling gives no bimodal velocity distribution (unlike rigid, McNamara & Young)"
    pm: claim
    rule: unimodal
    from: {ours: {table: velocity_dist, row: {system: soft}}}
    args: {max_dip: 0.1, min_z: 3.0}  # adopted reading: a dip of > 10 %, 3 Poisson errors
fig4:
  # Fig. 4 and its text print no numbers but the variant's period; `clump` is the paper's
  # reading of each panel (the fig4 step writes it beside its own verdict).
  a_reflecting: &fig4_panel
    clump: false
    reads: "stays near 0 (particles uniformly distributed)"
    where: "Fig. 4(a)"
    says: "reflecting walls, e = 0.005: <x> stays near 0, uniform density"
    pm: claim
    rule: clump
    from: {ours: {table: fig4, row: {case: a_reflecting}}}
    args: {clump: false}
  b_stochastic:
    <<: *fig4_panel
    clump: true
    reads: "moves to the right and stays: the extraordinary state"
    where: "Fig. 4(b)"
    says: "stochastic wall, e = 0.005: <x> moves right and stays, a clump"
    from: {ours: {table: fig4, row: {case: b_stochastic}}}
    args: {clump: true}
  c_stochastic:
    <<: *fig4_panel
    reads: "fluctuates about the centre, homogeneous density"
    where: "Fig. 4(c)"
    says: "stochastic wall, e = 1e-7: <x> fluctuates about 0, uniform density"
    from: {ours: {table: fig4, row: {case: c_stochastic}}}
  variant:
    clump: false
    reads: "oscillates with a greater amplitude and a long period (about 16 collision times), denser on the right, no clear clump; smaller velocities"
    where: "text on Fig. 4"
    says: "a lattice start with one moving particle: larger oscillation of <x>, no clear clump"
    pm: claim
    rule: larger_oscillation_no_clump
    from: {ours: {table: fig4, row: {case: variant}}}
  variant_period_collision_times:
    value: 16
    where: "text on Fig. 4"
    says: "the variant's <x> oscillates with a period of about 16 collision times"
    pm: digits
    rule: period
    from: {ours: {table: fig4, row: {case: variant}}}
  clustering_N_min_e0.005:
    value: 599  # McNamara & Young, quoted in the text
    where: "text, Sec. V B (quoting McNamara & Young)"
    says: "clustering sets in above N_min = 599 particles at e = 0.005"
    pm: digits
    rule: onset_crossing
    from: {ours: {table: onset_nmin}}
fig5:
  # mean steady-state T at gamma = 0.01, rho = 0.2, N = 1000; the "(6)" and "(1)" read as
  # errors of the mean (as the soft Table I column)
  stochastic_gamma_0.01_T: &fig5_T
    value: 0.427
    err: 0.006
    where: "Fig. 5(e)"
    says: "stochastic wall, gamma = 0.01: steady T"
    pm: mean
    rule: number
    from: {ours: {table: fig5, row: {thermostat: stochastic, gamma: 0.01}}}
    args: {value: T_mean, err: T_err, steady: steady, plateau: T_err_plateau, t_end: t_end}
  nh_gamma_0.01_T:
    <<: *fig5_T
    value: 0.28
    err: 0.01
    where: "Fig. 5(b)"
    says: "wall particle + NH, gamma = 0.01: steady T"
    from: {ours: {table: fig5, row: {thermostat: wall_particle_nh, gamma: 0.01}}}
  a_equals_d:
    where: "Fig. 5(a, d)"
    says: "gamma = 0.001: flat profiles, the same T with either thermostat"
    pm: claim
    rule: flat_and_equal
    from: {ours: {table: fig5, row: {gamma: 0.001}}}
    args: {max_tilt: 0.1}  # adopted reading of "flat": T varies by <= 10 % across the box
  c_cools:
    where: "Fig. 5(c)"
    says: "wall particle + NH, gamma = 0.1: the gas cools to T ~ 0 with a uniform density"
    pm: claim
    rule: cold_and_uniform
    from: {ours: {table: fig5, row: {thermostat: wall_particle_nh, gamma: 0.1}}}
    args: {max_T: 0.05, max_rho: 1.5}  # adopted readings of "T ~ 0" and "uniform"
  f_clump:
    where: "Fig. 5(f)"
    says: "stochastic wall, gamma = 0.1: a clump at the right wall"
    pm: claim
    rule: clump_at_right
    from: {ours: {table: fig5, row: {thermostat: stochastic, gamma: 0.1}}}
    args: {min_rho: 2.0}  # adopted reading of "a clump": twice the mean density
  # what the text says of each panel (shown beside the figure)
  panels:
    a: "wall particle + NH, gamma = 0.001: flat profiles, T equal to (d)"
    b: "wall particle + NH, gamma = 0.01: T = 0.28(1)"
    c: "wall particle + NH, gamma = 0.1: cools to T ~ 0, uniform density"
    d: "stochastic wall, gamma = 0.001: flat profiles, T equal to (a)"
    e: "stochastic wall, gamma = 0.01: T = 0.427(6)"
    f: "stochastic wall, gamma = 0.1: a clump at the right wall"
fig6:
  claim: "exponential temperature profiles, least-squares lines over the left half"
  where: "Fig. 6"
  says: "ln T against X/L is a straight line over the left half: exponential profiles"
  pm: claim
  rule: exponential_profile
  from: {ours: {table: fig6}}
  args: {max_chi2: 3.0}
energy_loading:
  claim: "stochastic wall several orders of magnitude above the NH wall particle"
  # adopted reading of "several orders of magnitude": a ratio of at least 100
  min_ratio: 100
  where: "text, Sec. V C"
  says: "the energy a particle gains per step at the boundary: the stochastic wall's is several orders of magnitude above the NH wall particle's"
  pm: claim
  rule: energy_per_step
  from:
    ratio: {table: energy_loading_ratio}
    nh: {table: energy_loading, row: {thermostat: wall_particle_nh}}
# The readings of the scan the project adopts (docs/model.md), stated in the report so a
# reader can disagree with them; the numbers that bear on each are in the rows above.
readings:
  - reading: "Dissipation -gamma D^(1/2) dD/dt (the scan garbles the exponent; the viscoelastic form of Brilliantov et al. the paper cites)"
    evidence: "with it Fig. 5(e) comes out near the quoted 0.427(6) (row fig5.stochastic_gamma_0.01_T); a reference run with D^(3/2) gave about 0.92 and flat profiles"
  - reading: "The wall particle is tethered at x0 = -2^(1/6), one WCA cut-off left of the box edge, and has mass 1 (the paper puts it at 0, mass unstated)"
    evidence: "the lattice start then overlaps nothing; x0 = 0 makes the gas about 1 % denser"
  - reading: "Frequency thermostat pairing: rigid period 0.0243 and soft every 100th step are row (a), rigid 2.4299 and soft every step row (b)"
    evidence: "the rigid rms of rows (a) and (b) in Table I against the printed 0.13 and 0.09"
  - reading: "Hard rods of length sigma in a box L are point particles in a box L - N sigma"
    evidence: "an exact mapping in 1D (positions shift by i sigma; velocities and collision times are unchanged), so the point-particle runs stand for rods"
  - reading: "Table II: weak = gamma 0.001, strong = gamma 0.1; gamma 0.01 is shown too"
    evidence: "gamma 0.001 as in Fig. 3, 0.1 the largest gamma of Fig. 5"
  - reading: "Table I rigid +- is the rms fluctuation of the instantaneous T, not an error of the mean"
    evidence: "our rms beside the printed 0.05, 0.14, 0.03, 0.13, 0.09 in the Table I rows; sqrt(2/N) = 0.141 for N = 100"
  - reading: "Fig. 2's mean T = 0.62 is Table I's soft Gaussian entry (the same system)"
    evidence: "the same N, density and wall; the row judges it with the larger of the two errors"
