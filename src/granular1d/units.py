"""Units and one-line descriptions of the recorded datasets and the run parameters.

The one table behind the `unit` and `description` attributes of every dataset in a run
file, `granular1d params` and docs/data.md. Units are named by dimension here and spelt
out per engine (SPEC, "Units and observables"; m = kB = 1 in both engines):
rigid lengths in the box length L, velocities in sqrt(kB T_wall / m) (the pipeline's
L = 1 and T_wall = 1); soft in WCA units sigma = epsilon = m = 1.
"""

UNIT_SYSTEMS = {
    "rigid": {
        "length": "L", "time": "L sqrt(m / kB T_wall)", "velocity": "sqrt(kB T_wall / m)",
        "energy": "kB T_wall", "temperature": "T_wall",
    },
    "soft": {
        "length": "sigma", "time": "sigma sqrt(m / epsilon)", "velocity": "sqrt(epsilon / m)",
        "energy": "epsilon", "temperature": "epsilon / kB",
    },
}
# Dimensions that read the same in both engines.
PLAIN = {"1": "1", "count": "count", "steps": "steps"}

# dataset name under /series: (dimension, description)
DATASETS = {
    "t": ("time", "time of each sample"),
    "T": ("temperature", "kinetic temperature (1/N) sum m v^2 / kB of the N particles "
          "(soft: wall particle excluded)"),
    "com": ("length", "centre of mass (1/N) sum x (rigid box [-L/2, L/2], soft box [0, L])"),
    "wall_energy": ("energy", "kinetic energy handed to the gas by the left wall up to each "
                    "sample, cumulative"),
    "particle_ke": ("energy", "time average of m v^2 / 2 of each particle over the samples "
                    "after t_eq (eq_steps)"),
    "speed_hist": ("count", "histogram of the particles' velocities v over the samples after "
                   "t_eq (eq_steps); bins in speed_hist_edges"),
    "speed_hist_edges": ("velocity", "bin edges of speed_hist, hist_bins + 1 values from "
                         "-hist_vmax to hist_vmax"),
    "x_final": ("length", "positions at the end of the run"),
    "v_final": ("velocity", "velocities at the end of the run (soft: the leap-frog's "
                "v(t_end - h/2))"),
    "wall_speeds": ("velocity", "speeds of the particles leaving the left wall, in order, at "
                    "most wall_record_max"),
    "h": ("time", "time step in use at each sample (soft, h_mode adaptive)"),
    "kinetic": ("energy", "total kinetic energy of the particles and the wall particle"),
    "potential": ("energy", "total potential energy: WCA pairs, tether and wall-particle "
                  "contact"),
    "total": ("energy", "kinetic + potential"),
    "wall_v_hist": ("count", "histogram of the wall particle's velocity after eq_steps; bins "
                    "in wall_v_hist_edges"),
    "wall_v_hist_edges": ("velocity", "bin edges of wall_v_hist"),
    "profile_x": ("1", "bin centres of X / L across the box (rigid [-1/2, 1/2], soft [0, 1])"),
    "profile_density": ("1", "local density rho(X) / rho, time average after t_eq (eq_steps)"),
    "profile_T": ("temperature", "local temperature: mean m v^2 / kB of the particles in the "
                  "bin (0 where empty)"),
    "profile_counts": ("count", "particle samples per bin after t_eq (eq_steps)"),
    "particle_energy": ("energy", "kinetic + pair energy of the particles alone (no wall "
                        "particle): what the boundary input and the dissipation change"),
    "dissipation": ("power", "power removed by the contact friction, sum gamma D^(1/2) "
                    "(v_i - v_j)^2 over pairs in contact"),
    # run attributes kept per segment by granular1d.segments (series segment_<name>)
    "boundary_energy_total": ("energy", "net energy the boundary handed to the particles"),
    "boundary_energy_abs_total": ("energy", "sum of abs(energy) the boundary exchanged"),
    "boundary_time": ("time", "time over which the boundary energy was summed"),
    "boundary_energy_per_step": ("energy", "net boundary energy per step"),
    "boundary_energy_abs_per_step": ("energy", "abs(boundary energy) per step"),
    "zeta_final": ("1 / time", "Nose-Hoover friction of the wall particle at the end"),
}

