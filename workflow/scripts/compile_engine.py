"""Fill numba's on-disk cache of one engine once, before parallel jobs would race to write
it, and write the engine's code hash as this rule's output (see rule compile_engine)."""
import sys
import time

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402

from granular1d.pipeline.outputs import write_text  # noqa: E402

sm = snakemake  # noqa: F821
engine = sm.wildcards.engine
start = time.perf_counter()
if engine == "rigid":
    from granular1d.engine import rigid

    rigid.simulate({"N": 4, "t_end": 1.0, "sample_dt": 0.5},
                   ["temperature", "com", "particle_ke", "speed_hist", "wall_energy"],
                   np.random.default_rng(0))
else:
    from granular1d.engine import soft

    soft.warmup()
print(f"{engine} engine compiled in {time.perf_counter() - start:.2f} s")
write_text(f"{sm.params.code}  {engine}\n", sm.output[0])  # atomically: whole or absent
