"""Bad input never passes silently (issue 22, items 2-4 and 7-10): one case per row, each
with the exit code it gets and a fragment of its message, before any work.

Pipeline cases run the Snakefile's parse-time checks in this process (`parse`:
granular1d.pipeline.configcheck around the schema, as the Snakefile calls them; Snakemake exits 1
on any of them); three `snakemake -n` runs check that the real command line agrees. CLI
cases call granular1d.cli.main in this process. The README's "Exit codes" paragraph says
what each class of input gets.
"""
import copy
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from granular1d import cli
from granular1d.pipeline import configcheck, yamlfile
from granular1d.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = str(ROOT / "workflow/schemas/config.schema.yaml")
CONFIG_TEXT = (ROOT / "config/config.yaml").read_text()
# what Snakemake's loader gives (YAML 1.1: 5e1 a string), with the quick profile's fidelity
CONFIG = {**yaml.safe_load(CONFIG_TEXT), "fidelity": "quick"}
PIPELINE_ERROR = 1  # Snakemake's exit code for a WorkflowError raised while parsing


def parse(config, files=()):
    """(exit code, message) of the Snakefile's checks of `config` (changed in place)."""
    try:
        configcheck.prepare(config, files)
        validate(config, SCHEMA)
        configcheck.check(config)
    except (ConfigError, WorkflowError) as err:
        return PIPELINE_ERROR, str(err)
    return 0, ""


def edited(path, value):
    """A copy of CONFIG with the key at `path` (dotted; a trailing [i] an item) set to
    `value`, or deleted when value is DELETE."""
    config = copy.deepcopy(CONFIG)
    *parents, last = path.split(".")
    node = config
    for key in parents:
        node = node[key]
    index = None
    if last.endswith("]"):
        last, index = last[:-1].split("[")
    if value is DELETE:
        del node[last]
    elif index is None:
        node[last] = value
    else:
        node[last][int(index)] = value
    return config


DELETE = object()
FIT = "scenes.cooling_soft.fit"
# the onset sweep at e = 0 with a point at N = 1e5 (the case)
ONSET_ELASTIC_1E5 = {**CONFIG["onset"], "params": {**CONFIG["onset"]["params"], "e": 0.0},
                     "space": {"paper": {"N": [100], "collapse_tol": [1e-9]},
                               "quick": {"N": [100, 100000], "collapse_tol": [1e-9]}}}