# run parameters (params.RIGID / params.SOFT): dimension
PARAMETERS = {
    "N": "1", "L": "length", "rho": "1 / length", "e": "1", "T0": "temperature",
    "T_wall": "temperature", "period": "time", "t_end": "time", "t_eq": "time",
    "sample_dt": "time", "tc": "time", "collapse_tol": "1", "hist_bins": "1",
    "hist_vmax": "velocity",
    "wall_record_max": "1", "samples_per_decade": "1", "gamma": "gamma", "dis_exponent": "1",
    "h": "time", "h_max": "time", "period_steps": "steps", "nh_tau": "time",
    "tether_k": "energy/length^2", "n_steps": "steps", "sample_every": "steps",
    "eq_steps": "steps",
}


def unit(engine, dimension):
    """The unit of a dimension ('time', 'velocity', ...) in an engine's unit system."""
    if dimension in ("1 / length", "1 / time"):
        return f"1 / {unit(engine, dimension[4:])}"
    if dimension == "power":
        return f"{unit(engine, 'energy')} / {unit(engine, 'time')}"
    if dimension == "energy/length^2":
        return f"{unit(engine, 'energy')} / {unit(engine, 'length')}^2"
    if dimension == "gamma":  # F_dis = -gamma D^(1/2) dD/dt is a force (other p: sigma^(1+p))
        return "sqrt(m epsilon) / sigma^1.5"
    if dimension in PLAIN:
        return PLAIN[dimension]
    return UNIT_SYSTEMS.get(engine, {}).get(dimension, dimension)


def dataset_attrs(engine, name):
    """{'unit', 'description'} of a dataset; an unknown name still gets both, saying so.

    Runs done in segments add per-segment copies: segment_<name> (one row per segment),
    segment_count_<count> and segment_t_start / segment_t_end.
    """
    if name in ("segment_t_start", "segment_t_end"):
        return {"unit": unit(engine, "time"), "description": f"{name[8:]} of each segment"}
    if name.startswith("segment_count_"):
        return {"unit": "count", "description": f"count {name[14:]} of each segment"}
    if name.startswith("segment_") and name[8:] in DATASETS:
        base = dataset_attrs(engine, name[8:])
        return {"unit": base["unit"], "description": f"per segment: {base['description']}"}
    dimension, description = DATASETS.get(name, ("1", "undocumented recording"))
    return {"unit": unit(engine, dimension), "description": description}


def parameter_unit(engine, name):
    """Unit of a run parameter ('' for a choice such as thermostat)."""
    return unit(engine, PARAMETERS[name]) if name in PARAMETERS else ""

# observable: (datasets it writes under /series, what it records); attrs-only ones say so
OBSERVABLES = {
    "temperature": (("t", "T"), "the kinetic temperature at every sample (soft adaptive: "
                    "and the step h)"),
    "com": (("t", "com"), "the centre of mass at every sample"),
    "energy": (("t", "kinetic", "potential", "total", "particle_energy"), "soft: kinetic, "
               "potential and total energy at every sample, and the particles' own"),
    "particle_ke": (("particle_ke",), "each particle's mean kinetic energy after t_eq"),
    "speed_hist": (("speed_hist", "speed_hist_edges"), "velocity histogram after t_eq"),
    "wall_energy": (("t", "wall_energy"), "rigid: energy given by the left wall, cumulative"),
    "final_state": (("x_final", "v_final"), "positions and velocities at the end"),
    "wall_speeds": (("wall_speeds",), "rigid: speeds emitted by the left wall"),
    "wall_v_hist": (("wall_v_hist", "wall_v_hist_edges"), "soft: the wall particle's "
                    "velocity histogram"),
    "boundary_energy": ((), "soft: attributes boundary_energy_per_step (net energy the "
                        "boundary gives per step), boundary_energy_abs_per_step, their totals "
                        "and counts boundary_* over the same steps"),
    "dissipation": (("t", "dissipation"), "soft: the power the contact friction removes at "
                    "every sample"),
    "profiles": (("profile_x", "profile_density", "profile_T", "profile_counts"),
                 "density and temperature profiles across the box"),
}
