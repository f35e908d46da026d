$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  granular1d pipeline configuration: one block per scene. Checked by
  snakemake.utils.validate before any job runs; each run's parameters are checked
  again by granular1d.engine.params (cross-key rules such as sample_dt <= t_end).
type: object
additionalProperties: false
required: [scenes, onset, stability]
properties:
  fidelity:
    type: string
    enum: [paper, quick]
    description: >
      which `lengths` entry of every scene applies (run lengths and replicas only);
      config.yaml sets paper, each profile its own in profiles/*/fidelity.yaml
  seed:
    type: integer
    minimum: 0
    maximum: 18446744073709551615  # 2**64 - 1: the run file stores it as a uint64
    default: 1998
    description: base seed; replicas get SeedSequence(seed, spawn_key=(crc32(scene/case), replica))
  scenes:
    type: object
    minProperties: 1
    additionalProperties: {$ref: "#/$defs/scene"}
  onset:
    type: object
    description: >
      collapse onset of the cooling rigid gas (the N_min the paper quotes), a Paramspace sweep
      (rule onset, in `all`); `space` lists values per parameter and fidelity, the
      sweep is their cartesian product
    additionalProperties: false
    required: [params, space, lengths]
    properties:
      params: {$ref: "#/$defs/run_params"}
      space:
        type: object
        additionalProperties: false
        required: [paper, quick]
        properties:
          paper: {$ref: "#/$defs/space"}
          quick: {$ref: "#/$defs/space"}
      lengths:
        type: object
        additionalProperties: false
        required: [paper, quick]
        properties:
          paper: {$ref: "#/$defs/sweep_lengths"}
          quick: {$ref: "#/$defs/sweep_lengths"}
  stability:
    type: object
    additionalProperties: false
    required: [cases]
    description: stiff and extreme cases run by rule stability (granular1d.paper.stability)
    properties:
      accuracy_tol: {type: number, exclusiveMinimum: 0, description: "energy error per particle and unit time (relative to max(T0, T_wall)) an elastic soft case may have to be stable (default 1e-5)"}
      soft_defaults: {$ref: "#/$defs/run_params_unchecked"}
      rigid_defaults: {$ref: "#/$defs/run_params_unchecked"}
      cases:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          required: [engine, params, expect]
          properties:
            engine: {type: string, enum: [rigid, soft]}
            params: {$ref: "#/$defs/run_params_unchecked"}
            preflight: {type: boolean, default: true, description: "false: skip the checks made before any work"}
            replicas: {type: integer, minimum: 1, maximum: 64, default: 1, description: "independent seeds (accuracy error, collapse fraction)"}
            expect:
              type: string
              enum: [stable, inaccurate, mixed, ConfigError, InstabilityError, CollapseError]
              description: the outcome the case must give
            note: {type: string}

$defs:
  space:
    type: object
    description: parameter name -> list of values (run parameters of the rigid engine)
    minProperties: 1
    additionalProperties: {type: array, minItems: 1, items: {type: number}}
  sweep_lengths:
    type: object
    additionalProperties: false
    required: [t_end, replicas]
    properties:
      t_end: {type: number, exclusiveMinimum: 0, description: simulated time per replica}
      replicas: {type: integer, minimum: 1, maximum: 1000, description: "independent replicas per point (run in the point's job)"}
  scene:
    type: object
    additionalProperties: false
    required: [engine, params, cases, lengths]
    properties:
      engine: {type: string, enum: [rigid, soft], description: simulation engine}
      observables:
        type: array
        description: recorders the run keeps (only these are computed); temperature among them
        minItems: 1
        uniqueItems: true
        items:
          type: string
          # granular1d.engine.observe.OBSERVABLES, in its order (tests/test_registry.py)
          enum: [temperature, com, energy, particle_ke, speed_hist, wall_v_hist,
                 boundary_energy, profiles, dissipation, final_state, wall_energy, wall_speeds]
        default: [temperature]
      one_job_per_case:
        oneOf:
          - {type: boolean}
          - {type: array, items: {type: string}, uniqueItems: true}
        default: false
        description: >
          run all replicas of a case in one job (rule simulate_{scene}) instead of one job
          per replica: true for every case of the scene, a list of case names for those
          cases only (the names are checked against the scene's cases at parse time); for
          short runs, where a job's start-up (interpreter, imports, numba's first call:
          ~1.3 s) is a large share of the job
      params: {$ref: "#/$defs/run_params"}
      cases:
        type: object
        minProperties: 1
        additionalProperties: {$ref: "#/$defs/run_params"}
        description: case name -> parameters added to the scene's params
      lengths:
        type: object
        additionalProperties: false
        required: [paper, quick]
        properties:
          paper: {$ref: "#/$defs/lengths"}
          quick: {$ref: "#/$defs/lengths"}
      fit:
        description: >
          fit settings of the scene's aggregation step, one block for all fidelities or
          one per fidelity; windows are checked for order at parse time (common.smk)
        allOf:
          - {$ref: "#/$defs/fit_settings"}
          - properties:
              quick: {$ref: "#/$defs/fit_settings"}
              paper: {$ref: "#/$defs/fit_settings"}
      expect:
        type: object
        description: >
          CI reference values of fitted exponents per fidelity and case
          ({alpha, err}); tests/test_pipeline.py fails when a value drifts out

  fit_settings:
    type: object
    additionalProperties: false
    properties:
      quick: {type: object}
      paper: {type: object}
      window_gamma_t:
        type: array
        items: {type: number, minimum: 0}
        minItems: 2
        maxItems: 2
        description: "fixed power-law window [start, end] in gamma t, start < end"
      fallback: {type: string, enum: [last_decade], description: "when no flat local slope exists"}
      window_grid_gamma_t:
        type: array
        description: "common fit windows [start, end] in gamma t of every case (table2_windows)"
        items: {type: array, items: {type: number, minimum: 0}, minItems: 2, maxItems: 2}
      haff_window: {type: number, exclusiveMinimum: 0, description: "rigid: Haff fit up to t = haff_window / C_haff"}
      late_window: {type: number, exclusiveMinimum: 0, description: "rigid: late exponent from C t >= late_window"}
      free_window: {type: number, exclusiveMinimum: 0, description: "rigid: T0 / (1 + t / tau)^alpha with tau free, fitted from C_haff t >= free_window to the end"}
      rel_tol: {type: number, exclusiveMinimum: 0, description: "automatic window: relative flatness of the local slope"}
      min_decades: {type: number, exclusiveMinimum: 0, description: "automatic window: shortest span in decades"}
      min_slope: {type: number, minimum: 0, description: "automatic window: smallest local slope counted as decay"}
      n_sigma: {type: number, minimum: 0, description: "automatic window: noise allowance of each local slope"}
      points_per_decade: {type: integer, minimum: 1, description: "local slope grid"}
      window_decades: {type: number, exclusiveMinimum: 0, description: "local slope smoothing in decades"}
      min_replicas: {type: integer, minimum: 1, description: "fewer replicas also get a block bootstrap error"}
      n_boot: {type: integer, minimum: 1, description: "block bootstrap resamples"}
      z_max: {type: number, exclusiveMinimum: 0, description: "steady-state rule: halves of the window agree within z_max errors (granular1d.paper.steady)"}
      min_segments: {type: integer, minimum: 1, description: "steady-state rule: segments the steady window needs at least"}
      late_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, description: "Fig. 5 claims: the late state is the last late_fraction of the run (whole segments)"}
      fig6_x_range:
        type: array
        items: {type: number, minimum: 0, maximum: 1}
        minItems: 2
        maxItems: 2
        description: "Fig. 6: fit range [start, end] in X/L of the exponential profile"

  lengths:
    type: object
    description: run lengths, sampling and replica counts; never physics
    additionalProperties: false
    properties:
      replicas: {type: integer, minimum: 1, maximum: 1000, description: "independent replicas (default 1); at most 1000: each is a run file, and Snakemake's DAG grows with them"}
      N: {type: integer, minimum: 2, description: "particles, where a fidelity runs a smaller system (say so in the scene's comment)"}
      t_end: {type: number, exclusiveMinimum: 0, description: simulated time (rigid)}
      t_eq: {type: number, minimum: 0, description: start of the time averages (rigid)}
      sample_dt: {type: number, exclusiveMinimum: 0, description: time between samples (rigid)}
      n_steps: {type: integer, minimum: 1, description: time steps (soft)}
      eq_steps: {type: integer, minimum: 0, description: steps before the averages (soft)}
      sample_every: {type: integer, minimum: 1, description: steps between samples (soft)}
      gamma_t_end: {type: number, exclusiveMinimum: 0, description: "run length in gamma t (t_end = gamma_t_end / gamma)"}
      gamma_sample_dt: {type: number, exclusiveMinimum: 0, description: "sampling interval in gamma t"}
      segments: {type: integer, minimum: 1, description: "checkpointed segments of each run (soft; a killed run resumes; default 1)"}
      per_case:
        type: object
        description: case name -> lengths overriding the scene's for that case
        additionalProperties: {$ref: "#/$defs/lengths"}

  run_params_unchecked:
    type: object
    description: >
      run parameters of a stability case: the engine's own checks (and the preflight)
      judge them, since some cases are out of range on purpose (null removes a default)
    additionalProperties: {type: [number, string, "null"]}

  run_params:
    type: object
    additionalProperties: false
    properties:
      N: {type: integer, minimum: 2, description: "number of particles (upper bound: granular1d.engine.cost, memory and work)"}
      L: {type: number, exclusiveMinimum: 0, description: box length (rigid)}
      rho: {type: number, exclusiveMinimum: 0, maximum: 1, description: "density N/L (soft; the lattice start overlaps above 1)"}
      e: {type: number, minimum: 0, maximum: 0.5, description: "friction parameter (1-r)/2, [0, 0.5]"}
      gamma: {type: number, minimum: 0, description: dissipation coefficient (soft)}
      dis_exponent: {type: number, minimum: 0, description: "exponent of D in F_dis (docs/model.md: 1/2)"}
      h: {type: number, exclusiveMinimum: 0, description: "time step (soft; adaptive: at T0)"}
      h_mode: {type: string, enum: [fixed, adaptive], description: "soft: fixed h, or h = min(h_max, h sqrt(T0/T))"}
      h_max: {type: number, exclusiveMinimum: 0, maximum: 0.1, description: cap of the adaptive step}
      wall_reflection: {type: string, enum: [located, plain], description: soft hard-wall scheme}
      T0: {type: number, exclusiveMinimum: 0, description: initial temperature}
      T_wall: {type: number, exclusiveMinimum: 0, description: thermostat temperature}
      thermostat:
        type: string
        # granular1d.engine.walls.THERMOSTATS, in its order (tests/test_registry.py)
        enum: [reflecting, gaussian, stochastic, constant, frequency, wall_particle_nh]
        description: left boundary (the right wall always reflects)
      period: {type: number, exclusiveMinimum: 0, description: frequency thermostat period (rigid, time)}
      period_steps: {type: integer, minimum: 1, description: frequency thermostat period (soft, steps)}
      nh_tau: {type: number, exclusiveMinimum: 0, description: Nose-Hoover time constant}
      tether_k: {type: number, exclusiveMinimum: 0, description: wall-particle tether spring}
      tc: {type: number, minimum: 0, description: TC-model time (rigid)}
      collapse_tol: {type: number, exclusiveMinimum: 0, maximum: 1.0e-3, description: "collapse detector: relative approach speed (rigid)"}
      collapse: {type: string, enum: [error, tc], description: on inelastic collapse}
      init: {type: string, enum: [random, lattice, lattice_one_moving], description: initial positions}
      hist_bins: {type: integer, minimum: 1, description: histogram bins}
      hist_vmax: {type: number, exclusiveMinimum: 0, description: histogram range}
      wall_record_max: {type: integer, minimum: 0, description: wall-emitted speeds kept}
      sample_grid: {type: string, enum: [linear, log], description: "rigid: sample times linear in t, or log-spaced from sample_dt"}
      samples_per_decade: {type: integer, minimum: 1, description: "rigid, sample_grid log: samples per decade"}
