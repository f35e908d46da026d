"""Soft engine speed: ns per particle-step (gamma = 0.001, stochastic wall), compile time.

    python benchmarks/bench.py --engine soft [--against REF] [--contacts] [--json]

Cases: N = 100, 1000 and 10^4 at rho = 0.83 (Table I density, many contacts) and rho = 0.2
(Fig. 5 density). ns_per_unit is the compiled time loop's wall time over N * n_steps (the
best of 3 repeats, temperature recorded every 100 steps). Compile time is measured in fresh
subprocesses: once with an empty numba cache (cold compile) and once with the cache warm
(the per-job overhead a pipeline job pays: import + cache load + first call).

Old against new (`--against REF`, the engine at git REF loaded by gitref.engine_at): the
engine compiled (or loaded) first in a process runs up to several % faster than the same
code loaded second (rho = 0.2 most; see docs/validation.md "Speed"). So every figure is
taken in two fresh processes (`python benchmarks/bench_soft.py REF new-first|old-first`),
one per load order; inside each, old and new run alternately, repeat by repeat, so a change
of the machine's load hits both alike. A row's ns_old and ns_per_unit are each engine's
geometric mean over the two processes, so ratio = ns_old / ns_per_unit (> 1: new is faster)
is the geometric mean of the two processes' own ratios, kept as ratio_new_first and
ratio_old_first. Why the geometric mean: each process's ratio compares the engines under
the same load, and a load-order effect multiplies one order's ratio by some factor and the
other's by its inverse, which cancels whatever its sign; the best over both processes would
cancel it only if the engine loaded first were always the faster one, and would divide
figures taken in different processes.
"""

import json
import os
import subprocess
import sys
import tempfile

import numpy as np

from granular1d.engine import soft

PARTICLE_STEPS = 5e7

_FIRST_CALL = (
    "import time; t = time.perf_counter(); "
    "from granular1d.engine import soft; soft.warmup(); "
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


CASES = [(N, rho) for N in (100, 1000, 10000) for rho in (0.83, 0.2)]
ORDERS = ("new-first", "old-first")


def rows(against=None, contacts=False):
    """Rows of {"engine", "N", "case", "ns_per_unit", "unit"} (see benchmarks/bench.py) and
    the contact table (contact_table; None unless `contacts`). With `against` (a git ref)
    the figures come from the two load orders (module docstring): the case rows gain
    "ns_old", "ratio", "ratio_new_first" and "ratio_old_first", the contact rows "old",
    "old_auto_new_first" and "old_auto_old_first" (old / auto in each process)."""
    if against is None:
        soft.warmup()
        records = [_case_row(N, rho, ns_per_particle_step([soft], case_params(N, rho))[0])
                   for N, rho in CASES]
        table = contact_table() if contacts else None
    else:
        records, table = _both_orders(against, contacts)
    cold, warm = compile_times()
    records.append({"engine": "soft", "N": 4, "case": "compile (empty cache)",
                    "ns_per_unit": cold * 1e9, "unit": "run"})
    records.append({"engine": "soft", "N": 4, "case": "load from cache",
                    "ns_per_unit": warm * 1e9, "unit": "run"})
    return records, table


def _case_row(N, rho, ns):
    return {"engine": "soft", "N": N, "case": f"stochastic gamma=0.001 rho={rho}",
            "ns_per_unit": ns, "unit": "particle-step"}


def _one_order(ref, order, contacts):
    """In this (fresh) process, load the engines in `order` and time new and old alternately:
    {"cases": [[new, old] per CASES], "contacts": contact_table(old) or None}."""
    import gitref

    old = gitref.engine_at(ref, "soft")
    engines = [soft, old] if order == "new-first" else [old, soft]
    for engine in engines:
        engine.warmup()
    cases = [ns_per_particle_step(engines, case_params(N, rho)) for N, rho in CASES]
    if order == "old-first":
        cases = [ns[::-1] for ns in cases]
    table = contact_table(old, old_first=order == "old-first") if contacts else None
    return {"cases": cases, "contacts": table}


def _both_orders(ref, contacts):
    """Case rows and contact table of old (git `ref`) against new from two fresh processes,
    one per load order, combined by geometric means (module docstring)."""
    cmd = [sys.executable, __file__, ref] + (["--contacts"] if contacts else [])
    runs = [json.loads(subprocess.run(cmd + [order], check=True, stdout=subprocess.PIPE,
                                      text=True).stdout.splitlines()[-1])
            for order in ORDERS]
    records = []
    for k, (N, rho) in enumerate(CASES):
        (new_a, old_a), (new_b, old_b) = (run["cases"][k] for run in runs)
        row = _case_row(N, rho, _gmean(new_a, new_b))
        row.update(ns_old=_gmean(old_a, old_b), ratio_new_first=old_a / new_a,
                   ratio_old_first=old_b / new_b)
        row["ratio"] = row["ns_old"] / row["ns_per_unit"]
        records.append(row)
    table = None
    if contacts:
        table = []
        for a, b in zip(*(run["contacts"] for run in runs)):
            row = {key: _gmean(a[key], b[key]) for key in ("old", "chains", "line", "auto")}
            table.append({"rho": a["rho"], "contact": (a["contact"] + b["contact"]) / 2, **row,
                          "old_auto_new_first": a["old"] / a["auto"],
                          "old_auto_old_first": b["old"] / b["auto"]})
    return records, table


def _gmean(a, b):
    return float(np.sqrt(a * b))


def _contact_fraction(engine, params, seed):
    """ns per particle-step and the fraction of neighbour pairs closer than rc at the end."""
    out = engine.simulate(params, ["temperature", "final_state"], np.random.default_rng(seed))
    return (out["attrs"]["ns_per_particle_step"],
            float(np.mean(np.diff(out["series"]["x_final"]) < soft.RC)))


def contact_table(old=None, N=1000, densities=(0.2, 0.4, 0.6, 0.83, 0.95, 1.0), repeats=3,
                  old_first=False):
    """Per-step cost against the fraction of pairs in contact: N = 1000, gamma = 0.001,
    stochastic wall, each density run by the old engine (if given; first in each repeat if
    `old_first`) and the new one in its three modes: chains only (soft.DENSE = inf), whole
    line only (DENSE = -1) and the automatic switch (DENSE as shipped). Rows of {"rho",
    "contact", "old", "chains", "line", "auto"} (ns per particle-step, best of `repeats`,
    taken alternately)."""
    shipped = soft.DENSE
    modes = [("chains", np.inf), ("line", -1.0), ("auto", shipped)]
    if old is not None:
        modes.insert(0 if old_first else len(modes), ("old", None))
    rows = []
    try:
        for rho in densities:
            p = case_params(N, rho, 2e7)
            best = {"old": np.inf, "chains": np.inf, "line": np.inf, "auto": np.inf}
            fractions = []
            for k in range(repeats):
                for mode, dense in modes:
                    if mode == "old":
                        ns = _contact_fraction(old, p, k)[0]
                    else:
                        soft.DENSE = dense
                        ns, frac = _contact_fraction(soft, p, k)
                        fractions.append(frac)
                    best[mode] = min(best[mode], ns)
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


if __name__ == "__main__":  # one load order of _both_orders: bench_soft.py REF ORDER [--contacts]
    ref, order = (a for a in sys.argv[1:] if a != "--contacts")
    if order not in ORDERS:
        sys.exit(f"order must be one of {ORDERS}, not {order!r}")
    print(json.dumps(_one_order(ref, order, "--contacts" in sys.argv)))
