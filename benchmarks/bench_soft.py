"""Soft engine speed: ns per particle-step (gamma = 0.001, stochastic wall), compile time.

    python benchmarks/bench.py --engine soft [--json]

Cases: N = 100 and N = 1000 at rho = 0.83 (Table I density, many contacts) and rho = 0.2
(Fig. 5 density). ns_per_unit is the compiled time loop's wall time over N * n_steps (the
best of 3 repeats, temperature recorded every 100 steps). Compile time is measured in fresh
subprocesses: once with an empty numba cache (cold compile) and once with the cache warm
(the per-job overhead a pipeline job pays: import + cache load + first call).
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


def ns_per_particle_step(N, rho, repeats=3):
    n_steps = int(PARTICLE_STEPS / N)
    params = {"N": N, "rho": rho, "gamma": 0.001, "T0": 1.0, "thermostat": "stochastic",
              "n_steps": n_steps, "sample_every": 100}
    best = np.inf
    for k in range(repeats):
        out = soft.simulate(params, ["temperature"], np.random.default_rng(k))
        best = min(best, out["attrs"]["ns_per_particle_step"])
    return best


def rows():
    """Rows of {"engine", "N", "case", "ns_per_unit", "unit"} (see benchmarks/bench.py)."""
    soft.warmup()
    records = []
    for N in (100, 1000):
        for rho in (0.83, 0.2):
            records.append({"engine": "soft", "N": N,
                            "case": f"stochastic gamma=0.001 rho={rho}",
                            "ns_per_unit": ns_per_particle_step(N, rho),
                            "unit": "particle-step"})
    cold, warm = compile_times()
    records.append({"engine": "soft", "N": 4, "case": "compile (empty cache)",
                    "ns_per_unit": cold * 1e9, "unit": "run"})
    records.append({"engine": "soft", "N": 4, "case": "load from cache",
                    "ns_per_unit": warm * 1e9, "unit": "run"})
    return records
