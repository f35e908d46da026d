# granular1d: one block per scene. A scene is a set of cases (thermostats, parameters)
# run as independent replicas; `params` are the physics shared by its cases, each case
# adds its own. `lengths` holds run lengths and replica counts per fidelity: a profile
# picks the fidelity and changes nothing else. Plain `snakemake` runs the paper fidelity set
# here; each profile sets its own in a config file (profiles/*/fidelity.yaml), not with
# `config:`, because a --config on the command line replaces a profile's `config:` whole,
# while it only adds to its config files: `--profile profiles/quick --config seed=7` stays quick.
# Rigid units: L = 1, velocities in sqrt(T_wall), time in L sqrt(m / kB T_wall) (docs/model.md).

fidelity: paper
seed: 1998

scenes:
  fig1:
    engine: rigid
    observables: [temperature, final_state]  # final speeds: panel (b)'s unit-speed fraction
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
    # Runs of about a second: one job per case, not per replica (one start-up for all of
    # them; docs/validation.md, "The pipeline's cost"). true: every case; a list: those
    # cases, the others one job per replica.
    one_job_per_case: true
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
    one_job_per_case: true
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
    one_job_per_case: true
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
    # The short case in one job; the others one job per replica, spread over cores and
    # cluster nodes (run costs: docs/validation.md).
    one_job_per_case: [rho0.83_gamma0.1]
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
    # CI: quick-profile alphas recorded with fixed seeds (N = 500, rho0.83_gamma0.001 N = 250;
    # 4 replicas, window gamma t [3, 10]; err = replica standard error); tests/test_pipeline.py
    expect:
      quick:
        rho0.2_gamma0.001: {alpha: 0.13186, err: 0.00053}
        rho0.2_gamma0.01: {alpha: 0.12935, err: 0.00064}
        rho0.2_gamma0.1: {alpha: 0.13120, err: 0.00130}
        rho0.83_gamma0.001: {alpha: 1.01007, err: 0.00588}
        rho0.83_gamma0.01: {alpha: 1.03550, err: 0.00148}
        rho0.83_gamma0.1: {alpha: 1.02786, err: 0.00090}
    lengths:
      paper:
        replicas: 8
        gamma_sample_dt: 0.01
        gamma_t_end: 1000.0
        per_case:
          rho0.2_gamma0.001: {gamma_t_end: 100.0}
          # its local slope still rises at gamma t = 1000: followed to 4000, past its peak
          # (docs/validation.md, Table II), in segments
          rho0.2_gamma0.1: {gamma_t_end: 4000.0, segments: 4}
          rho0.83_gamma0.001: {gamma_t_end: 100.0}
          rho0.83_gamma0.01: {gamma_t_end: 300.0}
      quick:  # N = 500 (paper: 1000): the quick profile's largest cost, halved
        N: 500
        replicas: 4
        gamma_sample_dt: 0.01
        gamma_t_end: 30.0
        per_case:
          rho0.2_gamma0.001: {gamma_t_end: 10.0}
          # the quick profile's largest cost: N = 250 keeps its wall time under 3 min
          rho0.83_gamma0.001: {N: 250, gamma_t_end: 10.0}

  # Table II, rho = 0.83: the local slope's peak (below the paper's strong alpha,
  # docs/validation.md) against the system size and the step bound (rule table2_peak),
  # beside cooling_soft's rho0.83_gamma0.1 (N = 1000, h_max = 0.01). At gamma = 0.1, the
  # cheapest: the curves of every gamma collapse onto f(gamma t) and peak alike.
  cooling_peak:
    engine: soft
    observables: [temperature]
    one_job_per_case: true
    params: {N: 1000, rho: 0.83, gamma: 0.1, T0: 1.0, h: 0.002, h_mode: adaptive, h_max: 0.01,
             thermostat: reflecting}
    cases:
      N100: {N: 100}
      h_max0.005: {h_max: 0.005}
    lengths:
      paper: {replicas: 8, gamma_sample_dt: 0.01, gamma_t_end: 100.0}
      quick: {replicas: 2, gamma_sample_dt: 0.01, gamma_t_end: 10.0}

  # The referee's checks of the same peak, not in the default target (`snakemake referee`):
  # N = 4000, a fixed step h = 0.001, and the dissipation exponent 3/2 (to gamma t = 1000:
  # the weaker dissipation moves the curve).
  cooling_referee:
    engine: soft
    observables: [temperature]
    params: {N: 1000, rho: 0.83, gamma: 0.1, T0: 1.0, h: 0.002, h_mode: adaptive, h_max: 0.01,
             thermostat: reflecting}
    cases:
      N4000: {N: 4000}
      h_fixed0.001: {h_mode: fixed, h: 0.001}
      p1.5: {dis_exponent: 1.5}
    lengths:
      paper:
        replicas: 4
        gamma_sample_dt: 0.01
        gamma_t_end: 100.0
        per_case:
          p1.5: {gamma_t_end: 1000.0}
      quick: {N: 200, replicas: 2, gamma_sample_dt: 0.01, gamma_t_end: 10.0}

  # Rigid cooling: Eq. (17) and alpha = 2 (N = 100 and 200: N = 400 collapses, see
  # docs/validation.md).
  cooling_rigid:
    engine: rigid
    observables: [temperature, final_state]
    one_job_per_case: true
    params: {L: 1.0, e: 0.005, T0: 1.0, thermostat: reflecting, init: random,
             sample_grid: log, samples_per_decade: 200}
    cases:
      N100: {N: 100}
      N200: {N: 200}
    # C is fitted while the gas cools homogeneously (t <= haff_window / C_haff); alpha
    # is the slope of ln T against ln(1 + C t) for C t >= late_window (it tends to 2
    # from below, docs/validation.md); alpha_free that of T0 / (1 + t / tau)^alpha with
    # tau free over C_haff t >= free_window, the exponent the report judges.
    fit: {haff_window: 1.0, late_window: 1000.0, free_window: 1.0}
    lengths:
      paper: {t_end: 100000.0, sample_dt: 0.001, replicas: 16}
      quick: {t_end: 100000.0, sample_dt: 0.001, replicas: 4}
    # CI: the law alpha = 2 (exact, so no reference error); tests/test_pipeline.py
    expect:
      quick:
        N100: {alpha: 2.0, err: 0.0}
        N200: {alpha: 2.0, err: 0.0}

  # Figs. 5 and 6 and the energy loading: soft, inelastic, rho = 0.2, from a T0 = 1 start,
  # wall particle + NH against the stochastic wall (docs/steady_state.md). Runs go in
  # checkpointed segments (granular1d.engine.segments: a killed job resumes); the steady window is
  # found afterwards by the rule of granular1d.paper.steady on the replica-mean T(t) and only its
  # segments are averaged; errors are replica errors (Student t, workflow/scripts/fig5.py).
  # Quick: N = 100 (L = 500), t = 2000, 20 segments of 100 time units, 2 replicas; most
  # panels do not reach the steady state then, and the table and figure say so. Paper:
  # N = 1000 (L = 5000), segments of 1000 time units, 4 replicas. The NH wall at
  # gamma = 0.01 needs t = 1e5 to reach its steady state: one replica (blocking error,
  # flagged). At gamma = 0.1 both walls are followed to t = 1e5.
  fig5:
    engine: soft
    observables: [temperature, energy, profiles, boundary_energy, dissipation]
    params: {N: 1000, rho: 0.2, h: 0.002, T0: 1.0, T_wall: 1.0, hist_bins: 50}
    cases:
      nh_gamma0.001: {thermostat: wall_particle_nh, gamma: 0.001, nh_tau: 0.15, tether_k: 100.0}
      nh_gamma0.01: {thermostat: wall_particle_nh, gamma: 0.01, nh_tau: 0.15, tether_k: 100.0}
      nh_gamma0.1: {thermostat: wall_particle_nh, gamma: 0.1, nh_tau: 0.15, tether_k: 100.0}
      stochastic_gamma0.001: {thermostat: stochastic, gamma: 0.001}
      stochastic_gamma0.01: {thermostat: stochastic, gamma: 0.01}
      stochastic_gamma0.1: {thermostat: stochastic, gamma: 0.1}
    # steady-state rule (granular1d.paper.steady.steady_window), the Fig. 6 fit range in X/L and
    # the rules of the panel claims (workflow/scripts/fig5.py, granular1d.paper.clump.soft_claims)
    fit: {z_max: 3.0, min_segments: 4, fig6_x_range: [0.0, 0.5], late_fraction: 0.2}
    lengths:
      paper:
        sample_every: 500
        replicas: 4
        n_steps: 15000000
        segments: 30
        per_case:
          nh_gamma0.01: {n_steps: 50000000, segments: 100, replicas: 1}
          nh_gamma0.1: {n_steps: 50000000, segments: 100}
          stochastic_gamma0.01: {n_steps: 30000000, segments: 60}
          stochastic_gamma0.1: {n_steps: 50000000, segments: 100}
      quick:
        N: 100
        n_steps: 1000000
        sample_every: 100
        segments: 20
        replicas: 2
        per_case:
          nh_gamma0.01: {replicas: 1}

  # Fig. 5 (e) with the dissipation exponent 3/2 (F_dis = -gamma D^(3/2) dD/dt) beside the
  # adopted 1/2 (docs/model.md, reading 1): the evidence for the reading, in
  # tables/fig5_exponent.csv. Only what that table uses is recorded.
  fig5_exponent:
    engine: soft
    observables: [temperature, profiles]
    params: {N: 1000, rho: 0.2, h: 0.002, T0: 1.0, T_wall: 1.0, hist_bins: 50,
             thermostat: stochastic, gamma: 0.01}
    cases:
      stochastic_gamma0.01_p1.5: {dis_exponent: 1.5}
    lengths:
      paper: {n_steps: 10000000, sample_every: 500, segments: 20, replicas: 4}
      quick: {N: 100, n_steps: 500000, sample_every: 100, segments: 10, replicas: 2}

  # Fig. 4: rigid, inelastic, N = 100, box [-0.5, 0.5], t up to 5x10^4: <x>(t), the
  # density profile and T, averaged over t >= t_eq = t_end / 2 (a drift test on the
  # window's two halves checks it is stationary; workflow/scripts/fig4.py). Collapse
  # detector on (collapse: error): N = 100 is below the collapse onset of e = 0.005
  # (docs/validation.md), and no replica collapses (a collapse would fail its job). The
  # variant (text): as (c), evenly spaced start with only the left-most particle moving.
  # c and the variant are sampled finely (the <x> oscillation has a period of a few time
  # units), a and b coarsely (smaller files). 8 paper replicas: the slowly frozen <x> of (a)
  # differs between replicas.
  fig4:
    engine: rigid
    observables: [temperature, com, profiles]
    params: {N: 100, L: 1.0, T0: 1.0, T_wall: 1.0, init: random, hist_bins: 100}
    # The short cases in one job each; b and c one job per replica (run costs:
    # docs/validation.md).
    # The variant at e = 0.005 (the e of panels a and b) and at e = 1e-5: its slow state
    # evolves with e t (docs/validation.md, Fig. 4 variant), so e = 1e-5 over t = 5e4
    # shows what e = 1e-7 reaches only at t ~ 5e6.
    one_job_per_case: [a_reflecting, variant, variant_e0.005, variant_e1e-5]
    cases:
      a_reflecting: {e: 0.005, thermostat: reflecting}
      b_stochastic: {e: 0.005, thermostat: stochastic}
      c_stochastic: {e: 1.0e-7, thermostat: stochastic}
      variant: {e: 1.0e-7, thermostat: stochastic, init: lattice_one_moving}
      variant_e0.005: {e: 0.005, thermostat: stochastic, init: lattice_one_moving}
      variant_e1e-5: {e: 1.0e-5, thermostat: stochastic, init: lattice_one_moving}
    lengths:
      paper:
        t_end: 50000.0
        t_eq: 25000.0
        sample_dt: 0.1
        replicas: 8
        per_case:
          a_reflecting: {sample_dt: 1.0}
          b_stochastic: {sample_dt: 1.0}
          variant_e0.005: {sample_dt: 1.0}
      quick: {t_end: 1000.0, t_eq: 500.0, sample_dt: 0.1, replicas: 2}

  # The soft engine's time-step error (rule error_vs_cost): energy drift with elastic
  # particles between reflecting walls, and the mean T under the stochastic wall, against
  # h (N = 100, rho = 0.83, Table I's system). Averages of T from t_eq on. Three steps
  # keep the quick profile short.
  timestep_soft:
    engine: soft
    observables: [temperature, energy]
    one_job_per_case: true
    params: {N: 100, rho: 0.83, gamma: 0.0, T0: 1.0, T_wall: 1.0}
    cases:
      reflecting_h0.002: {thermostat: reflecting, h: 0.002}
      reflecting_h0.004: {thermostat: reflecting, h: 0.004}
      reflecting_h0.008: {thermostat: reflecting, h: 0.008}
      stochastic_h0.002: {thermostat: stochastic, h: 0.002}
      stochastic_h0.004: {thermostat: stochastic, h: 0.004}
      stochastic_h0.008: {thermostat: stochastic, h: 0.008}
    lengths:
      paper: {t_end: 4000.0, t_eq: 200.0, sample_dt: 0.8, replicas: 4}
      quick: {t_end: 200.0, t_eq: 40.0, sample_dt: 0.8, replicas: 1}

  # Time-step check of the cooling exponent (rule error_vs_cost): cooling_soft's strong
  # cases again at h_max = 0.005 (cooling_soft: 0.01), compared over the common span; the
  # rule refuses runs that differ from cooling_soft's in anything but h_max and length.
  timestep_cooling:
    engine: soft
    observables: [temperature]
    one_job_per_case: true
    params: {N: 1000, T0: 1.0, h: 0.002, h_mode: adaptive, h_max: 0.005, thermostat: reflecting,
             gamma: 0.1}
    cases:
      rho0.2_gamma0.1: {rho: 0.2}
      rho0.83_gamma0.1: {rho: 0.83}
    lengths:
      paper: {replicas: 8, gamma_sample_dt: 0.01, gamma_t_end: 1000.0}
      quick: {N: 500, replicas: 4, gamma_sample_dt: 0.01, gamma_t_end: 30.0}

  # Time-step check of Fig. 5 (e) (rule error_vs_cost): its system (stochastic wall,
  # gamma = 0.01, rho = 0.2, N as fig5's) at h = 0.002 and 0.001 from the same start,
  # mean T over [t_eq, t_end].
  timestep_fig5:
    engine: soft
    observables: [temperature]
    one_job_per_case: true
    params: {N: 1000, rho: 0.2, gamma: 0.01, T0: 1.0, T_wall: 1.0, thermostat: stochastic}
    cases:
      h0.002: {h: 0.002}
      h0.001: {h: 0.001}
    lengths:
      paper: {t_end: 10000.0, t_eq: 5000.0, sample_dt: 1.0, replicas: 4}
      quick: {N: 100, t_end: 1000.0, t_eq: 500.0, sample_dt: 1.0, replicas: 2}

