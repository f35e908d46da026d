"""Units of the recorded datasets and the run parameters, spelt out per engine.

Units are named by dimension (a dataset's in the observable registry, `observe.DATASETS`; a
parameter's in its row of `params`) and spelt out per engine here (docs/model.md, "Units and
observables"; m = kB = 1 in both engines): rigid lengths in the box length L, velocities in
sqrt(kB T_wall / m) (the pipeline's L = 1 and T_wall = 1); soft in WCA units
sigma = epsilon = m = 1. Behind the `unit` and `description` attributes of every dataset in a
run file, `granular1d params` and docs/data.md.
"""

from .observe import DATASETS
from .params import RIGID, SOFT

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
PARAMETER_TABLES = {"rigid": RIGID, "soft": SOFT}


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
    if name not in DATASETS:
        return {"unit": "1", "description": "undocumented recording"}
    return {"unit": unit(engine, DATASETS[name].dimension),
            "description": DATASETS[name].description}


def parameter_unit(engine, name):
    """Unit of a run parameter of an engine, from its dimension in the engine's parameter
    table ('' for a choice such as thermostat)."""
    table = PARAMETER_TABLES.get(engine, {})
    return unit(engine, table[name][4]) if name in table else ""
