"""Cost of checkpointed segments and of the Fig. 5 recorders, as ratios measured in one run.

    python benchmarks/bench_segments.py [--N 1000] [--steps 400000] [--segments 8]

Soft engine, rho = 0.2, gamma = 0.01, wall particle + NH (the Fig. 5 setting), samples every
500 steps. Times (best of 3): one call recording the temperature only; one call with the
Fig. 5 observables (temperature, energy, profiles, boundary_energy, dissipation); the same
in `--segments` checkpointed segments (granular1d.engine.segments, checkpoints in a temporary
directory). Prints seconds and the ratios to the first.
"""

import argparse
import tempfile
import time

import numpy as np

from granular1d.engine import segments, soft

FIG5 = ["temperature", "energy", "profiles", "boundary_energy", "dissipation"]


def best(fn, repeats=3):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--N", type=int, default=1000)
    ap.add_argument("--steps", type=int, default=400000)
    ap.add_argument("--segments", type=int, default=8)
    a = ap.parse_args()
    p = {"N": a.N, "rho": 0.2, "gamma": 0.01, "T0": 1.0, "thermostat": "wall_particle_nh",
         "n_steps": a.steps, "sample_every": 500}
    soft.warmup()
    plain = best(lambda: soft.simulate(p, ["temperature"], np.random.default_rng(0)))
    fig5 = best(lambda: soft.simulate(p, FIG5, np.random.default_rng(0)))

    def segmented():
        with tempfile.TemporaryDirectory() as d:
            segments.run(soft.simulate, p, FIG5, np.random.default_rng(0), a.segments, d,
                         log=lambda *_: None)

    seg = best(segmented)
    ps = a.N * a.steps
    print(f"N = {a.N}, {a.steps} steps, {a.segments} segments")
    for name, t in (("temperature only", plain), ("Fig. 5 recorders", fig5),
                    (f"Fig. 5 recorders, {a.segments} segments", seg)):
        print(f"{name:36s} {t:8.3f} s  {t * 1e9 / ps:6.2f} ns/particle-step  "
              f"ratio {t / plain:5.3f}")


if __name__ == "__main__":
    main()
