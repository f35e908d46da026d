"""Instructions per particle-step of the soft engine's time loop, counted by valgrind (a
script, not a test):

    python benchmarks/instructions.py [--against REF] [--cases 100:0.83,1000:0.2] [--jobs 2]

Wall-clock figures on a shared virtual machine scatter by several % from run to run, more
than a 3 % target (bench.py takes the best of repeats in both load orders and still does).
The number of instructions a run executes does not: the same code on the same trajectory
executes the same count, whatever else the machine runs. It is no time (a division costs
more than an add), but a change that adds work to every step shows in it at once.

Method: valgrind's cachegrind (--cache-sim=no) counts every instruction a process executes;
numba's compiled code has no symbols, so it falls in cachegrind's "???" bucket. That bucket
for a run of 1e5 particle-steps is subtracted from the one for 2e7 (the start, the import,
the cache load and the warm-up are the same in both), over the particle-steps in between.
Each engine runs once before under valgrind, so numba's cache is warm for the CPU valgrind
reports (numba keeps its cache per CPU; the count is of the code compiled for that CPU, so it
compares code, not the native machine's time). The case is
benchmarks/bench_soft.py's (gamma = 0.001, stochastic wall, T recorded every 100 steps).
Needs valgrind (Debian: `apt install valgrind`); about 2 min per engine and case and length
on one core (the warm-up runs first, the two lengths `--jobs` at a time).
"""

import argparse
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
LENGTHS = (1e5, 2e7)  # particle-steps: the start's count cancels in the difference


def _lengths(N):
    """Warm-up, short and long run in particle-steps: each at least 200 steps (the
    temperature is recorded every 100)."""
    return tuple(max(ps, 200.0 * N) for ps in (1e4,) + LENGTHS)


def _engine(ref):
    if ref == "work":
        from granular1d.engine import soft
        return soft
    sys.path.insert(0, str(HERE))
    import gitref
    return gitref.engine_at(ref, "soft")


def child(ref, N, rho, particle_steps):
    """One run of the case with the engine at `ref` ("work": the working copy); returns the
    engine module."""
    import numpy as np

    sys.path.insert(0, str(HERE))
    import bench_soft

    engine = _engine(ref)
    engine.warmup()
    engine.simulate(bench_soft.case_params(N, rho, particle_steps), ["temperature"],
                    np.random.default_rng(0))
    return engine


def _unknown_bucket(out_file):
    """Instructions in cachegrind's "???" bucket (code without symbols: numba's)."""
    text = subprocess.run(["cg_annotate", str(out_file)], check=True, capture_output=True,
                          text=True).stdout
    match = re.search(r"^\s*([\d,]+)\s.*\?\?\?:\?\?\?\s*$", text, re.M)
    return int(match.group(1).replace(",", "")) if match else 0


def count(ref, N, rho, particle_steps, tmp):
    out = Path(tmp) / f"cg.{ref}.{N}.{rho}.{particle_steps:g}"
    subprocess.run(["valgrind", "--tool=cachegrind", "--cache-sim=no",
                    f"--cachegrind-out-file={out}", sys.executable, __file__, "--child", ref,
                    str(N), str(rho), str(particle_steps)],
                   check=True, capture_output=True)
    return _unknown_bucket(out)


def per_particle_step(ref, N, rho, pool, tmp):
    # numba's cache warm first, under valgrind: it reports another CPU to numba, whose cache
    # entries are kept per CPU, so a cache filled outside valgrind would not serve
    warm, *lengths = _lengths(N)
    count(ref, N, rho, warm, tmp)
    short, long = (pool.submit(count, ref, N, rho, ps, tmp) for ps in lengths)
    return lambda: (long.result() - short.result()) / (lengths[1] - lengths[0])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--against", metavar="REF", help="also count the engine at git REF")
    parser.add_argument("--cases", default="100:0.83,1000:0.2",
                        help="N:rho pairs, comma separated (default %(default)s)")
    parser.add_argument("--jobs", type=int, default=2, help="valgrind runs at once")
    parser.add_argument("--child", nargs=4, metavar=("REF", "N", "RHO", "STEPS"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        ref, N, rho, steps = args.child
        child(ref, int(N), float(rho), float(steps))
        return
    cases = [(int(n), float(r)) for n, r in (c.split(":") for c in args.cases.split(","))]
    refs = ([args.against] if args.against else []) + ["work"]
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(args.jobs) as pool:
        pending = {(ref, case): per_particle_step(ref, *case, pool, tmp)
                   for case in cases for ref in refs}
        for N, rho in cases:
            counts = {ref: pending[ref, (N, rho)]() for ref in refs}
            line = f"soft N={N:<6d} rho={rho:<5g} instructions per particle-step: "
            line += "  ".join(f"{ref} {n:.2f}" for ref, n in counts.items())
            if args.against:
                line += f"  (new/old {counts['work'] / counts[args.against]:.3f})"
            print(line, flush=True)


if __name__ == "__main__":
    main()
