"""Fill numba's on-disk cache with one tiny run per engine (see rule compile_engines)."""
import sys
import time

import numpy as np

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from pathlib import Path  # noqa: E402

import granular1d  # noqa: E402

# numba's cache tracks only the file of the cached function, not what it inlines from
# other modules (walls.py): this rule runs when any engine source changed, so start clean.
for stale in Path(granular1d.__file__).parent.glob("__pycache__/*.nb[ic]"):
    stale.unlink()

from granular1d import rigid, soft  # noqa: E402

start = time.perf_counter()
rigid.simulate({"N": 4, "t_end": 1.0, "sample_dt": 0.5},
               ["temperature", "com", "particle_ke", "speed_hist", "wall_energy"],
               np.random.default_rng(0))
print(f"rigid engine compiled or loaded from cache in {time.perf_counter() - start:.2f} s")
print(f"soft engine compiled or loaded from cache in {soft.warmup():.2f} s")
