"""Rigid engine speed: ns per collision at N = 100, 1000, 10^4, and the compile time.

Cases: elastic and e = 0.005, stochastic wall, T_wall = 1. At e = 0.005 the gas
collapses above N ~ 600 (McNamara & Young), so N >= 1000 runs with the TC model
(tc = 1e-6), which changes the physics of clusters, not the cost of an event.
Each figure is the best of `repeats` runs of about 2e7 collisions on one core, timed in
CPU time of this process (on an idle machine its wall time; on a shared one less
disturbed by the others). With `old` (the rigid module at another commit,
benchmarks/gitref.py) each repeat runs old and new in turn, so both see the same machine
load; the row gains "ns_old" and "ratio" (old / new).
"""

import os
import subprocess
import sys
import tempfile
import time

import numpy as np

CASES = (("elastic", 0.0), ("e=0.005", 0.005))
SIZES = (100, 1000, 10_000)
TARGET_COLLISIONS = 2e7


def _params(N, e, t_end):
    p = {"N": N, "e": e, "thermostat": "stochastic", "t_end": t_end, "sample_dt": t_end}
    if e > 0 and N > 500:
        p.update(collapse="tc", tc=1e-6)
    return p


def ns_per_collision(N, e, repeats=3, engines=None):
    """Best ns per collision of each engine module in `engines` (default: this one)."""
    if engines is None:
        from granular1d.engine import rigid

        engines = [rigid]
    # Collision rate of the elastic gas at T = 1 is about 0.56 N^2 / L per unit time.
    t_end = TARGET_COLLISIONS / (0.56 * N * N)
    if e > 0:
        t_end *= 3  # cooling lowers the rate
    best = [np.inf] * len(engines)
    for seed in range(repeats):
        for k, engine in enumerate(engines):
            rng = np.random.default_rng(seed)
            start = time.process_time()
            r = engine.simulate(_params(N, e, t_end), [], rng)
            elapsed = time.process_time() - start
            best[k] = min(best[k], elapsed / max(r["counts"]["collisions"], 1) * 1e9)
    return best


def compile_seconds():
    """First call in a fresh process with an empty numba cache, and with a warm one."""
    code = ("import time, numpy as np; t = time.perf_counter(); "
            "from granular1d.engine import rigid; "
            "rigid.simulate({'N': 4, 't_end': 1.0, 'sample_dt': 0.5}, ['temperature'], "
            "np.random.default_rng(0)); print(time.perf_counter() - t)")
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        cold = float(subprocess.check_output([sys.executable, "-c", code], env=env))
        warm = float(subprocess.check_output([sys.executable, "-c", code], env=env))
    return cold, warm


def run(old=None):
    """Rows of {"engine", "N", "case", "ns_per_unit", "unit"}; the collision rows gain
    "ns_old" and "ratio" (old / new) when `old` (a rigid module) is given."""
    from granular1d.engine import rigid

    engines = [rigid] + ([old] if old else [])
    cold, warm = compile_seconds()
    rows = [
        {"engine": "rigid", "N": 4, "case": "compile (empty cache)", "ns_per_unit": cold * 1e9,
         "unit": "run"},
        {"engine": "rigid", "N": 4, "case": "load from cache", "ns_per_unit": warm * 1e9,
         "unit": "run"},
    ]
    ns_per_collision(100, 0.0, repeats=1, engines=engines)  # warm up (and compile the old)
    for name, e in CASES:
        for N in SIZES:
            best = ns_per_collision(N, e, engines=engines)
            row = {"engine": "rigid", "N": N, "case": name, "ns_per_unit": best[0],
                   "unit": "collision"}
            if old:
                row.update(ns_old=best[1], ratio=best[1] / best[0])
            rows.append(row)
    return rows
