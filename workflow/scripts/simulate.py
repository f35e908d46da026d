"""Run replicas of one case of a scene and write one HDF5 file each (rules simulate and
simulate_{scene}: one replica, or every replica of the case with one_job_per_case).

Each replica's log gets the parameters and start time at once, a summary at the end
(flushed, so `tail -f` follows a running job)."""
import sys
import traceback

from granular1d.engine import progress
from granular1d.engine.runner import check_params, run_case

sm = snakemake  # noqa: F821
engine, observables = sm.params.engine, list(sm.params.observables)
seeds = sm.params.seeds if hasattr(sm.params, "seeds") else [int(sm.wildcards.seed)]
for seed, output, log in zip(seeds, sm.output, sm.log, strict=True):
    with open(log, "w", buffering=1) as stream:
        sys.stderr = sys.stdout = stream
        try:
            started = progress.start(engine, check_params(engine, dict(sm.params.run),
                                                          observables),
                                     observables, scene=sm.wildcards.scene,
                                     case=sm.wildcards.case, replica=seed,
                                     fidelity=sm.params.fidelity, base_seed=sm.params.base_seed)
            result = run_case(
                engine=engine, run_params=dict(sm.params.run), observables=observables,
                base_seed=sm.params.base_seed, scene_name=sm.wildcards.scene,
                case=sm.wildcards.case, replica=seed, out=output,
                extra_attrs={"fidelity": sm.params.fidelity}, segments=int(sm.params.segments),
                log=lambda line: print(line, flush=True),
            )
            progress.summary(result, started)
            print(f"wrote {output}")
        except BaseException:
            traceback.print_exc()  # into this replica's log, then to the job's stderr
            raise
        finally:
            sys.stderr, sys.stdout = sys.__stderr__, sys.__stdout__
