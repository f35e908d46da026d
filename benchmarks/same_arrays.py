"""Bit-identity of the soft engine against its code at a git ref (a check script, not a test).

    python benchmarks/same_arrays.py [--against 334e0ae] [--budget 2e7] [--mode auto]

Runs every soft scene case of config/config.yaml (replica 0 of the quick lengths, cut to
about `--budget` particle-steps) and a few extra cases (all observables, plain wall
reflection, other dissipation exponents, a lattice start with pairs in contact, a
wall-particle run continued over 4 segments) with the engine at `--against` and the
working copy's, from the same seed, and compares every series array, count, attribute
(timings aside) and the final state with np.array_equal / ==. Prints one line per case
and exits 1 on any difference. `--mode` forces the working copy's step to the chains in
contact (`chains`) or the whole line (`line`) at every step instead of its switch between
the two (soft.DENSE).
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import gitref  # noqa: E402
from granular1d.pipeline import scenes  # noqa: E402
from granular1d.engine import soft  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TIMINGS = {"wall_time_s", "ns_per_particle_step"}
ALL = list(soft.OBSERVABLES)


def shortened(p, budget):
    """The run cut to about `budget` particle-steps (same sampling)."""
    p = dict(p)
    if p.get("h_mode") == "adaptive" or "t_end" in p:
        h = p.get("h", 0.002)
        t_end = min(p["t_end"], max(budget / p["N"] * h, 3 * p["sample_dt"]))
        n = max(3, math.floor(t_end / p["sample_dt"]))
        p["t_end"] = n * p["sample_dt"]
        if p.get("t_eq", 0.0) >= p["t_end"]:
            p["t_eq"] = p["sample_dt"] * (n // 2)
        return p
    every = p.get("sample_every", 100)
    n = max(3 * every, int(budget / p["N"]) // every * every)
    if n < p["n_steps"]:
        p["n_steps"] = n
        if p.get("eq_steps", 0) >= n:
            p["eq_steps"] = n // 2 // every * every
    return p


def cases(budget):
    config = scenes.load_config(ROOT / "config" / "config.yaml")
    for name, block in config["scenes"].items():
        if block["engine"] != "soft":
            continue
        for case in block["cases"]:
            r = scenes.replica(config, name, case, 0, "quick")
            yield f"{name}/{case}", shortened(r["params"], budget), r["observables"], 1
    base = {"N": 200, "rho": 0.6, "gamma": 0.05, "T0": 1.0, "T_wall": 1.5, "n_steps": 20000,
            "sample_every": 50, "eq_steps": 5000}
    for kind in ("reflecting", "gaussian", "stochastic", "constant", "frequency",
                 "wall_particle_nh"):
        yield f"all observables/{kind}", dict(base, thermostat=kind, period_steps=7), ALL, 1
    yield "dense rho 1 (auto switch)", dict(base, rho=1.0, thermostat="stochastic"), ALL, 1
    # pairs in contact at the lattice start (the stability table's rho = 0.9): its half kick
    yield "start in contact rho 0.9", dict(base, rho=0.9, thermostat="reflecting"), ALL, 1
    yield "plain reflection", dict(base, thermostat="stochastic", wall_reflection="plain"), ALL, 1
    for p in (1.0, 1.5, 0.7):
        yield f"dis_exponent {p}", dict(base, thermostat="gaussian", dis_exponent=p), ALL, 1
    adaptive = {k: base[k] for k in ("N", "rho", "gamma", "T_wall")}
    yield ("adaptive, all observables", dict(adaptive, thermostat="stochastic", T0=3.0,
           h_mode="adaptive", t_end=60.0, sample_dt=0.5, t_eq=10.0), ALL, 1)
    yield ("adaptive x3 segments", dict(adaptive, thermostat="reflecting", T0=3.0,
           h_mode="adaptive", t_end=20.0, sample_dt=0.5), ALL, 3)
    yield "segments x4 wall particle", dict(base, thermostat="wall_particle_nh",
                                             eq_steps=0), ALL, 4


def _state(st):
    """The final state as a dict (refs before soft.State returned one)."""
    if isinstance(st, dict):
        return {"x": st["x"], "v_half": st["v_half"], "wall": st["wall"], "t": st["t"]}
    return {"x": st.x, "v_half": st.v_half, "wall": np.array([st.x_w, st.p_w, st.zeta]),
            "t": st.t}


def differences(a, b):
    """Keys of two results whose values differ (series, counts, attrs, final state)."""
    bad = []
    for part in ("series", "counts", "attrs"):
        keys = set(a[part]) | set(b[part])
        for k in sorted(keys - TIMINGS):
            va, vb = a[part].get(k), b[part].get(k)
            same = (np.array_equal(va, vb) if isinstance(va, np.ndarray)
                    else va == vb)
            if not same:
                bad.append(f"{part}.{k}")
    for k in ("x", "v_half", "wall", "t"):
        if not np.array_equal(a["state"][k], b["state"][k]):
            bad.append(f"state.{k}")
    return bad


def run_pair(old, params, obs, n_seg):
    """(old results, new results) of n_seg consecutive segments from seed 0."""
    p = dict(params)
    if n_seg > 1 and "t_end" in p:
        p["t_end"] /= n_seg
    elif n_seg > 1:
        p["n_steps"] //= n_seg
    out = []
    for engine in (old, soft):
        rng, state, res = np.random.default_rng(0), None, []
        for _ in range(n_seg):
            r = engine.simulate(p, obs, rng, state=state, return_state=True)
            state = r["state"]
            r["state"] = _state(state)
            res.append(r)
        out.append(res)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--against", default="334e0ae", help="git ref of the old engine")
    ap.add_argument("--budget", type=float, default=2e7, help="particle-steps per case")
    ap.add_argument("--mode", choices=("auto", "chains", "line"), default="auto")
    a = ap.parse_args()
    soft.DENSE = {"auto": soft.DENSE, "chains": math.inf, "line": -1.0}[a.mode]
    old = gitref.engine_at(a.against, "soft")
    failed = 0
    for label, params, obs, n_seg in cases(a.budget):
        olds, news = run_pair(old, params, obs, n_seg)
        bad = sorted({d for ro, rn in zip(olds, news) for d in differences(ro, rn)})
        n_arrays = sum(len(r["series"]) for r in news)
        steps = sum(r["counts"]["n_steps"] for r in news)
        print(f"{label:40s} {steps:8d} steps, {n_arrays:3d} arrays: "
              f"{'identical' if not bad else 'DIFFER: ' + ', '.join(bad)}", flush=True)
        failed += bool(bad)
    print(f"{failed} case(s) differ" if failed else "all identical")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
