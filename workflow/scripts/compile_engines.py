"""Fill numba's on-disk cache once, before parallel jobs would race to write it, and
write the engine sources' hashes as this rule's output (see rule compile_engines)."""
import hashlib
import sys
import time
from pathlib import Path

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402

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
print(f"rigid engine compiled in {time.perf_counter() - start:.2f} s")
print(f"soft engine compiled in {soft.warmup():.2f} s")

lines = [f"{hashlib.sha256(Path(src).read_bytes()).hexdigest()}  {Path(src).name}"
         for src in snakemake.input]  # noqa: F821
Path(snakemake.output[0]).write_text("\n".join(lines) + "\n")  # noqa: F821
