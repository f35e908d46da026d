r"""granular1d: run, list and inspect single simulations outside the pipeline; list the
pipeline's artifacts.

Examples:

  granular1d run rigid out.h5 --set N=100 t_end=50 sample_dt=0.1 thermostat=stochastic \
      --observables temperature com --seed 1
  granular1d run out.h5 --scene table1_rigid --case gaussian --replica 3 --fidelity quick
  granular1d params soft
  granular1d show results/quick/runs/table1_rigid/gaussian/seed3.h5
  granular1d artifacts

`run --scene S --case C --replica K` redoes replica K of that case of the pipeline's
config (config/config.yaml, base seed, fidelity lengths and segments included): the same
arrays as the pipeline's results/{fidelity}/runs/S/C/seedK.h5 (a run in segments keeps
its checkpoints beside the output until it is done, and a rerun resumes). Parameters are
checked before any work (the same ranges as the pipeline's); the HDF5 file has the
pipeline's layout.

Exit codes: 0 done, 2 bad input (the message names the key or file; an existing output
file is bad input unless --force), 3 numerical failure (the message names the cause and a
fix), 130 interrupted (nothing written), 141 the reader of the output left (`| head`),
1 internal error (a bug: please report).
"""

import argparse
import io
import math
import os
import sys
import tempfile
import traceback
from pathlib import Path

from . import __version__
from .engine import cost, observe, progress
from .pipeline import artifacts, scenes, yamlfile
from .engine import params as param_tables
from .engine.params import SEED_MAX
from .errors import ConfigError, RunFileError, SimulationError
from .engine.runner import ENGINES, check_params, check_segments, run_case
from .engine.segments import checkpoint_dir
from .engine.store import git_commit, read_run
from .engine.units import UNIT_SYSTEMS, dataset_attrs, parameter_unit

EXIT_OK, EXIT_INTERNAL, EXIT_BAD_INPUT, EXIT_NUMERICAL = 0, 1, 2, 3
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, what a shell reports for a reader that left

TABLES = {
    "rigid": (param_tables.RIGID, param_tables.RIGID_CHOICES, param_tables.RIGID_OBSERVABLES),
    "soft": (param_tables.SOFT, param_tables.SOFT_CHOICES, param_tables.SOFT_OBSERVABLES),
}