# (case, config path, value, exit code, message fragment); exit 0: accepted
CONFIG_CASES = [
    # 2: a config without any fidelity (config.yaml sets paper, each profile its own)
    ("2 no fidelity anywhere", "fidelity", DELETE, 1, "fidelity: not set"),
    # 4: ranges
    ("4 window_grid entry reversed", f"{FIT}.window_grid_gamma_t[1]", [10, 3], 1,
     "scenes.cooling_soft.fit.window_grid_gamma_t[1] = [10, 3]: must be [start, end] with "
     "start < end"),
    ("4 window_gamma_t reversed", f"{FIT}.quick.window_gamma_t", [10.0, 3.0], 1,
     "scenes.cooling_soft.fit.quick (case rho0.2_gamma0.001): window_gamma_t = [10.0, 3.0]: "
     "needs 0 <= start < end"),
    ("4 fig6_x_range reversed", "scenes.fig5.fit.fig6_x_range", [0.5, 0.0], 1,
     "scenes.fig5.fit.fig6_x_range = [0.5, 0.0]: must be [start, end] with start < end"),
    ("4 haff_window NaN", "scenes.cooling_rigid.fit.haff_window", math.nan, 1,
     "scenes.cooling_rigid.fit.haff_window = nan: must be a finite number"),
    ("4 late_window inf", "scenes.cooling_rigid.fit.late_window", math.inf, 1,
     "late_window = inf: must be a finite number"),
    ("4 observables empty", "scenes.fig1.observables", [], 1, "[] should be non-empty"),
    ("4 observables without T", "scenes.fig1.observables", ["com"], 1,
     "scenes.fig1.observables = ['com']: must include 'temperature'"),
    ("4 expect names no case", "scenes.cooling_rigid.expect.quick.N400", {"alpha": 2.0}, 1,
     "scenes.cooling_rigid.expect.quick.N400: no such case"),
    # 7: size limits
    ("7 replicas 10000", "scenes.fig1.lengths.quick.replicas", 10000, 1,
     "10000 is greater than the maximum of 1000"),
    ("7 onset replicas 10000", "onset.lengths.quick.replicas", 10000, 1,
     "10000 is greater than the maximum of 1000"),
    ("7 onset point over the cost bound", "onset", ONSET_ELASTIC_1E5, 1,  # the 5.6e13
     "onset (quick, {'N': 100000, 'collapse_tol': 1e-09}): N = 100000, t_end: about 5.64e+13 "
     "collisions"),
    # 8
    ("8 seed 2**64", "seed", 2**64, 1,
     "seed = 18446744073709551616: must be an integer in [0, 2**64 - 1]"),
    ("8 replicas 2.0 works", "scenes.fig1.lengths.quick.replicas", 2.0, 0, ""),
    ("8 replicas 2.5", "scenes.fig1.lengths.quick.replicas", 2.5, 1,
     "scenes.fig1.lengths.quick.replicas = 2.5: must be an integer"),
    ("8 stability block removed", "stability", DELETE, 1,
     "stability: block missing or not a mapping; rule stability and the report needs it"),
    ("8 onset block removed", "onset", DELETE, 1, "onset: block missing or not a mapping"),
    ("8 t_end 1e12", "scenes.fig1.lengths.quick.t_end", 1e12, 1,
     "scenes.fig1.cases.gaussian (quick): t_end / sample_dt: about 1e+13 samples need"),
    ("8 t_end 5e1 works", "scenes.fig1.lengths.quick.t_end", "5e1", 0, ""),
    ("8 N 1e2 works", "scenes.fig1.params.N", "1e2", 0, ""),
    ("8 N 1.005e2", "scenes.fig1.params.N", 100.5, 1,
     "scenes.fig1.params.N = 100.5: must be an integer"),
]


@pytest.mark.parametrize("case, path, value, code, fragment", CONFIG_CASES,
                         ids=[c[0] for c in CONFIG_CASES])
def test_config_case(case, path, value, code, fragment):
    config = edited(path, value)
    got, message = parse(config)
    assert (got, fragment in message) == (code, True), message
    if case.endswith("works"):  # read as the number a physicist meant, ints kept ints
        node = config
        for key in path.split("."):
            node = node[key]
        assert node == {"replicas": 2, "t_end": 50.0, "N": 100}[key]
        assert type(node) is (float if key == "t_end" else int)


# 3: a key given twice, in config.yaml (or a --configfile) and config/paper.yaml
DUPLICATES = [
    ("3 a param twice", "config.yaml", ("params: {N: 100, L: 1.0, e: 0.0, T0: 1.0, T_wall: 1.0, "
                                        "init: random}", "params: {N: 100, L: 1.0, e: 0.0, T0: "
                                        "1.0, T_wall: 1.0, init: random, N: 7}"),
     "key 'N' given twice (line 17 column 14 and line 17 column 74)"),
    ("3 a scene twice", "config.yaml", ("  table1_rigid:\n", "  fig1: {}\n  table1_rigid:\n"),
     "key 'fig1' given twice (line 14 column 3 and line 27 column 3)"),
    ("3 paper.yaml number twice", "paper.yaml", ("table1:\n", "table1:\n  rigid: {}\n"),
     "key 'rigid' given twice"),
]


@pytest.mark.parametrize("case, name, edit, fragment", DUPLICATES, ids=[c[0] for c in DUPLICATES])
def test_duplicate_key(tmp_path, case, name, edit, fragment):
    text = (ROOT / "config" / name).read_text()
    assert text.count(edit[0]) >= 1
    path = tmp_path / name
    path.write_text(text.replace(edit[0], edit[1], 1))
    if name == "config.yaml":  # the Snakefile rereads every config file Snakemake read
        code, message = parse({**yaml.safe_load(path.read_text()), "fidelity": "quick"}, [path])
    else:  # workflow/rules/common.smk reads paper.yaml with granular1d.pipeline.yamlfile
        with pytest.raises(ConfigError) as err:
            yamlfile.load(path)
        code, message = PIPELINE_ERROR, str(err.value)
    assert code == PIPELINE_ERROR and fragment in message and str(path) in message, message


