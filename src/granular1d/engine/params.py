"""Run parameters of the engines: defaults, allowed ranges, one clear error per bad key.

The pipeline's JSON schema (workflow/schemas/config.schema.yaml) checks the config's
structure; this module checks and completes every run's parameters the same way for the
pipeline, the CLI and direct calls, before any work starts (`resolve(engine, ...)`).
Thermostats and observables come from their registries (`walls`, `observe`); nothing here
imports an engine.
"""

import math
import numbers

from ..errors import ConfigError
from . import observe, walls

INF = math.inf

# name: (default, lower, upper, lower_open, dimension, description); None default = required.
# The dimension is spelt out per engine by granular1d.engine.units (`parameter_unit`).
RIGID = {
    "N": (100, 2, INF, False, "1", "number of particles"),
    "L": (1.0, 0.0, INF, True, "length", "box length; the box is [-L/2, L/2]"),
    "e": (0.0, 0.0, 0.5, False, "1",
          "friction parameter e = (1 - r)/2; 0 elastic, 1/2 inelastic"),
    "T0": (1.0, 0.0, INF, True, "temperature", "initial Maxwell-Boltzmann temperature"),
    "T_wall": (1.0, 0.0, INF, True, "temperature", "thermostat temperature"),
    "period": (0.0243, 0.0, INF, True, "time",
               "frequency thermostat: time between velocity draws"),
    "t_end": (None, 0.0, INF, True, "time", "simulated time"),
    "t_eq": (0.0, 0.0, INF, False, "time", "start of the time averages"),
    "sample_dt": (None, 0.0, INF, True, "time", "time between samples"),
    "tc": (0.0, 0.0, INF, False, "time",
           "TC model: collisions within tc of a previous one are elastic"),
    "collapse_tol": (1e-9, 0.0, 1e-3, True, "1", "collapse detector: approach speed below "
                     "this fraction of the pair's speeds"),
    "hist_bins": (100, 1, INF, False, "1", "bins of the velocity histogram and the profiles"),
    "hist_vmax": (4.0, 0.0, INF, True, "velocity",
                  "histogram range [-vmax, vmax] (units of sqrt(T_wall))"),
    "wall_record_max": (100000, 0, INF, False, "1", "most wall-emitted speeds recorded"),
    "samples_per_decade": (100, 1, INF, False, "1", "sample_grid log: samples per decade of t"),
}
# choice: (default, allowed values, description)
RIGID_CHOICES = {
    "thermostat": ("stochastic", walls.names("rigid"),
                   "left boundary (the right wall always reflects)"),
    "collapse": ("error", ("error", "tc"),
                 "on inelastic collapse: stop with an error, or apply the TC model"),
    "init": ("random", ("random", "lattice", "lattice_one_moving"), "initial positions"),
    "sample_grid": ("linear", ("linear", "log"),
                    "sample times linear in t, or log-spaced from sample_dt"),
}
RIGID_OBSERVABLES = observe.names("rigid")
SOFT = {
    "N": (None, 2, 10_000_000, False, "1", "number of particles"),
    "rho": (None, 0.0, INF, True, "1 / length", "density N / L; the box is [0, L]"),
    "gamma": (None, 0.0, INF, False, "gamma", "dissipation coefficient"),
    "dis_exponent": (0.5, 0.0, 4.0, False, "1",
                     "F_dis = -gamma D^p dD/dt: p (1/2, docs/model.md)"),
    "h": (0.002, 0.0, 0.1, True, "time", "leap-frog time step"),
    "T0": (None, 0.0, INF, True, "temperature", "initial Maxwell-Boltzmann temperature"),
    "T_wall": (1.0, 0.0, INF, True, "temperature", "thermostat temperature"),
    "period_steps": (100, 1, INF, False, "steps",
                     "frequency thermostat: steps between velocity draws"),
    "nh_tau": (0.15, 0.0, INF, True, "time", "Nose-Hoover time constant of the wall particle"),
    "tether_k": (100.0, 0.0, INF, True, "energy/length^2",
                 "spring constant tethering the wall particle"),
    "n_steps": (None, 1, INF, False, "steps", "time steps"),
    "sample_every": (100, 1, INF, False, "steps", "steps between samples"),
    "eq_steps": (0, 0, INF, False, "steps", "steps before the time averages start"),
    "hist_bins": (50, 1, 100_000, False, "1", "bins of histograms and profiles"),
    "hist_vmax": (5.0, 0.0, INF, True, "velocity", "histogram range [-vmax, vmax]"),
    # run length / sampling in time units (0 = unset; see soft.simulate "Run length")
    "t_end": (0.0, 0.0, INF, False, "time", "simulated time instead of n_steps (h_mode "
              "adaptive: required, n_steps then an optional step budget); fixed h: a "
              "multiple of h"),
    "sample_dt": (0.0, 0.0, INF, False, "time", "time between samples instead of "
                  "sample_every (h_mode adaptive: required); fixed h: a multiple of h"),
    "t_eq": (0.0, 0.0, INF, False, "time", "time before the averages start instead of eq_steps"),
    "h_max": (0.01, 0.0, 0.1, True, "time", "h_mode adaptive: cap of the step, >= h (0.01: "
              "validated at rho = 0.83, docs/validation.md)"),
}
SOFT_CHOICES = {
    "thermostat": (None, walls.names("soft"), "left boundary (the right wall always reflects)"),
    "wall_reflection": ("located", ("located", "plain"),
                        "hard-wall scheme: located crossing, or plain reflection"),
    # adaptive: re-chosen at every sample time (granular1d.engine.soft)
    "h_mode": ("fixed", ("fixed", "adaptive"), "fixed step, or h = min(h_max, h sqrt(T0 / T))"),
}
SOFT_OBSERVABLES = observe.names("soft")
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
    for key, (default, lo, hi, lo_open, *_) in numeric.items():
        value = params.get(key, default)
        if value is None:
            raise ConfigError(f"{key}: required, allowed range {_range_text(lo, hi, lo_open)}")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key}: must be a number, got {value!r}")
        if not math.isfinite(value):  # before int(): int(nan) is a ValueError
            raise ConfigError(f"{key} = {value}: outside the allowed range "
                              f"{_range_text(lo, hi, lo_open)} (not a finite number)")
        if key in INTEGER_KEYS and int(value) != value:
            raise ConfigError(f"{key}: must be an integer, got {value!r}")
        bad = value < lo or value > hi or (lo_open and value == lo)
        if bad:
            raise ConfigError(
                f"{key} = {value}: outside the allowed range {_range_text(lo, hi, lo_open)}"
            )
        out[key] = int(value) if key in INTEGER_KEYS else float(value)
    for key, (default, allowed, _) in choices.items():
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


