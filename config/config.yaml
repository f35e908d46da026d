# granular1d: one block per scene. A scene is a set of cases (thermostats, parameters)
# run as independent replicas; `params` are the physics shared by its cases, each case
# adds its own. `lengths` holds run lengths and replica counts per fidelity: a profile
# picks the fidelity (profiles/quick sets fidelity=quick) and changes nothing else.
# Rigid units: L = 1, velocities in sqrt(T_wall), time in L sqrt(m / kB T_wall) (SPEC).

fidelity: paper
seed: 1998

scenes:
  fig1:
    engine: rigid
    observables: [temperature]
    params: {N: 100, L: 1.0, e: 0.0, T0: 1.0, T_wall: 1.0, init: random}
    cases:
      gaussian: {thermostat: gaussian}
      constant: {thermostat: constant}
      frequency: {thermostat: frequency, period: 0.0243}
      stochastic: {thermostat: stochastic}
    lengths:
      paper: {t_end: 1000.0, sample_dt: 0.5, replicas: 1}
      quick: {t_end: 50.0, sample_dt: 0.1, replicas: 1}

  table1_rigid:
    engine: rigid
    observables: [temperature, final_state]
    params: {N: 100, L: 1.0, e: 0.0, T0: 1.0, T_wall: 1.0, init: random}
    cases:
      gaussian: {thermostat: gaussian}
      stochastic: {thermostat: stochastic}
      constant: {thermostat: constant}
      frequency_a: {thermostat: frequency, period: 0.0243}
      frequency_b: {thermostat: frequency, period: 2.4299}
    lengths:
      paper: {t_end: 2000.0, t_eq: 200.0, sample_dt: 0.5, replicas: 16}
      quick: {t_end: 200.0, t_eq: 20.0, sample_dt: 0.5, replicas: 4}

  # Soft WCA particles (units sigma = epsilon = m = 1), elastic (gamma = 0), h = 0.002.
  # Time averages start where MSER finds the end of the transient (recorded per run).
  table1_soft:
    engine: soft
    observables: [temperature, wall_v_hist, boundary_energy]
    params: {N: 100, rho: 0.83, gamma: 0.0, h: 0.002, T0: 1.0, T_wall: 1.0}
    cases:
      gaussian: {thermostat: gaussian}
      stochastic: {thermostat: stochastic}
      constant: {thermostat: constant}
      frequency_a: {thermostat: frequency, period_steps: 100}
      frequency_b: {thermostat: frequency, period_steps: 1}
      wall_particle_nh: {thermostat: wall_particle_nh, nh_tau: 0.15, tether_k: 100.0}
    lengths:
      paper: {n_steps: 1200000, sample_every: 100, replicas: 8}
      quick: {n_steps: 100000, sample_every: 100, replicas: 4}

  fig2:
    engine: soft
    observables: [temperature, particle_ke]
    params: {N: 100, rho: 0.83, gamma: 0.0, h: 0.002, T0: 1.0, T_wall: 1.0}
    cases:
      gaussian: {thermostat: gaussian}
    lengths:
      paper: {n_steps: 1100000, eq_steps: 100000, sample_every: 100, replicas: 4}
      quick: {n_steps: 200000, eq_steps: 40000, sample_every: 100, replicas: 2}

  # Cooling (no thermostat: both walls reflect), soft: Table II, Fig. 3, local slopes.
  # The step grows as the gas cools (h = min(h_max, h sqrt(T0/T)); validated against
  # fixed h = 0.002 in tests/test_soft_cooling.py). Curves collapse onto f(gamma t), so
  # run lengths are given in gamma t.
  cooling_soft:
    engine: soft
    observables: [temperature, final_state]
    params: {N: 1000, T0: 1.0, h: 0.002, h_mode: adaptive, h_max: 0.01, thermostat: reflecting}
    cases:
      rho0.2_gamma0.001: {rho: 0.2, gamma: 0.001}
      rho0.2_gamma0.01: {rho: 0.2, gamma: 0.01}
      rho0.2_gamma0.1: {rho: 0.2, gamma: 0.1}
      rho0.83_gamma0.001: {rho: 0.83, gamma: 0.001}
      rho0.83_gamma0.01: {rho: 0.83, gamma: 0.01}
      rho0.83_gamma0.1: {rho: 0.83, gamma: 0.1}
    # Fit window of alpha: quick fixes it in gamma t (CI compares alphas with `expect`);
    # paper uses the automatic flat-slope rule, or the run's last decade where none exists.
    fit:
      quick: {window_gamma_t: [3.0, 10.0]}
      paper: {fallback: last_decade}
      # The report's common windows in gamma t (rule table2_windows): every case fitted
      # over the same windows, so alpha's dependence on the window is visible.
      window_grid_gamma_t: [[1, 3], [3, 10], [10, 30], [30, 100], [100, 300], [300, 1000]]
    # CI: quick-profile alphas recorded with fixed seeds (4 replicas, window gamma t
    # [3, 10]; err = replica standard error); tests/test_pipeline.py
    expect:
      quick:
        rho0.2_gamma0.001: {alpha: 0.13096, err: 0.00020}
        rho0.2_gamma0.01: {alpha: 0.13043, err: 0.00044}
        rho0.2_gamma0.1: {alpha: 0.13142, err: 0.00089}
        rho0.83_gamma0.001: {alpha: 1.03527, err: 0.00105}
        rho0.83_gamma0.01: {alpha: 1.03709, err: 0.00088}
        rho0.83_gamma0.1: {alpha: 1.03513, err: 0.00235}
    lengths:
      paper:
        replicas: 8
        gamma_sample_dt: 0.01
        gamma_t_end: 1000.0
        per_case:
          rho0.2_gamma0.001: {gamma_t_end: 100.0}
          rho0.83_gamma0.001: {gamma_t_end: 100.0}
          rho0.83_gamma0.01: {gamma_t_end: 300.0}
      quick:
        replicas: 4
        gamma_sample_dt: 0.01
        gamma_t_end: 30.0
        per_case:
          rho0.2_gamma0.001: {gamma_t_end: 10.0}
          rho0.83_gamma0.001: {gamma_t_end: 10.0}

  # Rigid cooling: Eq. (17) and alpha = 2 (N = 100 and 200; at N = 400 13 of 16
  # replicas collapse before t = 1e5, the first at t = 881).
  cooling_rigid:
    engine: rigid
    observables: [temperature, final_state]
    params: {L: 1.0, e: 0.005, T0: 1.0, thermostat: reflecting, init: random,
             sample_grid: log, samples_per_decade: 200}
    cases:
      N100: {N: 100}
      N200: {N: 200}
    # C is fitted while the gas cools homogeneously (t <= haff_window / C_haff); alpha
    # is the slope of ln T against ln(1 + C t) for C t >= late_window (it tends to 2
    # from below; N = 100, 8 replicas: 1.973, 1.992, 1.998, 2.000 over the decades of
    # C t from [10, 100] to [1e4, 1e5]).
    fit: {haff_window: 1.0, late_window: 1000.0}
    lengths:
      paper: {t_end: 100000.0, sample_dt: 0.001, replicas: 16}
      quick: {t_end: 100000.0, sample_dt: 0.001, replicas: 4}
    # CI: the law alpha = 2 (exact, so no reference error); tests/test_pipeline.py
    expect:
      quick:
        N100: {alpha: 2.0, err: 0.0}
        N200: {alpha: 2.0, err: 0.0}
