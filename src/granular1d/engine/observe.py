"""The registry of observables (what a run can record) and of run counts (what it counts).

`OBSERVABLES` is the one list of recorders: name -> the engines that implement it, how it is
sampled, what it records, and every dataset (or run attribute) it writes to the run file
with its dimension and description. Everything else about observables comes from it: the
parameter checks (`granular1d.engine.params`), the engines' lists of what needs sample steps and
what writes the sample times (`names(engine, SERIES, ...)`), the datasets' `unit` and
`description` attributes (`DATASETS`, spelt out per engine by `granular1d.engine.units`), the
series that segments concatenate (`TIME_SERIES`, `granular1d.engine.segments`) or take from the
last segment (`FINAL_STATE`), the run attributes they keep per segment (`PER_SEGMENT_ATTRS`)
and docs/data.md's tables (`granular1d.engine.doctables`); the config schema's enum is
checked against it (tests/test_registry.py). An engine computes only the recorders a scene
asks for. `COUNTS` names every event count an engine returns
(`count_<name>` attributes of a run file): one name, one meaning, one unit for both
engines, so aggregation never branches on the engine.

Adding an observable: an entry here, its recording in the engines that implement it, the
schema's enum, then `python -m granular1d.engine.doctables` (the docs' tables). Imports nothing of
the engines.
"""

from typing import NamedTuple

# How an observable is sampled (Observable.sampled).
SERIES = "time series"  # one value per sample time: written with the grid t (and h)
AVERAGED = "samples after t_eq"  # summed over the samples from t_eq (eq_steps) on
FINAL = "end of run"  # the state at the end
RUN = "whole run"  # every step or event, not the samples


class Dataset(NamedTuple):
    dimension: str  # granular1d.engine.units spells it out per engine
    description: str  # the run file's `description` attribute
    attr: bool = False  # a run attribute, not a series (segments keep it per segment)
    engines: tuple = ()  # () : those of the observable that writes it
    adaptive: bool = False  # written only with h_mode adaptive (soft)


class Observable(NamedTuple):
    engines: tuple  # engines implementing it
    sampled: str  # SERIES, AVERAGED, FINAL or RUN
    meaning: str
    writes: dict  # name -> Dataset: series under /series (attributes: attr=True)


BOTH = ("rigid", "soft")
SOFT = ("soft",)
RIGID = ("rigid",)
T_EQ = "after t_eq (eq_steps)"

# Written with every SERIES observable: the sample times, and the step of each sample
# interval (soft, h_mode adaptive).
GRID = {
    "t": Dataset("time", "time of each sample", engines=BOTH),
    "h": Dataset("time", "time step in use at each sample (soft, h_mode adaptive)",
                 engines=SOFT, adaptive=True),
}

