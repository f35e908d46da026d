"""Run one replica of one case of a scene and write its HDF5 file (rule simulate).

The log gets the parameters and start time at once, a summary at the end (flushed, so
`tail -f` follows a running job)."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w", buffering=1)  # noqa: F821

from granular1d import progress  # noqa: E402
from granular1d.runner import check_params, run_case  # noqa: E402

sm = snakemake  # noqa: F821
engine, observables = sm.params.engine, list(sm.params.observables)
started = progress.start(engine, check_params(engine, dict(sm.params.run), observables),
                         observables, scene=sm.wildcards.scene, case=sm.wildcards.case,
                         replica=sm.wildcards.seed, fidelity=sm.params.fidelity,
                         base_seed=sm.params.base_seed)
result = run_case(
    engine, dict(sm.params.run), observables, sm.params.base_seed,
    sm.wildcards.scene, sm.wildcards.case, int(sm.wildcards.seed), sm.output[0],
    extra_attrs={"fidelity": sm.params.fidelity}, segments=int(sm.params.segments),
    log=lambda line: print(line, flush=True),
)
progress.summary(result, started)
print(f"wrote {sm.output[0]}")
