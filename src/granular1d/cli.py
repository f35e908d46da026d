"""One run outside the pipeline:

    python -m granular1d run rigid out.h5 --set N=100 t_end=50 sample_dt=0.1 \
        thermostat=stochastic --observables temperature com --seed 1

Parameters are checked before any work (same ranges as the pipeline); the HDF5 file has
the same layout and provenance as the pipeline's run files.
"""

import argparse
import sys

import yaml

from .errors import ConfigError, SimulationError
from .runner import ENGINES, run_case


def parse_assignments(items):
    """['N=100', 'thermostat=gaussian'] -> {'N': 100, 'thermostat': 'gaussian'} (YAML values)."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE")
        out[key] = yaml.safe_load(value)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granular1d", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run one simulation and write its HDF5 file")
    run.add_argument("engine", choices=ENGINES)
    run.add_argument("out", help="output HDF5 path")
    run.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE")
    run.add_argument("--observables", nargs="*", default=["temperature"])
    run.add_argument("--seed", type=int, default=0, help="base seed")
    run.add_argument("--replica", type=int, default=0)
    args = parser.parse_args(argv)
    try:
        result = run_case(args.engine, parse_assignments(args.set), args.observables,
                          args.seed, "cli", args.engine, args.replica, args.out)
    except (ConfigError, SimulationError) as err:
        print(f"granular1d: {err}", file=sys.stderr)
        return 2
    print(f"wrote {args.out}: {result['counts']}")
    return 0
