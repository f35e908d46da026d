"""Thermostats of the left boundary: the registry, and the laws the engines dispatch on.

`THERMOSTATS` is the one list of thermostats: name -> integer code (the compiled loops branch
on it), the engines that implement it, the run parameters it reads, and its law. The
parameter checks (`granular1d.params`) and the config schema's enum (checked against it by
tests/test_config.py) come from it. The right boundary is always a hard reflecting wall
(docs/model.md, "Thermostats").

Adding a thermostat: an entry here, its branch in the engines that implement it (for a wall
law, `outgoing_speed` below serves both engines), and the schema's enum.

The engines inline these laws into their compiled loops; `kernelcache` keys their cached
kernels on this module's code too, so an edit here recompiles them.
"""

import math
from typing import NamedTuple

import numba

from . import kernelcache  # noqa: F401  (before the first cached kernel)
from .errors import ConfigError

# Integer codes, module globals so that the compiled loops see them as constants.
REFLECTING = 0
GAUSSIAN = 1
STOCHASTIC = 2
CONSTANT = 3
FREQUENCY = 4
WALL_PARTICLE_NH = 5


class Thermostat(NamedTuple):
    code: int
    engines: tuple  # engines implementing it
    params: tuple  # run parameters it reads (rigid: period, soft: period_steps)
    law: str


BOTH = ("rigid", "soft")
THERMOSTATS = {
    "reflecting": Thermostat(REFLECTING, BOTH, (), "v -> -v"),
    "gaussian": Thermostat(GAUSSIAN, BOTH, ("T_wall",),
                           "outgoing |v| from the Maxwell-Boltzmann density at T_wall "
                           "(half-normal)"),
    "stochastic": Thermostat(STOCHASTIC, BOTH, ("T_wall",),
                             "outgoing speed from the flux-weighted P(v) = (v / T) "
                             "exp(-v^2 / 2T), v > 0 (Rayleigh)"),
    "constant": Thermostat(CONSTANT, BOTH, ("T_wall",), "outgoing speed sqrt(T_wall) always"),
    "frequency": Thermostat(FREQUENCY, BOTH, ("T_wall", "period", "period_steps"),
                            "the wall reflects; at a fixed rate (rigid: every `period` time "
                            "units, soft: every `period_steps` steps) the left-most "
                            "particle's velocity is replaced by a Maxwell-Boltzmann draw"),
    "wall_particle_nh": Thermostat(WALL_PARTICLE_NH, ("soft",),
                                   ("T_wall", "nh_tau", "tether_k"),
                                   "a tethered wall particle with a Nose-Hoover thermostat"),
}
CODES = {name: t.code for name, t in THERMOSTATS.items()}


def names(engine):
    """Thermostats an engine implements, in registry order."""
    return tuple(name for name, t in THERMOSTATS.items() if engine in t.engines)


RIGID_THERMOSTATS = names("rigid")
SOFT_THERMOSTATS = names("soft")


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
