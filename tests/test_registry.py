"""The registries of thermostats, observables and counts against the schema, the engines and
the docs: adding one in one place and not the other fails here, and so does a registry entry
that says something the engine does not do."""
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from granular1d.engine import doctables, observe, params, rigid, soft, walls

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
SCENE = SCHEMA["$defs"]["scene"]["properties"]
RUN_PARAMS = SCHEMA["$defs"]["run_params"]["properties"]
# series computed from the parameters alone, whether anything was recorded or not
FROM_PARAMS = {"t", "speed_hist_edges", "wall_v_hist_edges", "profile_x"}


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
def test_each_observable_writes_and_records_what_the_registry_says(engine):
    """Each observable alone writes the registry's datasets and attributes, and records
    something: the engines sample what the registry says is sampled, so an observable it
    samples wrongly (one needing the samples marked 'end of run', say) comes out as zeros."""
    extra = {"thermostat": "wall_particle_nh"} if engine == "soft" else {}
    for name in observe.names(engine):
        out = run(engine, [name], **(extra if name == "wall_v_hist" else {}))
        assert set(out["series"]) == set(observe.series_of(name)), name
        assert set(observe.attrs_of(name)) <= set(out["attrs"]), name
        recorded = [out["series"][k] for k in observe.series_of(name) if k not in FROM_PARAMS]
        recorded += [out["attrs"][k] for k in observe.attrs_of(name)]
        assert any(np.any(np.asarray(a) != 0) for a in recorded), name


def test_time_series_are_the_series_with_one_value_per_sample():
    """Segments concatenate observe.TIME_SERIES and keep every other series per segment, so
    a series with one value per sample missing from it would be stored per segment. The
    sizes (N = 10, 4 bins, 3 wall speeds, ~40 samples) leave only series in time as long
    as t."""
    rng = np.random.default_rng(1)
    small = {"N": 10, "hist_bins": 4}
    soft_base = {**small, "rho": 0.5, "gamma": 0.1, "T0": 1.0}
    outs = [
        rigid.simulate({**small, "t_end": 4.0, "sample_dt": 0.1, "wall_record_max": 3},
                       observe.names("rigid"), rng),
        soft.simulate({**soft_base, "thermostat": "wall_particle_nh", "n_steps": 4100,
                       "sample_every": 100}, observe.names("soft"), rng),
        soft.simulate({**soft_base, "thermostat": "stochastic", "h_mode": "adaptive",
                       "t_end": 4.0, "sample_dt": 0.1},
                      [n for n in observe.names("soft") if n != "wall_v_hist"], rng),
    ]
    for out in outs:
        series = out["series"]
        n = len(series["t"])
        assert n > 11  # longer than every other series (at most N + 1 = 11)
        in_time = {k for k, a in series.items() if len(a) == n}
        assert in_time == set(series) & set(observe.TIME_SERIES), out["attrs"]["engine"]
    assert "h" in outs[2]["series"]


def test_every_dataset_is_defined_once():
    twice = {**observe.OBSERVABLES, "copy": observe.OBSERVABLES["temperature"]}
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(observe, "OBSERVABLES", twice)
        with pytest.raises(ValueError, match="dataset 'T' written by two observables"):
            observe._datasets()


@pytest.mark.parametrize("name", list(walls.THERMOSTATS))
def test_emits_is_what_the_wall_law_does(name):
    """The registry's `emits` (the engines count thermostat events by it) against the law:
    a wall that draws the outgoing speed does not hand back the incoming |v|."""
    t = walls.THERMOSTATS[name]
    rng = np.random.default_rng(0)
    speeds = [walls.outgoing_speed(t.code, 1.0, rng, -0.37) for _ in range(3)]
    assert t.emits == (speeds != [0.37] * 3)
    assert walls.emits(t.code) == t.emits  # as the compiled loops see it


@pytest.mark.parametrize(("engine", "thermostat"),
                         [(e, n) for e in params.ENGINES for n in walls.names(e)])
def test_thermostat_events_count_what_the_thermostat_set(engine, thermostat):
    """Every count is registered for its engine; thermostat_events, whichever engine, is the
    number of velocities the thermostat set: a wall hit where the wall draws the outgoing
    speed, and each draw of the frequency thermostat."""
    out = run(engine, ["temperature"], thermostat=thermostat)
    c, p = out["counts"], out["params"]
    for name in c:
        assert engine in observe.COUNTS[name][0], name
    if thermostat == "frequency":
        draws = (p["t_end"] // p["period"] if engine == "rigid"
                 else p["n_steps"] // p["period_steps"])
    else:
        draws = 0
    hits = c["wall_hits_left"]
    assert (hits > 0) == (thermostat != "wall_particle_nh")
    assert c["thermostat_events"] == draws + (hits if walls.THERMOSTATS[thermostat].emits else 0)


def test_figure_scripts_take_thermostat_labels_from_the_registry():
    """No script retypes a thermostat's label (walls.LABELS): no dict from thermostat names to
    text in workflow/scripts."""
    pattern = re.compile(r"""["'](%s)["']\s*:\s*f?["']""" % "|".join(walls.THERMOSTATS))
    scripts = sorted((ROOT / "workflow/scripts").glob("*.py"))
    retyped = [f"{path.name}: {m.group(0)}" for path in scripts
               for m in pattern.finditer(path.read_text())]
    assert retyped == []


def test_docs_tables_are_the_registries():
    """docs/data.md's observables, datasets and counts and docs/model.md's thermostats are
    written from the registries; `python -m granular1d.engine.doctables` rewrites a stale one."""
    assert doctables.stale() == []


def test_parameter_resolution_imports_no_engine():
    code = ("import sys, granular1d.engine.params as p; "
            "p.resolve('soft', {'N': 4, 'rho': 0.5, 'gamma': 0, 'T0': 1, "
            "'thermostat': 'reflecting', 't_end': 1.0, 'sample_dt': 0.5}); "
            "p.resolve('rigid', {'t_end': 1.0, 'sample_dt': 0.5}); "
            "print(sorted(m for m in sys.modules if m.startswith('granular1d')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert "granular1d.engine.soft" not in out and "granular1d.engine.rigid" not in out, out
