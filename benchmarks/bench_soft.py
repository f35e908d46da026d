"""Soft engine speed: ns per particle-step (gamma = 0.001, stochastic wall), compile time.

    python benchmarks/bench.py --engine soft [--against REF] [--json]

Cases: N = 100, 1000 and 10^4 at rho = 0.83 (Table I density, many contacts) and rho = 0.2
(Fig. 5 density). ns_per_unit is the compiled time loop's wall time over N * n_steps (the
best of 3 repeats, temperature recorded every 100 steps). With an old engine (`--against`,
loaded by gitref.engine_at) each case runs old and new alternately, repeat by repeat, so a
change of the machine's load hits both columns alike; the row gains "ns_old" and "ratio"
(old / new: > 1 is faster). Compile time is measured in fresh subprocesses: once with an
empty numba cache (cold compile) and once with the cache warm (the per-job overhead a
pipeline job pays: import + cache load + first call).
"""

import os
import subprocess
import sys
import tempfile

import numpy as np

from granular1d import soft

PARTICLE_STEPS = 5e7

_FIRST_CALL = (
    "import time; t = time.perf_counter(); "
    "from granular1d import soft; soft.warmup(); "
    "print(time.perf_counter() - t)"
)


def _first_call_seconds(cache_dir):
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    out = subprocess.run([sys.executable, "-c", _FIRST_CALL], env=env, check=True,
                         capture_output=True, text=True)
    return float(out.stdout.strip().splitlines()[-1])


def compile_times():
    with tempfile.TemporaryDirectory() as d:
        cold = _first_call_seconds(d)
        warm = _first_call_seconds(d)
    return cold, warm


def case_params(N, rho, particle_steps=PARTICLE_STEPS):
    return {"N": N, "rho": rho, "gamma": 0.001, "T0": 1.0, "thermostat": "stochastic",
            "n_steps": int(particle_steps / N), "sample_every": 100}


def ns_per_particle_step(engines, params, repeats=3):
    """Best ns per particle-step of each engine module, repeats taken alternately."""
    best = [np.inf] * len(engines)
    for k in range(repeats):
        for j, engine in enumerate(engines):
            out = engine.simulate(params, ["temperature"], np.random.default_rng(k))
            best[j] = min(best[j], out["attrs"]["ns_per_particle_step"])
    return best


def rows(old=None):
    """Rows of {"engine", "N", "case", "ns_per_unit", "unit"} (see benchmarks/bench.py), with
    "ns_old" and "ratio" when `old` (a soft module) is given."""
    engines = [soft] if old is None else [soft, old]
    for engine in engines:
        engine.warmup()
    records = []
    for N in (100, 1000, 10000):
        for rho in (0.83, 0.2):
            ns = ns_per_particle_step(engines, case_params(N, rho))
            row = {"engine": "soft", "N": N, "case": f"stochastic gamma=0.001 rho={rho}",
                   "ns_per_unit": ns[0], "unit": "particle-step"}
            if old is not None:
                row.update(ns_old=ns[1], ratio=ns[1] / ns[0])
            records.append(row)
    cold, warm = compile_times()
    records.append({"engine": "soft", "N": 4, "case": "compile (empty cache)",
                    "ns_per_unit": cold * 1e9, "unit": "run"})
    records.append({"engine": "soft", "N": 4, "case": "load from cache",
                    "ns_per_unit": warm * 1e9, "unit": "run"})
    return records