def test_yaml_reads_numbers_as_physicists_write_them():
    assert yamlfile.loads("[5e1, 1e-7, 1E9, -2e+3, 1.0e-7, 100, 1e, x1e5]") == [
        50.0, 1e-7, 1e9, -2000.0, 1e-7, 100, "1e", "x1e5"]


# CLI: `granular1d ...` in this process
BASE = ["--set", "N=20", "t_end=5", "sample_dt=0.5"]
SOFT = ["--set", "N=20", "rho=0.5", "gamma=0", "T0=1", "thermostat=reflecting",
        "n_steps=100"]
CLI_CASES = [
    ("8 N=.nan", ["run", "rigid", "{out}", *BASE, "N=.nan"], 2,
     "granular1d: N = nan: outside the allowed range [2, inf) (not a finite number)"),
    ("8 N=.inf", ["run", "rigid", "{out}", *BASE, "N=.inf"], 2,
     "granular1d: N = inf: outside the allowed range [2, inf) (not a finite number)"),
    ("8 n_steps=.nan", ["run", "soft", "{out}", *SOFT, "n_steps=.nan"], 2,
     "granular1d: n_steps = nan: outside the allowed range [1, inf) (not a finite number)"),
    ("8 seed 2**64", ["run", "rigid", "{out}", *BASE, "--seed", str(2**64)], 2,
     "argument --seed: seed = 18446744073709551616: allowed range [0, 2**64 - 1]"),
    ("8 N=1e9 read, refused for memory", ["run", "rigid", "{out}", *BASE, "N=1e9"], 2,
     "granular1d: N = 1000000000: the run needs about 128 GB"),
    ("8 t_end=1e12 refused for its samples", ["run", "rigid", "{out}", *BASE, "t_end=1e12"], 2,
     "granular1d: t_end / sample_dt: about 2e+12 samples need"),
    ("8 t_end=1e12 refused for its work", ["run", "rigid", "{out}", *BASE, "t_end=1e12",
                                           "sample_dt=1e12"], 2,
     "granular1d: N = 20, t_end: about 2.26e+14 collisions"),
    ("8 show a directory", ["show", "{dir}"], 2, "is a directory; give a run file (.h5)"),
    ("3 --config file with a key twice", ["run", "{out}", "--scene", "fig1", "--case",
                                          "gaussian", "--config", "{dup}"], 2,
     "key 'N' given twice"),
]


def cli_run(capsys, argv):
    try:
        code = cli.main(argv)
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("case, argv, code, fragment", CLI_CASES, ids=[c[0] for c in CLI_CASES])
def test_cli_case(capsys, tmp_path, case, argv, code, fragment):
    dup = tmp_path / "dup.yaml"
    dup.write_text(CONFIG_TEXT.replace("init: random}", "init: random, N: 7}", 1))
    out = tmp_path / "r.h5"
    argv = [a.format(out=out, dir=tmp_path, dup=dup) for a in argv]
    got, _, err = cli_run(capsys, argv)
    assert (got, fragment in err, "Traceback" in err) == (code, True, False), err
    assert not out.exists()


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    """A small rigid run written with a number written 1e-7 (item 8: accepted)."""
    out = tmp_path_factory.mktemp("cli") / "r.h5"
    code = cli.main(["run", "rigid", str(out), "--quiet", *BASE, "e=1e-7"])
    assert code == 0 and out.exists()
    return out


def test_cli_accepts_e_1e_minus_7(run_file):
    from granular1d.engine.store import read_run

    assert read_run(run_file)[2]["e"] == 1e-7


def test_cli_refuses_to_overwrite_without_force(capsys, run_file):
    """Item 10: an existing output is refused, naming --force; --force overwrites it."""
    before = run_file.stat().st_mtime_ns
    code, _, err = cli_run(capsys, ["run", "rigid", str(run_file), "--quiet", *BASE])
    assert code == 2 and f"out {run_file}: exists; pass --force to overwrite it" in err
    assert run_file.stat().st_mtime_ns == before
    code, _, err = cli_run(capsys, ["run", "rigid", str(run_file), "--quiet", "--force", *BASE])
    assert code == 0 and run_file.stat().st_mtime_ns != before, err


