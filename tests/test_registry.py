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

from granular1d.engine import doctables, observe, params, rigid, segments, soft, units, walls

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
        attrs = [k for k in observe.attrs_of(name) if not observe.DATASETS[k].adaptive]
        assert set(attrs) <= set(out["attrs"]), name
        recorded = [out["series"][k] for k in observe.series_of(name) if k not in FROM_PARAMS]
        recorded += [out["attrs"][k] for k in attrs]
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


def test_adaptive_datasets_are_those_the_adaptive_step_adds():
    """Dataset.adaptive (written only with h_mode adaptive) against the engine: of the
    registry's datasets, an adaptive run writes exactly those flagged on top of what a
    fixed-step run of the same observables writes."""
    rng = np.random.default_rng(2)
    base = {"N": 10, "rho": 0.5, "gamma": 0.1, "T0": 1.0, "thermostat": "stochastic"}
    obs = observe.names("soft", observe.SERIES, observe.RUN)
    fixed = soft.simulate({**base, "n_steps": 2000, "sample_every": 100}, obs, rng)
    adaptive = soft.simulate({**base, "h_mode": "adaptive", "t_end": 4.0, "sample_dt": 0.2},
                             obs, rng)

    def written(out):  # the series and attributes the registry has, as it has them
        return {k for k, d in observe.DATASETS.items()
                if k in (out["attrs"] if d.attr else out["series"])}

    flagged = {k for k, d in observe.DATASETS.items() if d.adaptive}
    assert written(adaptive) - written(fixed) == flagged


@pytest.mark.parametrize(("thermostat", "lengths", "kept"), [
    ("stochastic", {"h_mode": "adaptive", "t_end": 20.0, "sample_dt": 0.5}, "h_final"),
    ("wall_particle_nh", {"n_steps": 10000, "sample_every": 100}, "zeta_final")])
def test_segments_keep_and_document_every_attribute_that_changes(thermostat, lengths, kept):
    """A run in segments keeps each run attribute that changes from segment to segment as a
    series segment_<name> (observe.PER_SEGMENT_ATTRS, the registry's run attributes: one
    the engine writes without an entry would be the last segment's alone), and every series
    it writes has its unit and description from the registry. The attributes combined over
    the segments instead (segments.RUN_ATTRS_OF_SEGMENTS: the adaptive step's range, the
    first step's r_crit) keep no series."""
    p = {"N": 10, "rho": 0.5, "gamma": 0.1, "T0": 1.0, "thermostat": thermostat, **lengths}
    obs = [n for n in observe.names("soft")
           if n != "wall_v_hist" or thermostat == "wall_particle_nh"]
    rng, part = np.random.default_rng(4), segments.split(p, 2)
    parts, state = [], None
    for _ in range(2):
        t_start = 0.0 if state is None else float(state.t)
        res = soft.simulate(part, obs, rng, state=state, return_state=True)
        state = res.pop("state")
        parts.append({**res, "t_span": (t_start, float(state.t))})
    a, b = (r["attrs"] for r in parts)
    changes = ({k for k in a if a[k] != b[k]} - set(segments.TIMINGS)
               - set(segments.RUN_ATTRS_OF_SEGMENTS))
    assert kept in changes and changes <= set(observe.PER_SEGMENT_ATTRS)
    series = segments.combine(parts, p, 2)["series"]
    assert f"segment_{kept}" in series
    undocumented = [k for k in series
                    if units.dataset_attrs("soft", k)["description"] == "undocumented recording"]
    assert undocumented == []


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


@pytest.mark.parametrize("name", [n for n, t in walls.THERMOSTATS.items() if t.event])
def test_a_thermostats_event_is_a_boundary_count_of_its_runs(name):
    """Thermostat.event (the energy per boundary event divides by it) is a soft count taken
    over the boundary energy's steps, and under that thermostat such events happen while the
    boundary hands energy in."""
    event = walls.THERMOSTATS[name].event
    assert event.startswith("boundary_") and "soft" in observe.COUNTS[event][0]
    out = run("soft", ["boundary_energy"], thermostat=name)
    assert out["counts"][event] > 0 and out["attrs"]["boundary_energy_abs_total"] > 0


def test_figure_scripts_take_thermostat_labels_from_the_registry():
    """No script or paper module retypes a thermostat's label (walls.LABELS): no dict from
    thermostat names to text, no thermostat name paired with text holding its label (a
    tuple), in workflow/scripts and granular1d.paper."""
    names = "|".join(walls.THERMOSTATS)
    as_dict = re.compile(r"""["'](%s)["']\s*:\s*f?["']""" % names)
    as_pair = re.compile(r"""["'](%s)["']\s*,\s*f?["']([^"']*)["']""" % names)
    files = sorted((ROOT / "workflow/scripts").glob("*.py")) \
        + sorted((ROOT / "src/granular1d/paper").glob("*.py"))
    retyped = []
    for path in files:
        text = path.read_text()
        retyped += [f"{path.name}: {m.group(0)}" for m in as_dict.finditer(text)]
        retyped += [f"{path.name}: {m.group(0)}" for m in as_pair.finditer(text)
                    if walls.LABELS[m.group(1)] in m.group(2)]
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