BUDGET_UNSET = 10**15  # n_steps of an adaptive run without a budget


def _steps_of(key, value, h):
    """An integer number of steps for a time `value` that must be a multiple of h."""
    n = round(value / h)
    if n < 1 or abs(n * h - value) > 1e-9 * max(value, h):
        raise ConfigError(f"{key} = {value}: with h_mode fixed it must be a positive multiple of "
                          f"h = {h} (nearest: {max(n, 1) * h:.10g})")
    return int(n)


def resolve_soft(params, observables=()):
    """`check_soft` plus the run-length rules (soft engine docstring, "Adaptive step").

    Fixed h: run length n_steps or t_end, samples sample_every or sample_dt, averages from
    eq_steps or t_eq (each pair mutually exclusive; the time forms must be multiples of h and
    are turned into steps). h_mode adaptive: t_end and sample_dt required, sample_every and
    eq_steps not allowed (t_eq instead), n_steps an optional step budget, h_max >= h, and
    only the thermostats `walls.ADAPTIVE` (the frequency thermostat's step-counted period
    and the wall particle's own integrator are not re-synchronised).
    """
    if not isinstance(params, dict):
        raise ConfigError(f"params: must be a dict, got {type(params).__name__}")
    given = {k for k, val in params.items() if not (k in ("t_end", "sample_dt", "t_eq")
                                                   and val == 0)}
    p = dict(params)
    if "n_steps" not in given and ("t_end" in given or p.get("h_mode") == "adaptive"):
        p["n_steps"] = BUDGET_UNSET
    q = check_soft(p, observables)
    for time_key, step_key in (("t_end", "n_steps"), ("sample_dt", "sample_every"),
                               ("t_eq", "eq_steps")):
        if time_key in given and step_key in given and not (
                q["h_mode"] == "adaptive" and time_key == "t_end"):
            raise ConfigError(f"{time_key} and {step_key}: give one of the two")
    if q["h_mode"] == "fixed":
        if not ({"t_end", "sample_dt", "t_eq"} & given):
            return q
        h = q["h"]
        for time_key, step_key in (("t_end", "n_steps"), ("sample_dt", "sample_every"),
                                   ("t_eq", "eq_steps")):
            if time_key in given:
                p[step_key] = _steps_of(time_key, q[time_key], h)
        for time_key in ("t_end", "sample_dt", "t_eq"):
            p.pop(time_key, None)
        out = check_soft(p, observables)
        for time_key in ("t_end", "sample_dt", "t_eq"):
            out[time_key] = q[time_key]
        return out
    for key in ("t_end", "sample_dt"):
        if key not in given:
            raise ConfigError(f"{key}: required with h_mode adaptive, allowed range (0, inf)")
    for key in ("sample_every", "eq_steps"):
        if key in given:
            alt = {"sample_every": "sample_dt", "eq_steps": "t_eq"}[key]
            raise ConfigError(f"{key}: counts steps, not allowed with h_mode adaptive; use {alt}")
    if q["thermostat"] not in walls.ADAPTIVE:
        raise ConfigError(f"h_mode = 'adaptive': not available with thermostat "
                          f"{q['thermostat']!r}; allowed: {', '.join(walls.ADAPTIVE)} "
                          "(or h_mode fixed)")
    if q["h_max"] < q["h"]:
        raise ConfigError(f"h_max = {q['h_max']}: allowed range [h = {q['h']}, 0.1]")
    if q["T0"] <= 0:
        raise ConfigError(f"T0 = {q['T0']}: h_mode adaptive scales h with sqrt(T0 / T); "
                          "allowed range (0, inf)")
    if q["sample_dt"] > q["t_end"]:
        raise ConfigError(f"sample_dt = {q['sample_dt']}: longer than the run; allowed range "
                          f"(0, t_end = {q['t_end']}]")
    if q["t_eq"] >= q["t_end"]:
        raise ConfigError(f"t_eq = {q['t_eq']}: allowed range [0, t_end = {q['t_end']})")
    return q


SEED_MAX = 2**64 - 1  # SeedSequence takes more; the run file stores it as a uint64


def check_seed(seed, key="seed"):
    """ConfigError unless `seed` is an integer in [0, 2**64 - 1] (before any work: a larger
    one would fail only at the HDF5 write, after the run)."""
    if (isinstance(seed, bool) or not isinstance(seed, numbers.Integral)
            or not 0 <= seed <= SEED_MAX):
        raise ConfigError(f"{key} = {seed!r}: must be an integer in [0, 2**64 - 1]")
    return seed


ENGINES = ("rigid", "soft")
# each engine's module (its code hash keys the kernel cache and the pipeline's reruns)
ENGINE_MODULES = {name: f"{__package__}.{name}" for name in ENGINES}


def resolve(engine, run_params, observables=()):
    """Completed, checked parameters of one run of `engine`; ConfigError naming the bad key."""
    if engine == "rigid":
        return check_rigid(run_params, observables)
    if engine == "soft":
        return resolve_soft(run_params, observables)
    raise ConfigError(f"engine: unknown {engine!r}; allowed: {', '.join(ENGINES)}")
