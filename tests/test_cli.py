"""The CLI: one run, the parameter list, a file's contents; exit codes 0 / 1 / 2 / 3 and
one clear line, never a traceback, for a user's mistake."""
import re
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

from granular1d import cli
from granular1d.engine import soft
from granular1d.engine.runner import run_case
from granular1d.engine.store import read_run

ROOT = Path(__file__).resolve().parents[1]
RIGID = ["--set", "N=20", "t_end=5", "sample_dt=0.5"]


def run(capsys, *argv):
    """(exit code, stdout, stderr) of the CLI in this process."""
    try:
        code = cli.main(list(argv))
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_run_writes_a_run_file(tmp_path):
    out = tmp_path / "r.h5"
    done = subprocess.run([sys.executable, "-m", "granular1d", "run", "rigid", str(out), *RIGID,
                           "--seed", "3"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    series, attrs, params_ = read_run(out)
    assert params_["N"] == 20 and attrs["base_seed"] == 3 and series["T"].size == 11
    assert "start rigid run" in done.stderr and "done in" in done.stderr


def test_cli_bad_parameter_is_one_clear_line(tmp_path):
    done = subprocess.run([sys.executable, "-m", "granular1d", "run", "rigid",
                           str(tmp_path / "r.h5"), "--set", "N=1", "t_end=5", "sample_dt=1"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert done.stderr.strip() == ("granular1d: N = 1: outside the allowed range [2, inf)")
    assert not (tmp_path / "r.h5").exists()


@pytest.mark.parametrize("argv, message", [
    (["--seed", "-1"], "argument --seed: seed = -1: allowed range [0, 2**64 - 1]"),
    (["--replica", "-1"], "argument --replica: replica = -1: allowed range [0, inf)"),
    (["--seed", "x"], "argument --seed: seed = 'x': must be an integer"),
    (["--set", "N"], "granular1d: --set 'N': expected KEY=VALUE"),
    (["--set", "N=1000000000"], "granular1d: N = 1000000000: the run needs about 128 GB"),
    (["--set", "N=100000", "t_end=5000"], "granular1d: N = 100000, t_end: about 2.82e+13 "
                                           "collisions"),
    (["--fidelity", "quick"], "granular1d: --fidelity: only with --scene"),
])
def test_bad_input_exits_2_naming_the_key(capsys, tmp_path, argv, message):
    code, _, err = run(capsys, "run", "rigid", str(tmp_path / "r.h5"), *RIGID, *argv)
    assert code == 2 and message in err and "Traceback" not in err
    assert not (tmp_path / "r.h5").exists()


def test_soft_T0_zero_is_refused_as_the_schema_does(capsys, tmp_path):
    code, _, err = run(capsys, "run", "soft", str(tmp_path / "s.h5"), "--set", "N=20",
                       "rho=0.5", "gamma=0", "T0=0", "thermostat=gaussian", "n_steps=100")
    assert code == 2 and err.strip() == "granular1d: T0 = 0: outside the allowed range (0.0, inf)"


def test_unwritable_output_fails_before_the_run(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    code, out, err = run(capsys, "run", "rigid", str(blocker / "r.h5"), *RIGID)
    assert code == 2 and err.startswith(f"granular1d: out {blocker / 'r.h5'}: cannot write there")
    assert "start" not in err  # refused before any work


def test_numerical_failure_exits_3_with_cause_and_fix(capsys, tmp_path, monkeypatch):
    args = ("run", "soft", str(tmp_path / "s.h5"), "--quiet", "--set", "N=20", "rho=0.83",
            "gamma=0", "T0=200", "thermostat=gaussian", "n_steps=10000")
    code, _, err = run(capsys, *args)  # known in advance: refused before any work
    assert code == 2 and "h = 0.002: too large for the WCA core at T = 200" in err
    monkeypatch.setattr(soft, "preflight", lambda q: None)  # what only the run can find
    code, _, err = run(capsys, *args)
    assert code == 3 and "the collision is too hard for h = 0.002" in err
    assert re.search(r"try h <= [0-9.]+", err) and not (tmp_path / "s.h5").exists()


def test_internal_error_exits_1_with_the_traceback(capsys, tmp_path, monkeypatch):
    def broken(*args, **kwargs):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(cli, "run_case", broken)
    code, _, err = run(capsys, "run", "rigid", str(tmp_path / "r.h5"), "--quiet", *RIGID)
    assert code == 1 and "Traceback" in err and "internal error" in err


@pytest.mark.parametrize("engine", ["rigid", "soft"])
def test_params_lists_every_parameter_with_range_default_and_unit(capsys, engine):
    numeric, choices, observables = cli.TABLES[engine]
    code, out, _ = run(capsys, "params", engine)
    assert code == 0
    rows = {line.split()[0]: line for line in out.splitlines() if line.startswith("  ")}
    for key in list(numeric) + list(choices) + list(observables):
        assert key in rows, key
    assert re.search(r"t_end +(required|0) +[\[(]0, inf\) +(L|sigma) sqrt", rows["t_end"])
    assert "number of particles" in rows["N"]


def test_run_help_documents_every_option_and_the_parameters(capsys):
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices
    for name, command in sub.items():
        for action in command._actions:
            assert action.help, f"{name} {action.dest}: no help"
    with pytest.raises(SystemExit):
        cli.main(["run", "--help"])
    out = capsys.readouterr().out
    assert "hist_vmax" in out and "wall_particle_nh" in out and "boundary_energy" in out


def test_docstring_example_runs(capsys, tmp_path):
    """The first usage line of the module docstring, as printed by --help, works."""
    example = cli.__doc__.split("Examples:")[1].strip().replace("\\\n", " ").splitlines()[0]
    argv = example.split()[1:]
    argv[2] = str(tmp_path / "out.h5")
    code, out, _ = run(capsys, *argv)
    assert code == 0 and "wrote" in out


def test_version(capsys):
    code, out, _ = run(capsys, "--version")
    assert code == 0 and re.match(r"granular1d 0\.\d+\.\d+ \(git ", out)


def test_show_prints_parameters_provenance_and_recordings(capsys, tmp_path):
    path = tmp_path / "r.h5"
    run_case(engine="rigid", run_params={"N": 20, "t_end": 5.0, "sample_dt": 0.5},
             observables=["temperature", "com"], base_seed=4, scene_name="s", case="c",
             replica=2, out=path)
    code, out, _ = run(capsys, "show", str(path))
    assert code == 0 and "checksums ok" in out
    for text in ("replica                  2", "base_seed                4", "git_commit",
                 "package_version", "collisions", "t_end                    5.0",
                 "com                (11,)", "[L sqrt(m / kB T_wall)] time of each sample"):
        assert text in out, text
    with h5py.File(path, "r+") as f:
        f["series/T"][0] = 9.0
    code, _, err = run(capsys, "show", str(path))
    assert code == 2 and err.startswith(f"granular1d: {path}: series/T: checksum mismatch")


def test_artifacts_lists_the_registry(capsys, monkeypatch):
    """`granular1d artifacts` (what the README points to for the artifact list): every
    entry of workflow/artifacts.yaml in its order, what it shows, each output once."""
    registry = yaml.safe_load((ROOT / "workflow/artifacts.yaml").read_text())
    monkeypatch.chdir(ROOT)  # the default registry path is the repository's
    code, out, _ = run(capsys, "artifacts")
    assert code == 0
    listed, outputs = {}, None
    for line in out.splitlines():
        if line.startswith(" "):
            outputs.append(line.strip())
        else:
            name, shows = line.split(maxsplit=1)
            outputs = []
            listed[name] = {"outputs": outputs, "shows": shows}
    assert list(listed) == list(registry) and listed == registry


def test_artifacts_without_a_registry_exits_2(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "artifacts")
    assert code == 2 and not out
    assert err.startswith("granular1d: --registry workflow/artifacts.yaml: no such file")


def test_scene_replica_is_the_pipeline_replica_of_the_config(capsys, tmp_path):
    """`run --scene` takes parameters, seed and observables from the config (the pipeline
    file itself is compared in tests/test_pipeline.py)."""
    config = tmp_path / "c.yaml"
    config.write_text(
        "seed: 5\nscenes:\n  s:\n    engine: rigid\n    observables: [temperature, com]\n"
        "    params: {N: 20}\n    cases: {g: {thermostat: gaussian}}\n"
        "    lengths:\n      paper: {t_end: 6.0, sample_dt: 0.5, replicas: 3}\n"
        "      quick: {t_end: 4.0, sample_dt: 0.5, replicas: 3}\n")
    out = tmp_path / "cli.h5"
    code, _, err = run(capsys, "run", str(out), "--scene", "s", "--case", "g", "--replica",
                       "2", "--fidelity", "quick", "--config", str(config))
    assert code == 0, err
    ref = tmp_path / "ref.h5"
    run_case(engine="rigid",
             run_params={"N": 20, "thermostat": "gaussian", "t_end": 4.0, "sample_dt": 0.5},
             observables=["temperature", "com"], base_seed=5, scene_name="s", case="g",
             replica=2, out=ref)
    (a, attrs, _), (b, _, _) = read_run(out), read_run(ref)
    assert attrs["fidelity"] == "quick" and attrs["scene"] == "s" and set(a) == {"t", "T", "com"}
    assert all(np.array_equal(a[k], b[k]) for k in a)
    code, _, err = run(capsys, "run", str(out), "--scene", "s", "--case", "x", "--config",
                       str(config))
    assert code == 2 and "case: unknown 'x' of scene s; allowed: g" in err


def test_every_dimension_is_spelt_out_in_the_engines_units():
    """The dimension of every parameter (its row in params.RIGID / params.SOFT) and of
    every dataset (observe.DATASETS) is one granular1d.engine.units spells out in the
    engine's units: one it does not know would be printed as its bare name."""
    from granular1d.engine import observe, units

    for engine, table in units.PARAMETER_TABLES.items():
        dims = {row[4] for row in table.values()}
        dims |= {d.dimension for d in observe.DATASETS.values() if engine in d.engines}
        unknown = [d for d in sorted(dims) if units.unit(engine, d) == d and d not in units.PLAIN]
        assert unknown == [], engine


def test_a_scene_in_segments_is_run_in_the_pipelines_segments(capsys, tmp_path):
    """`run --scene` of a scene whose lengths ask for segments writes the pipeline's layout:
    the per-segment series and the same sample times, bit for bit, as the pipeline's file
    (the simulate rule: run_case with the scene's segments), which the pipeline's checks
    accept; a one-segment file at that path is refused."""
    from granular1d.pipeline import collect, scenes

    text = ("seed: 3\nscenes:\n  s:\n    engine: soft\n    observables: [temperature, "
            "profiles]\n    params: {N: 10, rho: 0.5, gamma: 0.1, T0: 1.0}\n"
            "    cases: {st: {thermostat: stochastic}}\n    lengths:\n"
            "      paper: {n_steps: 4000, sample_every: 100, replicas: 1, segments: 4}\n"
            "      quick: {n_steps: 4000, sample_every: 100, replicas: 1, segments: 4}\n")
    (tmp_path / "c.yaml").write_text(text)
    config = scenes.load_config(tmp_path / "c.yaml")
    cli_file = tmp_path / "quick" / "runs" / "s" / "st" / "seed0.h5"
    code, _, err = run(capsys, "run", str(cli_file), "--scene", "s", "--case", "st",
                       "--fidelity", "quick", "--config", str(tmp_path / "c.yaml"))
    assert code == 0, err
    rep = scenes.replica(config, "s", "st", 0, "quick")
    ref = tmp_path / "ref.h5"
    spec = dict(engine=rep["engine"], run_params=rep["params"], observables=rep["observables"],
                base_seed=rep["base_seed"], scene_name="s", case="st", replica=0,
                extra_attrs={"fidelity": "quick"})
    run_case(**spec, out=ref, segments=rep["segments"], log=print)
    (a, attrs, _), (b, _, _) = read_run(cli_file), read_run(ref)
    assert set(a) == set(b) and "segment_profile_counts" in a and attrs["segments"] == 4
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert list(collect.runs_by_case([cli_file], config)) == ["st"]
    run_case(**spec, out=cli_file)  # one segment: another layout
    with pytest.raises(OSError, match="attribute segments = 1 but the config gives 4"):
        collect.runs_by_case([cli_file], config)


@pytest.mark.parametrize("engine,params", [
    ("rigid", ["N=1000", "t_end=100000.0", "sample_dt=1.0"]),
    ("soft", ["N=1000", "rho=0.5", "gamma=0", "T0=1", "n_steps=1000000000",
              "sample_every=1000"]),
])
def test_ctrl_c_in_the_compiled_loop_exits_130_at_once_with_nothing_written(tmp_path, engine,
                                                                             params):
    """SIGINT while the engine's compiled loop runs (hours of work ahead) ends the process
    within seconds with the shell's 130 (128 + SIGINT), no run file and no partial one."""
    import signal
    import time

    out = tmp_path / "r.h5"
    # the kernels are loaded first
    script = ("import sys; from granular1d import cli; from granular1d.engine import rigid, soft;"
              "rigid.simulate({'N': 5, 't_end': 1.0, 'sample_dt': 0.5}, ['temperature'],"
              " __import__('numpy').random.default_rng(0));"
              "soft.simulate({'N': 5, 'rho': 0.5, 'gamma': 0.0, 'T0': 1.0, 'n_steps': 10,"
              " 'sample_every': 5, 'thermostat': 'reflecting'},"
              " ['temperature'], __import__('numpy').random.default_rng(0));"
              "print('loaded', file=sys.stderr, flush=True); sys.exit(cli.main())")
    proc = subprocess.Popen([sys.executable, "-c", script, "run", engine, str(out), "--set",
                             *params, "thermostat=stochastic", "--force"],
                            stderr=subprocess.PIPE, text=True,
                            # as from a terminal: a job started in the background by a
                            # script inherits SIGINT ignored, and Python then keeps it so
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    lines = []
    for line in proc.stderr:
        lines.append(line)
        if line.startswith(("  work:", "granular1d:")):  # the last line before the run
            break
    assert lines[-1].startswith("  work:"), "".join(lines)
    time.sleep(2.0)  # into the compiled loop (the kernels are in memory already)
    proc.send_signal(signal.SIGINT)
    sent = time.monotonic()
    code = proc.wait(timeout=60)
    assert code in (130, -signal.SIGINT), (code, proc.stderr.read())
    assert time.monotonic() - sent < 10
    assert list(tmp_path.iterdir()) == []
