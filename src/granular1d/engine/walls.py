"""Thermostats of the left boundary: the registry, and the laws the engines dispatch on.

`THERMOSTATS` is the one list of thermostats: name -> integer code (the compiled loops branch
on it), the engines that implement it, the run parameters it reads, its label in figures,
whether a wall hit draws the outgoing speed (`emits`: each such hit is a thermostat event),
whether the soft engine's adaptive step can run with it, the boundary event it hands energy
over in (`event`: the count the energy per event divides by), and its law. Everything else
about thermostats comes from it: the parameter checks (`granular1d.engine.params`), the
engines' thermostat_events counts (`EMITS`, `emits`), the figures' labels (`LABELS`), the
energy per boundary event (`granular1d.paper.steady`, `granular1d.paper.claim_errors`) and
docs/model.md's table (`granular1d.engine.doctables`); the config schema's enum is checked against
it (tests/test_registry.py). The right boundary is always a hard reflecting wall
(docs/model.md, "Thermostats").

Adding a thermostat: an entry here (and its code), its branch in the engines that implement
it (for a wall law, `outgoing_speed` below serves both engines), the schema's enum, then
`python -m granular1d.engine.doctables` (docs/model.md's table).

The engines inline these laws into their compiled loops; `kernelcache` keys their cached
kernels on this module's code too, so an edit here recompiles them.
"""

import math
from typing import NamedTuple

import numba

from . import kernelcache  # noqa: F401  (before the first cached kernel)
from ..errors import ConfigError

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
    label: str  # its name in figures and tables
    emits: bool  # a left-wall hit draws the outgoing speed: one thermostat event per hit
    adaptive: bool  # the soft engine's adaptive step can run with it (wall hits only)
    law: str
    # the count (observe.COUNTS, boundary_*: over the boundary energy's steps) of the events
    # it hands energy over in; "" none counted (reflecting: no energy; frequency: its draws
    # are counted over the whole run, thermostat_events, not over those steps)
    event: str = ""


BOTH = ("rigid", "soft")
WALL_HIT = "boundary_wall_hits"  # the event of a wall that draws the outgoing speed
THERMOSTATS = {
    "reflecting": Thermostat(REFLECTING, BOTH, (), "reflecting wall", emits=False,
                             adaptive=True, law="v -> -v"),
    "gaussian": Thermostat(GAUSSIAN, BOTH, ("T_wall",), "Gaussian wall", emits=True,
                           adaptive=True,
                           law="outgoing speed |v| drawn from the Maxwell-Boltzmann density "
                               "at T_wall (half-normal); the wall of Du, Li and Kadanoff",
                           event=WALL_HIT),
    "stochastic": Thermostat(STOCHASTIC, BOTH, ("T_wall",), "stochastic wall", emits=True,
                             adaptive=True,
                             law="outgoing speed from the flux-weighted density P(v) = "
                                 "(v / T_wall) exp(-v^2 / 2 T_wall), v > 0 (Rayleigh)",
                             event=WALL_HIT),
    "constant": Thermostat(CONSTANT, BOTH, ("T_wall",), "constant-velocity wall", emits=True,
                           adaptive=True, law="outgoing speed sqrt(T_wall) always",
                           event=WALL_HIT),
    "frequency": Thermostat(FREQUENCY, BOTH, ("T_wall", "period", "period_steps"),
                            "frequency thermostat", emits=False, adaptive=False,
                            law="the wall reflects; at a fixed rate (rigid: every `period` "
                                "time units, soft: every `period_steps` steps) the left-most "
                                "particle's velocity is replaced by a Maxwell-Boltzmann draw "
                                "at T_wall"),
    "wall_particle_nh": Thermostat(WALL_PARTICLE_NH, ("soft",),
                                   ("T_wall", "nh_tau", "tether_k"), "wall particle + NH",
                                   emits=False, adaptive=False,
                                   law="no hard wall: a wall particle (mass 1) tethered by "
                                       "(k/2)(x - x0)^2, k = `tether_k`, interacting with the "
                                       "left-most particle through the WCA potential (no "
                                       "dissipation), its motion coupled to a Nose-Hoover "
                                       "thermostat: dx/dt = p, dp/dt = f - zeta p, dzeta/dt = "
                                       "(p^2 / T_wall - 1) / tau^2, tau = `nh_tau`",
                                   event="boundary_contact_steps"),
}
CODES = {name: t.code for name, t in THERMOSTATS.items()}
LABELS = {name: t.label for name, t in THERMOSTATS.items()}
# bit `code` set for the thermostats whose wall hits draw the outgoing speed
EMITS = sum(1 << t.code for t in THERMOSTATS.values() if t.emits)


def names(engine):
    """Thermostats an engine implements, in registry order."""
    return tuple(name for name, t in THERMOSTATS.items() if engine in t.engines)


RIGID_THERMOSTATS = names("rigid")
SOFT_THERMOSTATS = names("soft")
ADAPTIVE = tuple(name for name in SOFT_THERMOSTATS if THERMOSTATS[name].adaptive)


def code(name, allowed=tuple(CODES)):
    """Integer code of a thermostat name; a clear error for an unknown one."""
    if name not in allowed:
        raise ConfigError(f"thermostat: unknown value {name!r}; allowed: {', '.join(allowed)}")
    return CODES[name]


@numba.njit(cache=True)
def emits(kind):
    """Whether a left-wall hit under thermostat code `kind` draws the outgoing speed (one
    thermostat event): `Thermostat.emits`, as the compiled loops see it."""
    return ((EMITS >> kind) & 1) == 1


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
