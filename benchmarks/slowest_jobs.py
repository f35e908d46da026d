"""The paper profile's slowest simulate jobs with the engine of a git ref and the current one
(a script, not a test): `python benchmarks/slowest_jobs.py --against 334e0ae [--fidelity paper]`.

Each listed case runs once with the pipeline's parameters (one replica, fixed seed, unsegmented),
old engine then new, and prints the process CPU seconds of each and their ratio (the arrays are
the same: same_arrays.py). Both engines are compiled (or loaded from cache) before timing.
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from gitref import engine_at  # noqa: E402
from granular1d.pipeline import scenes  # noqa: E402
from granular1d.engine import soft  # noqa: E402

CASES = [("cooling_soft", "rho0.83_gamma0.001"), ("cooling_soft", "rho0.2_gamma0.001"),
         ("cooling_soft", "rho0.2_gamma0.01"), ("cooling_soft", "rho0.83_gamma0.01"),
         ("fig5", "nh_gamma0.01")]


def cpu_seconds(engine, params, observables, seed):
    start = time.process_time()
    engine.simulate(params, observables, np.random.default_rng(seed))
    return time.process_time() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--against", required=True, help="git ref of the old engine")
    parser.add_argument("--fidelity", default="paper")
    parser.add_argument("--case", action="append", metavar="SCENE/CASE",
                        help="only these (default: the five of CASES)")
    args = parser.parse_args()
    config = scenes.load_config(ROOT / "config/config.yaml")
    old = engine_at(args.against, "soft")
    for name, case in [tuple(c.split("/")) for c in args.case] if args.case else CASES:
        params = scenes.run_params(config, name, case, args.fidelity)
        obs = scenes.observables(config, name)
        warm = {"N": 20, "rho": 0.5, "gamma": 0.0, "T0": 1.0, "thermostat": "reflecting",
                "n_steps": 10, "sample_every": 5}
        for engine in (old, soft):  # compile, or load from the cache, outside the timing
            cpu_seconds(engine, warm, ["temperature"], 0)
        t_old = cpu_seconds(old, params, obs, 1998)
        t_new = cpu_seconds(soft, params, obs, 1998)
        print(f"{name}/{case}: {args.against} {t_old:7.1f} s, now {t_new:7.1f} s, "
              f"old/now {t_old / t_new:.2f}", flush=True)


if __name__ == "__main__":
    main()
