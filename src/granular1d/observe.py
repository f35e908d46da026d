"""The registry of observables (what a run can record) and of run counts (what it counts).

`OBSERVABLES` is the one list of recorders: name -> the engines that implement it and the
series or attributes it writes to the run file. The parameter checks (`granular1d.params`)
and the config schema's enum (checked against it by tests/test_config.py) come from it; an
engine computes only the recorders a scene asks for. `COUNTS` names every event count an
engine returns (`count_<name>` attributes of a run file): one name, one meaning, one unit for
both engines, so aggregation never branches on the engine.

Adding an observable: an entry here, its recording in the engines that implement it, and the
schema's enum. Imports nothing of the engines.
"""

from typing import NamedTuple


class Observable(NamedTuple):
    engines: tuple  # engines implementing it
    writes: tuple  # series (or attributes, marked attrs:) in the run file
    meaning: str


BOTH = ("rigid", "soft")
OBSERVABLES = {
    "temperature": Observable(BOTH, ("t", "T"), "T(t) = (1/N) sum v^2 at the sample times"),
    "com": Observable(BOTH, ("t", "com"), "centre of mass <x>(t)"),
    "energy": Observable(("soft",), ("t", "kinetic", "potential", "total", "particle_energy"),
                         "kinetic (particles and wall particle), potential, total energy; "
                         "the particles' own kinetic + potential energy"),
    "particle_ke": Observable(BOTH, ("particle_ke",),
                              "per particle, the mean of v^2 / 2 over the averaged samples"),
    "speed_hist": Observable(BOTH, ("speed_hist", "speed_hist_edges"),
                             "histogram of the velocities of all particles, averaged samples"),
    "wall_v_hist": Observable(("soft",), ("wall_v_hist", "wall_v_hist_edges"),
                              "histogram of the wall particle's velocity"),
    "boundary_energy": Observable(("soft",), ("attrs:boundary_energy_per_step",
                                              "attrs:boundary_energy_abs_per_step",
                                              "attrs:boundary_energy_total",
                                              "attrs:boundary_energy_abs_total",
                                              "attrs:boundary_time"),
                                  "net and absolute kinetic energy the boundary hands to the "
                                  "particles per step"),
    "profiles": Observable(BOTH, ("profile_x", "profile_density", "profile_T",
                                  "profile_counts"),
                           "density and temperature against X/L, averaged samples"),
    "dissipation": Observable(("soft",), ("t", "dissipation"),
                              "power removed by the contact friction at the sample times"),
    "final_state": Observable(BOTH, ("x_final", "v_final"), "positions and velocities at the end"),
    "wall_energy": Observable(("rigid",), ("t", "wall_energy"),
                              "cumulative energy handed over by the left wall at the samples"),
    "wall_speeds": Observable(("rigid",), ("wall_speeds",),
                              "the speeds the left wall emitted (at most wall_record_max)"),
}

# name: (engines, unit, meaning) of the counts an engine returns.
COUNTS = {
    "wall_hits_left": (BOTH, "hits", "particle arrivals at the left wall (none with the wall "
                       "particle)"),
    "wall_hits_right": (BOTH, "hits", "particle arrivals at the right (reflecting) wall"),
    "thermostat_events": (BOTH, "velocities", "velocities the thermostat set: emissions of a "
                          "gaussian, stochastic or constant wall and frequency draws"),
    "collisions": (("rigid",), "collisions", "pair collisions"),
    "samples_averaged": (("rigid",), "samples", "samples in the particle_ke / speed_hist "
                         "averages (t >= t_eq)"),
    "wall_speeds_stored": (("rigid",), "speeds", "entries of the wall_speeds series"),
    "n_steps": (("soft",), "steps", "time steps taken"),
    "n_samples": (("soft",), "samples", "samples taken"),
    "n_samples_eq": (("soft",), "samples", "samples in the averages (after eq_steps / t_eq)"),
    "wall_particle_contact_steps": (("soft",), "steps", "steps with the wall particle in "
                                    "contact with particle 0"),
    "boundary_steps": (("soft",), "steps", "steps over which the boundary energy and the "
                       "boundary_* counts were summed (after eq_steps)"),
    "boundary_wall_hits": (("soft",), "hits", "left-wall arrivals over the boundary steps"),
    "boundary_contact_steps": (("soft",), "steps", "boundary steps with the wall particle in "
                               "contact with particle 0"),
    "boundary_contacts": (("soft",), "contacts", "separate contacts of the wall particle with "
                          "particle 0 over the boundary steps"),
    "speed_hist_overflow": (("soft",), "velocities", "velocities outside the speed_hist range"),
    "wall_v_hist_overflow": (("soft",), "velocities", "samples outside the wall_v_hist range"),
}


def names(engine):
    """Observables an engine implements, in registry order."""
    return tuple(name for name, o in OBSERVABLES.items() if engine in o.engines)