def parse_assignments(items):
    """['N=100', 'thermostat=gaussian'] -> {'N': 100, 'thermostat': 'gaussian'} (YAML values)."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE")
        try:  # 1e-7 and 1e9 read as numbers (YAML 1.2's rule; granular1d.pipeline.yamlfile)
            out[key] = yamlfile.loads(value)
        except ConfigError:
            raise ConfigError(f"{key}: cannot read the value {value!r}") from None
    return out


def _range(lo, hi, lo_open):
    hi_text = "inf)" if hi == math.inf else f"{hi:g}]"
    return f"{'(' if lo_open else '['}{lo:g}, {hi_text}"


def params_text(engine):
    """Every parameter of an engine with its default, range, unit and description, then the
    choices and the observables (what `granular1d params ENGINE` prints)."""
    numeric, choices, observables = TABLES[engine]
    system = ", ".join(f"{dim} {unit}" for dim, unit in UNIT_SYSTEMS[engine].items())
    lines = [f"{engine} engine parameters (m = kB = 1; {system})", "",
             f"  {'name':18s} {'default':>10s}  {'range':14s} {'unit':24s} description"]
    for key, (default, lo, hi, lo_open, _, text) in numeric.items():
        shown = "required" if default is None else f"{default:g}"
        lines.append(f"  {key:18s} {shown:>10s}  {_range(lo, hi, lo_open):14s} "
                     f"{parameter_unit(engine, key):24s} {text}")
    lines += ["", f"  {'choice':18s} {'default':>10s}  allowed values: description"]
    for key, (default, allowed, text) in choices.items():
        shown = "required" if default is None else default
        lines.append(f"  {key:18s} {shown:>10s}  {', '.join(allowed)}: {text}")
    lines += ["", "  observables (--observables; how each is sampled, and the datasets under "
              "/series or the attributes it writes):"]
    for name in observables:
        o = observe.OBSERVABLES[name]
        writes = ", ".join(observe.series_of(name) + observe.attrs_of(name))
        lines.append(f"  {name:18s} {o.meaning} ({o.sampled}) [{writes}]")
    return "\n".join(lines)


def _nonnegative(name, hi=None, hi_text=None):
    """argparse type: an integer in [0, hi] (hi None: no upper bound)."""
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} = {text!r}: must be an integer") from None
        if value < 0 or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(f"{name} = {value}: allowed range "
                                             f"[0, {hi_text or 'inf)'}")
        return value
    return parse


def build_parser():
    parser = argparse.ArgumentParser(prog="granular1d", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    commit = git_commit(Path(__file__).parent)
    parser.add_argument("--version", action="version",
                        version=f"granular1d {__version__} (git {commit})")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    run = sub.add_parser(
        "run", help="run one simulation and write its HDF5 file",
        description="Run one simulation and write its HDF5 file (the pipeline's layout).",
        epilog="\n\n".join(params_text(e) for e in ENGINES),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    run.add_argument("engine", nargs="?", choices=ENGINES,
                     help="engine; optional with --scene (the scene names it)")
    run.add_argument("out", help="output HDF5 file (its folder is created)")
    run.add_argument("--scene", help="redo a pipeline replica: scene of config/config.yaml")
    run.add_argument("--case", help="with --scene: the case (default: the engine's name "
                     "without --scene)")
    run.add_argument("--replica", type=_nonnegative("replica"), default=0,
                     help="replica index K >= 0 (with --scene: a replica of the config, "
                     "seed{K}.h5); it selects the random stream (default 0)")
    run.add_argument("--fidelity", choices=("quick", "paper"),
                     help="with --scene: lengths of which profile (default: the config's "
                     "fidelity if it sets one, else paper)")
    run.add_argument("--config", default="config/config.yaml", metavar="PATH",
                     help="with --scene: the pipeline config (default config/config.yaml)")
    run.add_argument("--set", nargs="+", action="extend", default=[], metavar="KEY=VALUE",
                     help="parameters (YAML values, e.g. N=100 thermostat=gaussian; may be "
                     "repeated, the last value of a key wins); with --scene they override "
                     "the config's and the run is no pipeline replica")
    run.add_argument("--observables", nargs="*", metavar="NAME",
                     help="what to record (default: the scene's, else temperature); "
                     "see the list below")
    run.add_argument("--seed", type=_nonnegative("seed", SEED_MAX, "2**64 - 1]"),
                     help="base seed in [0, 2**64 - 1] (default: the config's with --scene, "
                     "else 0)")
    run.add_argument("--force", action="store_true",
                     help="run even when the cost estimate says hours to days, and "
                     "overwrite an existing output file")
    run.add_argument("--quiet", action="store_true", help="no start and summary lines")

    par = sub.add_parser("params", help="list an engine's parameters, units and observables",
                         description="List every parameter of an engine with its default, "
                         "allowed range, unit and description, and the observables.")
    par.add_argument("engine", choices=ENGINES, help="rigid or soft")

    show = sub.add_parser("show", help="print a run file's parameters, provenance, recordings",
                          description="Print a run file's identity, parameters, provenance, "
                          "counts and recordings (checksums verified).")
    show.add_argument("file", help="a run file (HDF5)")

    arts = sub.add_parser("artifacts", help="list the pipeline's artifacts and their outputs",
                          description="List every artifact of the pipeline (a Snakemake "
                          "target each), what it shows and its outputs under "
                          "results/{fidelity}/, from the artifact registry.")
    arts.add_argument("--registry", default=artifacts.REGISTRY, metavar="PATH",
                      help=f"the registry (default {artifacts.REGISTRY}, from the "
                      "repository's root)")
    return parser


def _check_writable(out, force=False):
    """Fail before any work if the output cannot be written, or exists and `force` is not
    given; ConfigError naming it."""
    out = Path(out)
    if out.is_dir():
        raise ConfigError(f"out {out}: is a directory; give a file name")
    if out.exists() and not force:
        raise ConfigError(f"out {out}: exists; pass --force to overwrite it (a pipeline run "
                          "file: delete it and let Snakemake remake it)")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out.parent):
            pass
    except OSError as err:
        raise ConfigError(f"out {out}: cannot write there ({err.strerror or err})") from None


def _run_spec(args):
    """(engine, params, observables, seed, scene, case, replica, extra attrs, segments) of
    a `run`."""
    overrides = parse_assignments(args.set)
    if args.scene is None:
        for flag in ("case", "fidelity"):
            if getattr(args, flag) is not None:
                raise ConfigError(f"--{flag}: only with --scene")
        if args.engine is None:
            raise ConfigError(f"engine: required without --scene; allowed: {', '.join(ENGINES)}")
        observables = args.observables if args.observables is not None else ["temperature"]
        return (args.engine, overrides, observables, args.seed or 0, "cli",
                args.case or args.engine, args.replica, {}, 1)
    config = scenes.load_config(args.config)
    if args.case is None:
        raise ConfigError("--case: required with --scene; allowed: "
                          f"{', '.join(config['scenes'].get(args.scene, {}).get('cases', []))}")
    fidelity = args.fidelity or config.get("fidelity", "paper")
    rep = scenes.replica(config, args.scene, args.case, args.replica, fidelity)
    if args.engine not in (None, rep["engine"]):
        raise ConfigError(f"engine = {args.engine!r}: scene {args.scene} uses {rep['engine']!r}")
    extra = {"fidelity": fidelity}
    if overrides or args.observables is not None or args.seed is not None:
        extra["cli_overrides"] = {"set": overrides, "observables": args.observables,
                                  "seed": args.seed}
    return (rep["engine"], {**rep["params"], **overrides},
            args.observables if args.observables is not None else rep["observables"],
            rep["base_seed"] if args.seed is None else args.seed, args.scene, args.case,
            args.replica, extra, rep["segments"])


def cmd_run(args):
    engine, run_params, observables, seed, scene, case, replica, extra, segments = \
        _run_spec(args)
    completed = check_params(engine, run_params, observables)
    check_segments(engine, run_params, segments, observables)
    cost.check_cost(engine, completed, force=args.force)
    _check_writable(args.out, force=args.force)
    stream = io.StringIO() if args.quiet else sys.stderr
    started = progress.start(engine, completed, observables, stream, scene=scene, case=case,
                             replica=replica, base_seed=seed, **extra)
    result = run_case(engine=engine, run_params=run_params, observables=observables,
                      base_seed=seed, scene_name=scene, case=case, replica=replica,
                      out=args.out, extra_attrs=extra, segments=segments,
                      log=lambda line: progress.say(line, stream))
    progress.summary(result, started, stream)
    print(f"wrote {args.out}")
    return EXIT_OK


def show_text(path):
    """What `granular1d show FILE` prints."""
    if Path(path).is_dir():
        raise ConfigError(f"file {path}: is a directory; give a run file (.h5), e.g. "
                          f"{Path(path) / 'seed0.h5'}")
    series, attrs, params = read_run(path)
    engine = attrs.get("engine")
    ident = ("engine", "scene", "case", "replica", "fidelity", "base_seed", "spawn_key",
             "observables")
    prov = ("package_version", "git_commit", "created_utc", "wall_s", "python", "numpy",
            "numba", "scipy", "h5py", "machine", "cli_overrides")
    lines = [f"{path}: checksums ok ({len(series)} datasets, fletcher32 and sha256)", "",
             "run:"]
    lines += [f"  {k:24s} {attrs[k]}" for k in ident if k in attrs]
    lines += ["", "parameters:"]
    lines += [f"  {k:24s} {v!s:14s} {parameter_unit(engine, k)}" for k, v in sorted(params.items())]
    lines += ["", "provenance:"]
    lines += [f"  {k:24s} {attrs[k]}" for k in prov if k in attrs]
    lines += ["", "counts:"]
    lines += [f"  {k[6:]:24s} {v}" for k, v in attrs.items() if k.startswith("count_")]
    rest = [k for k in attrs if k not in ident + prov + ("params_json", "complete", "package")
            and k not in ("record_json", "record_sha256", "series_sha256", "format")
            and not k.startswith(("count_", "param_"))]
    lines += ["", "attributes:"] + [f"  {k:24s} {attrs[k]}" for k in rest]
    lines += ["", "recordings (/series):"]
    for name, data in series.items():
        meta = dataset_attrs(engine, name)
        lines.append(f"  {name:18s} {str(data.shape):12s} {str(data.dtype):8s} "
                     f"[{meta['unit']}] {meta['description']}")
    return "\n".join(lines)


def artifacts_text(path):
    """What `granular1d artifacts` prints."""
    if not Path(path).is_file():
        raise ConfigError(f"--registry {path}: no such file (run from the repository's root, "
                          "or name the file)")
    return artifacts.text(artifacts.load(path))


def main(argv=None):
    args = build_parser().parse_args(argv)  # usage errors: argparse exits 2, no traceback
    try:
        if args.command == "params":
            print(params_text(args.engine))
        elif args.command in ("show", "artifacts"):
            print(show_text(args.file) if args.command == "show"
                  else artifacts_text(args.registry))
            sys.stdout.flush()  # a closed pipe fails here, inside the try
        else:
            return cmd_run(args)
        return EXIT_OK
    except (ConfigError, RunFileError) as err:
        print(f"granular1d: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except SimulationError as err:
        print(f"granular1d: numerical failure: {err}", file=sys.stderr)
        return EXIT_NUMERICAL
    except KeyboardInterrupt:
        kept = args.command == "run" and checkpoint_dir(args.out).is_dir()
        print("granular1d: interrupted; " + (f"no run file was written; the finished segments "
                                             f"are in {checkpoint_dir(args.out)}, and the same "
                                             "command resumes" if kept else
                                             "nothing was written"), file=sys.stderr)
        return 130
    except BrokenPipeError:  # `show f.h5 | head -1`: the reader left; no traceback
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # Python's exit flush must not fail again
        return EXIT_BROKEN_PIPE
    except Exception:  # a bug, not a user mistake: keep the traceback for the report
        traceback.print_exc()
        print("granular1d: internal error (a bug; please report it with the lines above)",
              file=sys.stderr)
        return EXIT_INTERNAL
