"""Same results as before: every rigid scene case of config/config.yaml at quick lengths
(fig1, table1_rigid, cooling_rigid, fig4, the onset points) and one run per thermostat
with every rigid observable (and the TC model), run with the engine at a git ref and with
the working one, every array compared with np.array_equal (attrs and counts too; a
CollapseError must match in time, cause and counts).

    python benchmarks/compare_rigid.py [--against 334e0ae] [--replicas 2]
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import gitref  # noqa: E402

from granular1d.engine import observe, rigid  # noqa: E402
from granular1d.pipeline import scenes  # noqa: E402
from granular1d.errors import CollapseError  # noqa: E402
from granular1d.engine.runner import replica_seed  # noqa: E402

TIMINGS = {"loop_wall_s", "wall_time_s"}


def cases(config, replicas):
    """(label, params, observables, seed sequence) of every run to compare."""
    for name, block in config["scenes"].items():
        if block["engine"] != "rigid":
            continue
        for case in block["cases"]:
            for k in range(replicas):
                rep = scenes.replica(config, name, case, k, "quick") if k < scenes.scene(
                    config, name, "quick")["replicas"] else None
                if rep is None:
                    break
                yield (f"{name}/{case}/{k}", rep["params"], rep["observables"],
                       replica_seed(rep["base_seed"], name, case, k))
    onset = config["onset"]
    for N in onset["space"]["quick"]["N"]:
        for tol in onset["space"]["quick"]["collapse_tol"]:
            point = f"N~{N}_collapse_tol~{tol}"
            for k in range(replicas):
                params = {**onset["params"], "N": N, "collapse_tol": tol,
                          "t_end": onset["lengths"]["quick"]["t_end"],
                          "sample_dt": onset["lengths"]["quick"]["t_end"]}
                yield f"onset/{point}/{k}", params, [], replica_seed(config["seed"], "onset",
                                                                    point, k)
    every = list(observe.names("rigid"))
    for thermostat in ("reflecting", "gaussian", "stochastic", "constant", "frequency"):
        params = {"N": 64, "e": 0.01, "t_end": 30.0, "t_eq": 5.0, "sample_dt": 0.25,
                  "thermostat": thermostat, "period": 0.05, "wall_record_max": 500}
        yield f"all_observables/{thermostat}", params, every, np.random.SeedSequence(7)
        yield (f"all_observables_tc/{thermostat}", {**params, "e": 0.05, "collapse": "tc",
                                                     "tc": 1e-4}, every,
               np.random.SeedSequence(8))


def outcome(simulate, params, observables, seed):
    try:
        return simulate(params, observables, np.random.default_rng(seed))
    except Exception as err:  # the old package has its own CollapseError class
        if type(err).__name__ != CollapseError.__name__:
            raise
        return {"collapse": (err.time, err.cause, err.counts)}


def differences(old, new):
    """Names of what differs between two results (empty: identical)."""
    if "collapse" in old or "collapse" in new:
        return [] if old.get("collapse") == new.get("collapse") else ["collapse"]
    bad = [f"series.{k}" for k in old["series"] if k not in new["series"]
           or not np.array_equal(old["series"][k], new["series"][k])]
    bad += [f"series.{k} (new)" for k in new["series"] if k not in old["series"]]
    bad += [] if old["counts"] == new["counts"] else ["counts"]
    a_old = {k: v for k, v in old["attrs"].items() if k not in TIMINGS}
    a_new = {k: v for k, v in new["attrs"].items() if k not in TIMINGS}
    bad += [] if a_old == a_new else ["attrs"]
    return bad


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--against", default="334e0ae", help="git ref of the old engine")
    parser.add_argument("--replicas", type=int, default=2, help="replicas per case")
    args = parser.parse_args()
    old = gitref.engine_at(args.against, "rigid")
    config = scenes.load_config(Path(__file__).resolve().parents[1] / "config" / "config.yaml")
    failed = n = 0
    for label, params, observables, seed in cases(config, args.replicas):
        # the working engine first: numba's cache of the loop compiled first in a process
        # can name the other package's State type (same fields), and the old package is
        # importable only here
        b = outcome(rigid.simulate, params, observables, seed)
        a = outcome(old.simulate, params, observables, seed)
        bad = differences(a, b)
        n += 1
        failed += bool(bad)
        what = ("collapse at t = %.6g" % a["collapse"][0] if "collapse" in a else
                f"{a['counts']['collisions']} collisions, {len(a['series'])} series")
        print(f"{'DIFFERS' if bad else 'same   '} {label:40s} {what} {' '.join(bad)}",
              flush=True)
    print(f"{n - failed}/{n} runs bit-identical to {args.against}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