# Onset of inelastic collapse of the freely cooling rigid gas at e = 0.005 as N grows (the
# paper's quoted N_min, McNamara & Young's ln(2/e) / (2e)), swept with
# snakemake.utils.Paramspace over the cartesian product of `space` (rule onset, in `all`).
# collapse_tol is the detector's tolerance: add 1.0e-13 to the list to repeat the check
# that the onset does not depend on it (docs/validation.md). The fraction collapsed grows
# with t at fixed N, so every estimate is "before t" (onset_nmin.csv: each decade up to
# t_end).
onset:
  params: {e: 0.005, L: 1.0, T0: 1.0, thermostat: reflecting, init: random}
  space:
    paper:
      N: [100, 250, 300, 325, 350, 400, 500, 600, 1000]
      collapse_tol: [1.0e-9]
    quick:
      N: [100, 1000]
      collapse_tol: [1.0e-9]
  lengths:
    paper: {t_end: 100000000.0, replicas: 32}
    quick: {t_end: 10000.0, replicas: 3}

# Numerical stability on stiff and extreme cases (rule stability -> tables/stability.csv).
# Each case is run for real (granular1d.paper.stability): `expect` is the outcome it must give,
# "stable", "inaccurate" (runs, but misses the accuracy bound), "mixed" (seeds differ) or
# the exact error (ConfigError before any work, InstabilityError or CollapseError during
# the run); `preflight: false` skips the checks made before any work, to show the engine's
# own run-time detection. An elastic soft case is "stable" only if its energy error per
# particle and unit time, relative to max(T0, T_wall), stays below `accuracy_tol` with
# |mean| + 2 replica errors (thermostats: the energy balance, so sample_every 1 and the
# boundary energy); `replicas` seeds per case (default 1). A null removes a default.
# Same cases for every fidelity.
stability:
  accuracy_tol: 1.0e-5
  soft_defaults: {N: 100, rho: 0.83, gamma: 0.0, T0: 1.0, thermostat: reflecting,
                  n_steps: 20000, sample_every: 100}
  rigid_defaults: {N: 100, L: 1.0, e: 0.0, T0: 1.0, thermostat: reflecting, t_end: 100.0,
                   sample_dt: 1.0}
  cases:
    soft_gamma_1e-3: {engine: soft, params: {gamma: 0.001}, expect: stable}
    soft_gamma_1e-1: {engine: soft, params: {gamma: 0.1}, expect: stable}
    soft_gamma_1e1: {engine: soft, params: {gamma: 10.0}, expect: stable}
    soft_gamma_1e3: {engine: soft, params: {gamma: 1000.0}, expect: stable}
    soft_gamma_1e5: {engine: soft, params: {gamma: 100000.0}, expect: ConfigError}
    soft_gamma_1e5_no_preflight: {engine: soft, params: {gamma: 100000.0}, preflight: false,
                                  expect: InstabilityError}
    soft_h_0.001: {engine: soft, params: {h: 0.001, n_steps: 40000, sample_every: 200},
                   replicas: 4, expect: stable}
    soft_h_0.002: {engine: soft, params: {h: 0.002}, replicas: 4, expect: stable}
    soft_h_0.005: {engine: soft, params: {h: 0.005, n_steps: 8000, sample_every: 40},
                   replicas: 4, expect: inaccurate}
    soft_h_0.01: {engine: soft, params: {h: 0.01, n_steps: 4000, sample_every: 20},
                  replicas: 4, expect: inaccurate}
    soft_h_0.012: {engine: soft, params: {h: 0.012, n_steps: 3334, sample_every: 20},
                   replicas: 4, expect: inaccurate}
    soft_h_0.02: {engine: soft, params: {h: 0.02, n_steps: 2000, sample_every: 10}, expect: ConfigError}
    soft_h_0.02_no_preflight: {engine: soft, params: {h: 0.02, n_steps: 20000, sample_every: 10},
                               preflight: false, expect: InstabilityError}
    # every thermostat at T_wall = 1 (elastic, h = 0.002): judged by the energy balance
    soft_stochastic: {engine: soft, params: {thermostat: stochastic, sample_every: 1},
                      replicas: 4, expect: stable}
    soft_gaussian: {engine: soft, params: {thermostat: gaussian, sample_every: 1},
                    replicas: 4, expect: stable}
    soft_constant: {engine: soft, params: {thermostat: constant, sample_every: 1},
                    replicas: 4, expect: stable}
    soft_wall_particle_nh: {engine: soft, params: {thermostat: wall_particle_nh, sample_every: 1},
                            replicas: 4, expect: stable}
    soft_frequency_a: {engine: soft, params: {thermostat: frequency, period_steps: 100,
                       sample_every: 1}, replicas: 4, expect: inaccurate,
                       note: "the replacement is booked with v(t + h/2), an O(h) error per draw
                              (docs/validation.md): the balance cannot show the accuracy"}
    soft_frequency_b: {engine: soft, params: {thermostat: frequency, period_steps: 1,
                       sample_every: 1}, replicas: 4, expect: inaccurate,
                       note: "as soft_frequency_a, a draw at every step"}
    soft_T_10: {engine: soft, params: {T0: 10.0, T_wall: 10.0, thermostat: stochastic,
                sample_every: 1}, replicas: 4, expect: inaccurate}
    soft_T_100: {engine: soft, params: {T0: 100.0, T_wall: 100.0, thermostat: stochastic},
                 expect: ConfigError}
    soft_T_100_no_preflight: {engine: soft, params: {T0: 100.0, T_wall: 100.0,
                              thermostat: stochastic}, preflight: false, expect: InstabilityError}
    soft_T_100_h_0.00097: {engine: soft, params: {T0: 100.0, T_wall: 100.0, thermostat: stochastic,
                           h: 0.00097, sample_every: 1}, replicas: 4, expect: inaccurate}
    soft_T_wall_1000_h_0.00025: {engine: soft, params: {T_wall: 1000.0, thermostat: stochastic,
                                 h: 0.00025, sample_every: 1}, replicas: 4, expect: inaccurate}
    # high T with strong damping: stable up to the damping bound, refused beyond it
    soft_T_100_gamma_1e3: {engine: soft, params: {T0: 100.0, T_wall: 100.0, thermostat: stochastic,
                           h: 0.00097, gamma: 1000.0}, expect: stable}
    soft_T_100_gamma_1e4: {engine: soft, params: {T0: 100.0, T_wall: 100.0, thermostat: stochastic,
                           h: 0.00097, gamma: 10000.0}, expect: ConfigError}
    # the adaptive step of the cooling runs down to T ~ 1e-6, and the elastic error at its
    # cap h_max = 0.01 at that temperature
    soft_adaptive_cooling_T_1e-6: {engine: soft, params: {gamma: 10.0, h_mode: adaptive,
                                   n_steps: null, sample_every: null, t_end: 1500.0,
                                   sample_dt: 15.0}, expect: stable}
    soft_T0_1e-6_h_0.01: {engine: soft, params: {T0: 1.0e-6, h: 0.01}, replicas: 4, expect: stable}
    soft_rho_0.01: {engine: soft, params: {rho: 0.01}, replicas: 4, expect: stable}
    soft_rho_0.2: {engine: soft, params: {rho: 0.2}, replicas: 4, expect: stable}
    soft_rho_0.9: {engine: soft, params: {rho: 0.9}, replicas: 4, expect: stable}
    soft_rho_1.0: {engine: soft, params: {rho: 1.0}, replicas: 4, expect: inaccurate}
    soft_rho_1.2: {engine: soft, params: {rho: 1.2}, expect: ConfigError}
    soft_rho_1.2_no_preflight: {engine: soft, params: {rho: 1.2}, preflight: false,
                                expect: InstabilityError}
    rigid_e_1e-7: {engine: rigid, params: {e: 1.0e-7}, expect: stable}
    rigid_e_1e-7_stochastic: {engine: rigid, params: {e: 1.0e-7, thermostat: stochastic}, expect: stable}
    rigid_e_0.005_N_100: {engine: rigid, params: {e: 0.005, t_end: 1000.0, sample_dt: 10.0},
                          expect: stable}
    # collapse onset of the cooling gas at N = 100 (t = 1e4, 8 seeds each)
    rigid_N_100_e_0.01: {engine: rigid, params: {e: 0.01, t_end: 10000.0, sample_dt: 100.0},
                         replicas: 8, expect: stable}
    rigid_N_100_e_0.015: {engine: rigid, params: {e: 0.015, t_end: 10000.0, sample_dt: 100.0},
                          replicas: 8, expect: stable}
    rigid_N_100_e_0.02: {engine: rigid, params: {e: 0.02, t_end: 10000.0, sample_dt: 100.0},
                         replicas: 8, expect: mixed}
    rigid_N_100_e_0.03: {engine: rigid, params: {e: 0.03, t_end: 10000.0, sample_dt: 100.0},
                         replicas: 8, expect: CollapseError}
    rigid_N_100_e_0.05: {engine: rigid, params: {e: 0.05, t_end: 10000.0, sample_dt: 100.0},
                         replicas: 8, expect: CollapseError}
    rigid_N_100_e_0.1: {engine: rigid, params: {e: 0.1, t_end: 10000.0, sample_dt: 100.0},
                        replicas: 8, expect: CollapseError}
    rigid_e_0.005_N_1000: {engine: rigid, params: {e: 0.005, N: 1000, t_end: 1000.0,
                           sample_dt: 10.0}, expect: CollapseError}
    rigid_e_0.005_N_1000_tc: {engine: rigid, params: {e: 0.005, N: 1000, t_end: 10.0,
                              collapse: tc, tc: 1.0e-5}, expect: stable}
    rigid_e_0.5: {engine: rigid, params: {e: 0.5}, expect: CollapseError}
    rigid_e_0.5_tc: {engine: rigid, params: {e: 0.5, collapse: tc, tc: 1.0e-4,
                     thermostat: stochastic}, expect: stable}
    rigid_T_wall_1000: {engine: rigid, params: {T0: 1000.0, T_wall: 1000.0, thermostat: stochastic,
                        t_end: 10.0}, expect: stable}
    rigid_N_1e9: {engine: rigid, params: {N: 1000000000}, expect: ConfigError}