OBSERVABLES = {
    "temperature": Observable(BOTH, SERIES, "the kinetic temperature T(t) at every sample", {
        "T": Dataset("temperature", "kinetic temperature (1/N) sum m v^2 / kB of the N "
                     "particles (soft: wall particle excluded)")}),
    "com": Observable(BOTH, SERIES, "the centre of mass <x>(t) at every sample", {
        "com": Dataset("length", "centre of mass (1/N) sum x (rigid box [-L/2, L/2], soft "
                       "box [0, L])")}),
    "energy": Observable(SOFT, SERIES, "kinetic, potential and total energy at every sample, "
                         "and the particles' own kinetic + pair energy", {
        "kinetic": Dataset("energy", "total kinetic energy of the particles and the wall "
                           "particle"),
        "potential": Dataset("energy", "total potential energy: WCA pairs, tether and "
                             "wall-particle contact"),
        "total": Dataset("energy", "kinetic + potential"),
        "particle_energy": Dataset("energy", "kinetic + pair energy of the particles alone (no "
                                   "wall particle): what the boundary input and the "
                                   "dissipation change")}),
    "particle_ke": Observable(BOTH, AVERAGED, "each particle's mean kinetic energy v^2 / 2", {
        "particle_ke": Dataset("energy", "time average of m v^2 / 2 of each particle over the "
                               f"samples {T_EQ}")}),
    "speed_hist": Observable(BOTH, AVERAGED, "histogram of the velocities of all particles", {
        "speed_hist": Dataset("count", "histogram of the particles' velocities v over the "
                              f"samples {T_EQ}; bins in speed_hist_edges"),
        "speed_hist_edges": Dataset("velocity", "bin edges of speed_hist, hist_bins + 1 values "
                                    "from -hist_vmax to hist_vmax")}),
    "wall_v_hist": Observable(SOFT, AVERAGED, "histogram of the wall particle's velocity "
                              "(thermostat wall_particle_nh)", {
        "wall_v_hist": Dataset("count", "histogram of the wall particle's velocity after "
                               "eq_steps; bins in wall_v_hist_edges"),
        "wall_v_hist_edges": Dataset("velocity", "bin edges of wall_v_hist")}),
    "boundary_energy": Observable(SOFT, RUN, "net and absolute kinetic energy the boundary "
                                  "hands to the particles per step after eq_steps, and the "
                                  "counts boundary_* over the same steps", {
        "boundary_energy_per_step": Dataset("energy", "net boundary energy per step",
                                            attr=True),
        "boundary_energy_abs_per_step": Dataset("energy", "abs(boundary energy) per step",
                                                attr=True),
        "boundary_energy_total": Dataset("energy", "net energy the boundary handed to the "
                                         "particles", attr=True),
        "boundary_energy_abs_total": Dataset("energy", "sum of abs(energy) the boundary "
                                             "exchanged", attr=True),
        "boundary_time": Dataset("time", "time over which the boundary energy was summed",
                                 attr=True),
        "boundary_energy_per_time": Dataset("power", "net boundary energy per unit time "
                                            "(h_mode adaptive)", attr=True, adaptive=True),
        "boundary_energy_abs_per_time": Dataset("power", "abs(boundary energy) per unit time "
                                                "(h_mode adaptive)", attr=True,
                                                adaptive=True)}),
    "profiles": Observable(BOTH, AVERAGED, "density and temperature against X/L", {
        "profile_x": Dataset("1", "bin centres of X / L across the box (rigid [-1/2, 1/2], "
                             "soft [0, 1])"),
        "profile_density": Dataset("1", f"local density rho(X) / rho, time average {T_EQ}"),
        "profile_T": Dataset("temperature", "local temperature: mean m v^2 / kB of the "
                             "particles in the bin (0 where empty)"),
        "profile_counts": Dataset("count", f"particle samples per bin {T_EQ}")}),
    "dissipation": Observable(SOFT, SERIES, "power removed by the contact friction at every "
                              "sample", {
        "dissipation": Dataset("power", "power removed by the contact friction, sum gamma "
                               "D^(1/2) (v_i - v_j)^2 over pairs in contact")}),
    "final_state": Observable(BOTH, FINAL, "positions and velocities at the end", {
        "x_final": Dataset("length", "positions at the end of the run"),
        "v_final": Dataset("velocity", "velocities at the end of the run (soft: the "
                           "leap-frog's v(t_end - h/2))")}),
    "wall_energy": Observable(RIGID, SERIES, "cumulative energy handed over by the left wall "
                              "at every sample", {
        "wall_energy": Dataset("energy", "kinetic energy handed to the gas by the left wall up "
                               "to each sample, cumulative")}),
    "wall_speeds": Observable(RIGID, RUN, "the speeds the left wall emitted, in order", {
        "wall_speeds": Dataset("velocity", "speeds of the particles leaving the left wall, in "
                               "order, at most wall_record_max")}),
}

# Run attributes that no observable asks for, documented because segments keep them per
# segment (series segment_<name>).
RUN_ATTRS = {
    "zeta_final": Dataset("1 / time", "Nose-Hoover friction of the wall particle at the end",
                          attr=True, engines=SOFT),
    "h_final": Dataset("time", "time step at the end of the run (h_mode adaptive)", attr=True,
                       engines=SOFT, adaptive=True),
}

