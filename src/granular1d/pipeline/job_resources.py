"""What a pipeline job asks of the scheduler: its time limit, memory and priority.

Every rule declares threads and resources (runtime in minutes, mem_mb), so the same rules
run on 2 cores or through profiles/slurm. A simulate job's come from the work and memory of
its run, known before it starts (``cost.work_estimate``: particle-steps for soft, expected
collisions for rigid; ``cost.memory_bytes``), for the `replicas` it runs:

  runtime   max(MIN_RUNTIME, ceil((JOB_OVERHEAD_S + SAFETY x units x NS_PER_UNIT x
            replicas) / 60)) minutes: the slowest measured cost per unit, SAFETY times, so a
            time limit never kills a healthy run on a slower or shared core;
  mem_mb    BASE_MEM_MB + 4 x the engine's arrays (the recorders, the HDF5 write's copies);
  priority  units x replicas x NS_PER_UNIT_TYPICAL in seconds: the job's estimated CPU
            time at the typical cost per unit, so the longest jobs start first
            (longest-processing-time-first: no long job is left to start late and run
            alone). Only the order matters: an estimate that is an upper bound (adaptive h)
            ranks its jobs early, as their cost does.

Aggregation and plotting steps take AGGREGATE. The measurements behind the constants:
docs/numerics.md, "The pipeline's resource model".
"""

import math

from ..engine import cost

NS_PER_UNIT = {"soft": 60.0, "rigid": 2000.0}  # per particle-step, per collision: the slowest
NS_PER_UNIT_TYPICAL = {"soft": 10.0, "rigid": 110.0}  # the same, typical (CPU, start-up in)
SAFETY = 3.0
JOB_OVERHEAD_S = 120.0  # interpreter, imports, numba cache load, HDF5 write
MIN_RUNTIME = 10  # minutes
BASE_MEM_MB = 1000  # the process, with room over its measured peak
ARRAY_COPIES = 4  # the engine's arrays, the recorders and the HDF5 write's copies
AGGREGATE = {"runtime": 15, "mem_mb": 2000}


def _units(engine, params, replicas):
    """Work units of a job: the run's particle-steps or collisions times its replicas."""
    if engine not in NS_PER_UNIT:
        raise ValueError(f"engine: unknown {engine!r}; allowed: {', '.join(NS_PER_UNIT)}")
    return cost.work_estimate(engine, params)[2], replicas


def runtime_minutes(engine, params, replicas=1):
    """Time limit of a job running `replicas` runs of `params` (module docstring)."""
    units, replicas = _units(engine, params, replicas)
    seconds = JOB_OVERHEAD_S + SAFETY * units * NS_PER_UNIT[engine] * 1e-9 * replicas
    return max(MIN_RUNTIME, math.ceil(seconds / 60))


def priority(engine, params, replicas=1):
    """Scheduling priority of the job: its estimated CPU seconds (higher starts sooner)."""
    units, replicas = _units(engine, params, replicas)
    return units * replicas * NS_PER_UNIT_TYPICAL[engine] * 1e-9


def mem_mb(engine, params):
    """Memory of a job: the process plus ARRAY_COPIES x the engine's arrays, in MB."""
    return BASE_MEM_MB + math.ceil(ARRAY_COPIES * cost.memory_bytes(engine, params) / 1e6)
