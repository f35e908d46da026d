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


def _contact_fraction(engine, params, seed):
    """ns per particle-step and the fraction of neighbour pairs closer than rc at the end."""
    out = engine.simulate(params, ["temperature", "final_state"], np.random.default_rng(seed))
    return (out["attrs"]["ns_per_particle_step"],
            float(np.mean(np.diff(out["series"]["x_final"]) < soft.RC)))


def contact_table(old=None, N=1000, densities=(0.2, 0.4, 0.6, 0.83, 0.95, 1.0), repeats=3):
    """Per-step cost against the fraction of pairs in contact: N = 1000, gamma = 0.001,
    stochastic wall, each density run by the old engine (if given) and the new one in its
    three modes: chains only (soft.DENSE = inf), whole line only (DENSE = -1) and the
    automatic switch (DENSE as shipped). Rows of {"rho", "contact", "old", "chains",
    "line", "auto"} (ns per particle-step, best of `repeats`, taken alternately)."""
    shipped = soft.DENSE
    rows = []
    try:
        for rho in densities:
            p = case_params(N, rho, 2e7)
            best = {"old": np.inf, "chains": np.inf, "line": np.inf, "auto": np.inf}
            fractions = []
            for k in range(repeats):
                for mode, dense in (("chains", np.inf), ("line", -1.0), ("auto", shipped)):
                    soft.DENSE = dense
                    ns, frac = _contact_fraction(soft, p, k)
                    best[mode] = min(best[mode], ns)
                    fractions.append(frac)
                if old is not None:
                    best["old"] = min(best["old"], _contact_fraction(old, p, k)[0])
            rows.append({"rho": rho, "contact": float(np.mean(fractions)), **best})
    finally:
        soft.DENSE = shipped
    return rows


def free_flight(N=1000, reps=20000):
    """ns per particle of the free-flight parts of a step at rho = 0.2 (numba loops over the
    same arrays, `reps` times): the contact scan (`soft._contacts`) with its pass of contact
    flags and without (the flags left by the drift), the drift with the next step's flags
    (`soft._drift`), a plain `x += h * v` inside numba, and the same from Python (NumPy)."""
    import time

    import numba

    p = case_params(N, 0.2, 2e6)
    st = soft.simulate(p, [], np.random.default_rng(0), return_state=True)["state"]
    x, v = st.x.copy(), st.v_half.copy()
    w = soft.Work.empty(N)

    @numba.njit
    def scan(x, flags, words, edges, fresh, n):
        s = 0
        for _ in range(n):
            s += soft._contacts(x, False, flags, words, edges, fresh)[0]
        return s

    @numba.njit
    def drift(x, v, h, flags, n):
        for _ in range(n):
            soft._drift(x, v, h, flags)

    @numba.njit
    def plain(x, v, h, n):
        for _ in range(n):
            x += h * v

    def numpy_from_python(x, v, h, n):
        for _ in range(n):
            x += h * v

    out = {}
    for name, fn, args in (("contact flags + scan", scan, (x, w.flags, w.words, w.edges, False)),
                           ("contact scan", scan, (x, w.flags, w.words, w.edges, True)),
                           ("drift + flags", drift, (x.copy(), v, 1e-300, w.flags)),
                           ("x += h * v (numba)", plain, (x.copy(), v, 1e-300)),
                           ("x += h * v (NumPy)", numpy_from_python, (x.copy(), v, 1e-300))):
        fn(*args, 1)
        n = reps if name != "x += h * v (NumPy)" else reps // 10
        best = np.inf
        for _ in range(3):
            t = time.perf_counter()
            fn(*args, n)
            best = min(best, time.perf_counter() - t)
        out[name] = best * 1e9 / (n * N)
    return out
