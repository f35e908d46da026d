"""Run parameters of the engines: defaults, allowed ranges, one clear error per bad key.

The pipeline's JSON schema (workflow/schemas/config.schema.yaml) checks the config's
structure; this module checks every run's parameters the same way for the pipeline,
the CLI and direct calls, before any work starts.
"""

import math

from .errors import ConfigError
from .walls import RIGID_THERMOSTATS, SOFT_THERMOSTATS

INF = math.inf

# name: (default, lower, upper, lower_open, description); None default = required.
RIGID = {
    "N": (100, 2, INF, False, "number of particles"),
    "L": (1.0, 0.0, INF, True, "box length; the box is [-L/2, L/2]"),
    "e": (0.0, 0.0, 0.5, False, "friction parameter e = (1 - r)/2; 0 elastic, 1/2 inelastic"),
    "T0": (1.0, 0.0, INF, True, "initial Maxwell-Boltzmann temperature"),
    "T_wall": (1.0, 0.0, INF, True, "thermostat temperature"),
    "period": (0.0243, 0.0, INF, True, "frequency thermostat: time between velocity draws"),
    "t_end": (None, 0.0, INF, True, "simulated time"),
    "t_eq": (0.0, 0.0, INF, False, "start of the time averages"),
    "sample_dt": (None, 0.0, INF, True, "time between samples"),
    "tc": (0.0, 0.0, INF, False, "TC model: collisions within tc of a previous one are elastic"),
    "collapse_tol": (1e-9, 0.0, 1e-3, True, "collapse detector: approach speed below this "
                     "fraction of the pair's speeds"),
    "hist_bins": (100, 1, INF, False, "bins of the velocity histogram and the profiles"),
    "hist_vmax": (4.0, 0.0, INF, True, "histogram range [-vmax, vmax] (units of sqrt(T_wall))"),
    "wall_record_max": (100000, 0, INF, False, "most wall-emitted speeds recorded"),
    "samples_per_decade": (100, 1, INF, False, "sample_grid log: samples per decade of t"),
}
RIGID_CHOICES = {
    "thermostat": ("stochastic", RIGID_THERMOSTATS),
    "collapse": ("error", ("error", "tc")),
    "init": ("random", ("random", "lattice", "lattice_one_moving")),
    "sample_grid": ("linear", ("linear", "log")),
}
RIGID_OBSERVABLES = (
    "temperature", "com", "particle_ke", "speed_hist", "wall_energy", "final_state",
    "wall_speeds", "profiles",
)
SOFT = {
    "N": (None, 2, 10_000_000, False, "number of particles"),
    "rho": (None, 0.0, INF, True, "density N / L; the box is [0, L]"),
    "gamma": (None, 0.0, INF, False, "dissipation coefficient"),
    "dis_exponent": (0.5, 0.0, 4.0, False, "exponent p of F_dis = -gamma D^p dD/dt (SPEC: 1/2)"),
    "h": (0.002, 0.0, 0.1, True, "leap-frog time step"),
    "T0": (None, 0.0, INF, True, "initial Maxwell-Boltzmann temperature"),
    "T_wall": (1.0, 0.0, INF, True, "thermostat temperature"),
    "period_steps": (100, 1, INF, False, "frequency thermostat: steps between velocity draws"),
    "nh_tau": (0.15, 0.0, INF, True, "Nose-Hoover time constant of the wall particle"),
    "tether_k": (100.0, 0.0, INF, True, "spring constant tethering the wall particle"),
    "n_steps": (None, 1, INF, False, "time steps"),
    "sample_every": (100, 1, INF, False, "steps between samples"),
    "eq_steps": (0, 0, INF, False, "steps before the time averages start"),
    "hist_bins": (50, 1, 100_000, False, "bins of histograms and profiles"),
    "hist_vmax": (5.0, 0.0, INF, True, "histogram range [-vmax, vmax]"),
    # run length / sampling in time units (0 = unset; see soft.simulate "Run length")
    "t_end": (0.0, 0.0, INF, False, "simulated time instead of n_steps (h_mode adaptive: "
              "required, n_steps then an optional step budget); fixed h: a multiple of h"),
    "sample_dt": (0.0, 0.0, INF, False, "time between samples instead of sample_every "
                  "(h_mode adaptive: required); fixed h: a multiple of h"),
    "t_eq": (0.0, 0.0, INF, False, "time before the averages start instead of eq_steps"),
    "h_max": (0.01, 0.0, 0.1, True, "h_mode adaptive: cap of the step, >= h (0.01: validated "
              "at rho = 0.83, see soft.py)"),
}
SOFT_CHOICES = {
    "thermostat": (None, SOFT_THERMOSTATS),
    "wall_reflection": ("located", ("located", "plain")),
    # adaptive: h = min(h_max, h sqrt(T0 / T)) re-chosen at every sample time (soft.py)
    "h_mode": ("fixed", ("fixed", "adaptive")),
}
SOFT_OBSERVABLES = (
    "temperature", "com", "energy", "particle_ke", "speed_hist", "wall_v_hist",
    "boundary_energy", "profiles", "final_state", "dissipation",
)
INTEGER_KEYS = {"N", "hist_bins", "wall_record_max", "samples_per_decade", "period_steps",
                "n_steps", "sample_every", "eq_steps"}


