"""Thermostats of the left boundary, as data the engines dispatch on.

A thermostat is an integer code plus plain parameters (T_wall, a period), so the
compiled time loops branch on the code instead of calling Python objects. The
right boundary is always a hard reflecting wall (SPEC, "Thermostats").

numba caches the engines' kernels keyed on their own files only: after editing this
module, clear src/granular1d/__pycache__/*.nb[ic] (the pipeline's compile_engines rule
does).

Outgoing speeds (m = kB = 1):
- gaussian:   |v| from the Maxwell-Boltzmann density at T_wall (half-normal);
- stochastic: flux-weighted P(v) = (v / T) exp(-v^2 / 2T), v > 0 (Rayleigh);
- constant:   sqrt(T_wall) always;
- frequency:  the wall reflects; a timed event replaces the left-most particle's
  velocity by a Maxwell-Boltzmann draw at T_wall;
- wall_particle_nh (soft engine only): a tethered wall particle with Nose-Hoover.
"""

import math

import numba

from .errors import ConfigError

REFLECTING = 0
GAUSSIAN = 1
STOCHASTIC = 2
CONSTANT = 3
FREQUENCY = 4
WALL_PARTICLE_NH = 5

CODES = {
    "reflecting": REFLECTING,
    "gaussian": GAUSSIAN,
    "stochastic": STOCHASTIC,
    "constant": CONSTANT,
    "frequency": FREQUENCY,
    "wall_particle_nh": WALL_PARTICLE_NH,
}
RIGID_THERMOSTATS = ("reflecting", "gaussian", "stochastic", "constant", "frequency")
SOFT_THERMOSTATS = tuple(CODES)


def code(name, allowed=tuple(CODES)):
    """Integer code of a thermostat name; a clear error for an unknown one."""
    if name not in allowed:
        raise ConfigError(f"thermostat: unknown value {name!r}; allowed: {', '.join(allowed)}")
    return CODES[name]


@numba.njit(cache=True)
def outgoing_speed(kind, T_wall, rng, v_in):
    """Speed (>= 0) of a particle leaving the left wall, moving to the right.

    `v_in` is the incoming velocity (< 0); reflecting and frequency walls
    return |v_in|.
    """
    if kind == GAUSSIAN:
        return abs(rng.standard_normal()) * math.sqrt(T_wall)
    if kind == STOCHASTIC:
        # Inverse of the Rayleigh CDF 1 - exp(-v^2/2T); 1 - random() lies in (0, 1].
        return math.sqrt(-2.0 * T_wall * math.log(1.0 - rng.random()))
    if kind == CONSTANT:
        return math.sqrt(T_wall)
    return -v_in