# name: (engines, unit, meaning) of the counts an engine returns.
COUNTS = {
    "wall_hits_left": (BOTH, "hits", "particle arrivals at the left wall (none with the wall "
                       "particle)"),
    "wall_hits_right": (BOTH, "hits", "particle arrivals at the right (reflecting) wall"),
    "thermostat_events": (BOTH, "velocities", "velocities the thermostat set: emissions of a "
                          "wall that draws the outgoing speed (walls.THERMOSTATS, emits) and "
                          "frequency draws"),
    "collisions": (RIGID, "collisions", "pair collisions"),
    "samples_averaged": (RIGID, "samples", "samples in the particle_ke / speed_hist "
                         "averages (t >= t_eq)"),
    "wall_speeds_stored": (RIGID, "speeds", "entries of the wall_speeds series"),
    "n_steps": (SOFT, "steps", "time steps taken"),
    "n_samples": (SOFT, "samples", "samples taken"),
    "n_samples_eq": (SOFT, "samples", "samples in the averages (after eq_steps / t_eq)"),
    "wall_particle_contact_steps": (SOFT, "steps", "steps with the wall particle in "
                                    "contact with particle 0"),
    "boundary_steps": (SOFT, "steps", "steps over which the boundary energy and the "
                       "boundary_* counts were summed (after eq_steps)"),
    "boundary_wall_hits": (SOFT, "hits", "left-wall arrivals over the boundary steps"),
    "boundary_contact_steps": (SOFT, "steps", "boundary steps with the wall particle in "
                               "contact with particle 0"),
    "boundary_contacts": (SOFT, "contacts", "separate contacts of the wall particle with "
                          "particle 0 over the boundary steps"),
    "speed_hist_overflow": (SOFT, "velocities", "velocities outside the speed_hist range"),
    "wall_v_hist_overflow": (SOFT, "velocities", "samples outside the wall_v_hist range"),
}


def names(engine, *sampled):
    """Observables an engine implements, in registry order; only those sampled as one of
    `sampled` (SERIES, AVERAGED, FINAL, RUN) when given."""
    return tuple(name for name, o in OBSERVABLES.items()
                 if engine in o.engines and (not sampled or o.sampled in sampled))


def series_of(name):
    """The datasets observable `name` writes under /series: its own and, sampled as SERIES,
    the sample times t (h: soft, h_mode adaptive, too; not listed)."""
    o = OBSERVABLES[name]
    own = tuple(key for key, d in o.writes.items() if not d.attr)
    return ("t",) + own if o.sampled == SERIES else own


def attrs_of(name):
    """The run attributes observable `name` writes."""
    return tuple(key for key, d in OBSERVABLES[name].writes.items() if d.attr)


def _datasets():
    out = dict(GRID)
    for o in OBSERVABLES.values():
        for key, d in o.writes.items():
            if key in out:
                raise ValueError(f"observe: dataset {key!r} written by two observables")
            out[key] = d if d.engines else d._replace(engines=o.engines)
    return {**out, **RUN_ATTRS}


# Every dataset a run file can hold (and the attributes segments keep per segment), engines
# filled in: the table behind the `unit` and `description` attributes (granular1d.engine.units).
DATASETS = _datasets()
# Series sampled in time, concatenated across segments (the rest is kept per segment).
TIME_SERIES = tuple(GRID) + tuple(key for name, o in OBSERVABLES.items()
                                  if o.sampled == SERIES for key in series_of(name)[1:])
# The state at the run's end: a run in segments keeps the last segment's.
FINAL_STATE = tuple(key for name, o in OBSERVABLES.items()
                    if o.sampled == FINAL for key in series_of(name))
# Run attributes that differ from segment to segment: a run in segments keeps each one's.
PER_SEGMENT_ATTRS = tuple(key for key, d in DATASETS.items() if d.attr)
