"""One run of a scene: parameters from the config block, a per-replica rng, the engine,
and the HDF5 file. Used by the pipeline's simulate rule and by the CLI alike."""

import shutil
import time
import zlib

import numpy as np

from . import params as param_checks
from .kernelcache import engine_code
from .store import write_run

ENGINES = param_checks.ENGINES
RESUMABLE = ("rigid", "soft")  # engines that continue from a returned state (in segments)


def engine_function(name):
    """The engine's simulate(params, observables, rng); soft is imported only when used."""
    if name == "rigid":
        from .rigid import simulate
    elif name == "soft":
        from .soft import simulate
    else:
        raise param_checks.ConfigError(f"engine: unknown {name!r}; allowed: {', '.join(ENGINES)}")
    return simulate


def check_params(engine, run_params, observables=()):
    """Completed, checked parameters of one run; ConfigError naming the bad key.

    Besides the engine's own checks, the soft preflight refuses what is known to fail
    before any work (lattice overlap, h too large for the temperature: soft.preflight):
    the pipeline runs this for every run at parse time, and run_case before each run.
    """
    q = param_checks.resolve(engine, run_params, observables)
    if engine == "soft":
        from .soft import preflight

        preflight(q)
    return q


def check_segments(engine, run_params, segments, observables=()):
    """ConfigError unless the run can go in `segments` checkpointed segments."""
    from . import segments as seg

    seg_params = seg.split(run_params, segments)
    if segments > 1 and engine not in RESUMABLE:
        raise param_checks.ConfigError(f"segments = {segments}: engine {engine!r} cannot "
                                       f"continue from a state; allowed: {', '.join(RESUMABLE)}")
    q = check_params(engine, seg_params, observables)
    if segments > 1 and engine == "rigid":
        from .rigid import check_continuable

        check_continuable(q, observables)
    return q


def case_params(scene, case):
    """A case's run parameters: the scene's `params`, then the case's own on top."""
    if case not in scene["cases"]:
        raise param_checks.ConfigError(
            f"case: unknown {case!r}; allowed: {', '.join(scene['cases'])}"
        )
    return {**scene["params"], **scene["cases"][case]}


def replica_seed(base_seed, scene_name, case, replica):
    """SeedSequence of one replica: the base seed, spawned by (scene/case, replica).

    Spawn keys make replicas independent streams while the same (seed, scene, case,
    replica) gives the same stream on any machine.
    """
    key = zlib.crc32(f"{scene_name}/{case}".encode())
    return np.random.SeedSequence(base_seed, spawn_key=(key, int(replica)))


def run_case(*, engine, run_params, observables, base_seed, scene_name, case, replica, out,
             extra_attrs=None, segments=1, log=print):
    """Run one replica and write it to `out`; return the engine result. Keywords only:
    engine, run_params, observables; base_seed with scene_name, case and replica (the
    replica's seed and identity, `replica_seed`); out.

    segments > 1: the run goes in checkpointed segments (granular1d.engine.segments) kept beside
    `out` until the run file is written, so a rerun after a kill resumes; wall_s is then
    the engine time summed over the segments, whichever invocation ran them (cpu_s counts
    this invocation only)."""
    check_params(engine, run_params, observables)
    param_checks.check_seed(base_seed, "base_seed")
    seed_seq = replica_seed(base_seed, scene_name, case, replica)
    rng = np.random.default_rng(seed_seq)
    start, cpu_start = time.perf_counter(), time.process_time()
    if segments > 1:
        from . import segments as seg

        check_segments(engine, run_params, segments, observables)
        ckpt = seg.checkpoint_dir(out)
        result = seg.run(engine_function(engine), run_params, observables, rng, segments, ckpt,
                         log)
        wall_s = result["attrs"]["wall_time_s"]
    else:
        result = engine_function(engine)(run_params, observables, rng)
        wall_s = time.perf_counter() - start
    cpu_s = time.process_time() - cpu_start  # this process only: honest on a loaded machine
    attrs = {
        "engine": engine,
        # the key the compiled kernels were cached under
        "engine_code": engine_code(param_checks.ENGINE_MODULES[engine]),
        "scene": scene_name,
        "case": case,
        "replica": int(replica),
        "base_seed": int(base_seed),
        "spawn_key": list(seed_seq.spawn_key),
        "observables": list(observables),
        "wall_s": wall_s,
        "cpu_s": cpu_s,
        "segments": int(segments),  # the layout: > 1 keeps per-segment series
        **(extra_attrs or {}),
    }
    write_run(out, result, attrs)
    if segments > 1:
        shutil.rmtree(ckpt, ignore_errors=True)
    return result