def test_show_into_a_closed_pipe_exits_quietly(run_file):
    """Item 8: `show f.h5 | head -1`: the reader has gone (here before the first write, so
    the write always fails): exit 141, no BrokenPipeError traceback."""
    proc = subprocess.Popen([sys.executable, "-m", "granular1d", "show", str(run_file)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    proc.stdout.close()
    err = proc.stderr.read()
    assert (proc.wait(timeout=120), err) == (cli.EXIT_BROKEN_PIPE, "")


# The real command line: a few `snakemake -n` runs
def dry_run(*args):
    return subprocess.run([sys.executable, "-m", "snakemake", "-n", *args], cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=600)


def test_snakemake_config_under_a_profile_never_changes_the_fidelity():
    """Item 2, the issue's command: the profile's fidelity survives a --config (it is a
    config file of the profile's, which --config adds to rather than replaces)."""
    out = dry_run("--profile", "profiles/quick", "fig1", "--config", "seed=7", "-p")
    assert out.returncode == 0, out.stdout[-3000:]
    assert "results/quick/" in out.stdout and "results/paper" not in out.stdout, out.stdout


def test_snakemake_configfile_with_a_key_twice(tmp_path):
    """Item 3 through Snakemake (whose own loader keeps the last value)."""
    path = tmp_path / "dup.yaml"
    path.write_text("scenes:\n  fig1:\n    params: {N: 100, N: 7}\n")
    out = dry_run("--profile", "profiles/quick", "fig1", "--configfile", str(path))
    assert out.returncode == PIPELINE_ERROR, out.stdout
    assert f"config: {path}: line 3: key 'N' given twice" in out.stdout


def test_snakemake_reads_5e1_as_a_number(tmp_path):
    """Item 8 through Snakemake: `t_end: 5e1`, `N: 1e2` in a config file run."""
    path = tmp_path / "numbers.yaml"
    path.write_text("scenes:\n  fig1:\n    params: {N: 1e2}\n    lengths:\n"
                    "      quick: {t_end: 5e1, sample_dt: 0.1, replicas: 1}\n")
    out = dry_run("--profile", "profiles/quick", "fig1", "--forceall", "--configfile",
                  str(path))
    assert out.returncode == 0 and "Job stats" in out.stdout, out.stdout[-3000:]


# 9: a checkout under a path with a space
SCRIPT_SNAKEFILE = """\
{patch}
rule all:
    output: "done.txt"
    script: "write.py"
"""


@pytest.mark.parametrize("patched", [True, False])
def test_script_rule_under_a_path_with_a_space(tmp_path, patched):
    """The .venv (so sys.executable) under a folder with a space: a script rule runs with
    the Snakefile's quoting (granular1d.pipeline.snakemake_compat), and fails without it."""
    assert "snakemake_compat.quote_script_interpreter()" in (ROOT / "Snakefile").read_text()
    spaced = tmp_path / "my checkout"
    spaced.mkdir()
    (spaced / ".venv").symlink_to(Path(sys.prefix))
    work = spaced / "wf"
    work.mkdir()
    patch = ("from granular1d.pipeline import snakemake_compat\n"
             "snakemake_compat.quote_script_interpreter()\n") if patched else ""
    (work / "Snakefile").write_text(SCRIPT_SNAKEFILE.format(patch=patch))
    (work / "write.py").write_text("open(snakemake.output[0], 'w').write('ok')\n")
    python = spaced / ".venv" / "bin" / "python"
    env = {k: v for k, v in os.environ.items() if k != "VIRTUAL_ENV"}
    out = subprocess.run([str(python), "-m", "snakemake", "--cores", "1"], cwd=work, env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         timeout=300)
    if patched:
        assert out.returncode == 0 and (work / "done.txt").read_text() == "ok", out.stdout
    else:  # the control: Snakemake's own command line breaks at the space
        assert out.returncode != 0 and f"{tmp_path}/my: No such file" in out.stdout, out.stdout