def _range_text(lo, hi, lo_open):
    left = "(" if lo_open else "["
    hi_text = "inf)" if hi == INF else f"{hi}]"
    return f"{left}{lo}, {hi_text}"


def check(params, numeric, choices, observables=(), allowed_observables=()):
    """Fill defaults and check every key; return the completed parameter dict.

    Raises ConfigError naming the first bad key and its allowed range.
    """
    known = set(numeric) | set(choices)
    for key in params:
        if key not in known:
            raise ConfigError(f"{key}: unknown parameter; allowed: {', '.join(sorted(known))}")
    out = {}
    for key, (default, lo, hi, lo_open, _) in numeric.items():
        value = params.get(key, default)
        if value is None:
            raise ConfigError(f"{key}: required, allowed range {_range_text(lo, hi, lo_open)}")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key}: must be a number, got {value!r}")
        if key in INTEGER_KEYS and int(value) != value:
            raise ConfigError(f"{key}: must be an integer, got {value!r}")
        bad = value < lo or value > hi or (lo_open and value == lo) or not math.isfinite(value)
        if bad:
            raise ConfigError(
                f"{key} = {value}: outside the allowed range {_range_text(lo, hi, lo_open)}"
            )
        out[key] = int(value) if key in INTEGER_KEYS else float(value)
    for key, (default, allowed) in choices.items():
        value = params.get(key, default)
        if value is None:
            raise ConfigError(f"{key}: required, allowed values {', '.join(allowed)}")
        if value not in allowed:
            raise ConfigError(f"{key} = {value!r}: allowed values {', '.join(allowed)}")
        out[key] = value
    for name in observables:
        if name not in allowed_observables:
            raise ConfigError(
                f"observables: unknown {name!r}; allowed: {', '.join(allowed_observables)}"
            )
    return out


def check_rigid(params, observables=()):
    """Completed, checked parameters of a rigid run (see RIGID for keys and ranges)."""
    p = check(params, RIGID, RIGID_CHOICES, observables, RIGID_OBSERVABLES)
    if p["sample_dt"] > p["t_end"]:
        raise ConfigError(
            f"sample_dt = {p['sample_dt']}: longer than the run; allowed range (0, t_end = "
            f"{p['t_end']}]"
        )
    if p["collapse"] == "tc" and p["tc"] <= 0:
        raise ConfigError(f"tc = {p['tc']}: collapse: tc needs tc in (0, inf)")
    if p["t_eq"] >= p["t_end"]:
        raise ConfigError(f"t_eq = {p['t_eq']}: allowed range [0, t_end = {p['t_end']})")
    return p


def check_soft(params, observables=()):
    """Completed, checked parameters of a soft run (see SOFT for keys and ranges)."""
    p = check(params, SOFT, SOFT_CHOICES, observables, SOFT_OBSERVABLES)
    if p["eq_steps"] >= p["n_steps"]:
        raise ConfigError(f"eq_steps = {p['eq_steps']}: allowed range [0, n_steps = "
                          f"{p['n_steps']})")
    if p["sample_every"] > p["n_steps"]:
        raise ConfigError(f"sample_every = {p['sample_every']}: longer than the run; allowed "
                          f"range [1, n_steps = {p['n_steps']}]")
    return p

