"""The registries of thermostats, observables and counts against the schema and the engines:
adding one in one place and not the other fails here."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from granular1d import observe, params, rigid, soft, walls

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
SCENE = SCHEMA["$defs"]["scene"]["properties"]
RUN_PARAMS = SCHEMA["$defs"]["run_params"]["properties"]


def run(engine, observables, **kw):
    if engine == "rigid":
        p = {"N": 20, "t_end": 5.0, "sample_dt": 0.5, "t_eq": 1.0, **kw}
        return rigid.simulate(p, list(observables), np.random.default_rng(0))
    p = {"N": 20, "rho": 0.5, "gamma": 0.01, "T0": 1.0, "thermostat": "stochastic",
         "n_steps": 20000, "sample_every": 200, "eq_steps": 4000, **kw}
    return soft.simulate(p, list(observables), np.random.default_rng(0))


def test_schema_enums_are_the_registries():
    assert SCENE["engine"]["enum"] == list(params.ENGINES)
    assert RUN_PARAMS["thermostat"]["enum"] == list(walls.THERMOSTATS)
    assert SCENE["observables"]["items"]["enum"] == list(observe.OBSERVABLES)


def test_parameter_checks_use_the_registries():
    for engine, choices, allowed in (("rigid", params.RIGID_CHOICES, params.RIGID_OBSERVABLES),
                                     ("soft", params.SOFT_CHOICES, params.SOFT_OBSERVABLES)):
        assert choices["thermostat"][1] == walls.names(engine)
        assert allowed == observe.names(engine)
    assert set(walls.CODES.values()) == set(range(len(walls.THERMOSTATS)))


def test_schema_knows_every_engine_parameter():
    lengths = SCHEMA["$defs"]["lengths"]["properties"]
    engine_keys = set(params.RIGID) | set(params.RIGID_CHOICES) | set(params.SOFT) \
        | set(params.SOFT_CHOICES)
    assert engine_keys <= set(RUN_PARAMS) | set(lengths)
    assert set(RUN_PARAMS) <= engine_keys


@pytest.mark.parametrize("engine", params.ENGINES)
def test_each_observable_writes_what_the_registry_says(engine):
    extra = {"thermostat": "wall_particle_nh"} if engine == "soft" else {}
    for name in observe.names(engine):
        out = run(engine, [name], **(extra if name == "wall_v_hist" else {}))
        series = {w for w in observe.OBSERVABLES[name].writes if not w.startswith("attrs:")}
        attrs = {w[6:] for w in observe.OBSERVABLES[name].writes if w.startswith("attrs:")}
        assert set(out["series"]) == series, name
        assert attrs <= set(out["attrs"]), name


@pytest.mark.parametrize("engine", params.ENGINES)
def test_counts_have_one_name_and_meaning(engine):
    """Every count is registered for its engine; thermostat_events is the number of
    velocities the thermostat set, whichever engine."""
    out = run(engine, ["temperature"], thermostat="stochastic")
    for name in out["counts"]:
        assert engine in observe.COUNTS[name][0], name
    assert out["counts"]["thermostat_events"] == out["counts"]["wall_hits_left"] > 0
    out = run(engine, ["temperature"], thermostat="reflecting")
    assert out["counts"]["thermostat_events"] == 0 < out["counts"]["wall_hits_left"]


def test_parameter_resolution_imports_no_engine():
    code = ("import sys, granular1d.params as p; "
            "p.resolve('soft', {'N': 4, 'rho': 0.5, 'gamma': 0, 'T0': 1, "
            "'thermostat': 'reflecting', 't_end': 1.0, 'sample_dt': 0.5}); "
            "p.resolve('rigid', {'t_end': 1.0, 'sample_dt': 0.5}); "
            "print(sorted(m for m in sys.modules if m.startswith('granular1d')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert "granular1d.soft" not in out and "granular1d.rigid" not in out, out
