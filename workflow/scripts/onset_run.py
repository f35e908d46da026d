"""All replicas of one point of the collapse-onset space (rule onset_run): a cooling rigid
gas per replica through granular1d.engine.runner.run_case (the pipeline's one run path: its
checks, seeds and timing), recording whether and when the engine detects inelastic collapse. The run
files themselves are not kept (a collapsed run has none): only this point's JSON."""
import json
import os
import sys
import tempfile
import time

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from granular1d.errors import CollapseError  # noqa: E402
from granular1d.engine.runner import replica_seed, run_case  # noqa: E402
from granular1d.engine.store import provenance  # noqa: E402
from granular1d.pipeline.outputs import write_text  # noqa: E402

sm = snakemake  # noqa: F821
run = dict(sm.params.run)
print(f"onset point {sm.params.point}: {run}, {sm.params.replicas} replicas", flush=True)
replicas = []
with tempfile.TemporaryDirectory() as scratch:
    for k in range(sm.params.replicas):
        seed_seq = replica_seed(sm.params.base_seed, "onset", sm.params.point, k)
        start, cpu_start = time.perf_counter(), time.process_time()
        try:
            result = run_case(engine="rigid", run_params=run, observables=[],
                              base_seed=sm.params.base_seed, scene_name="onset",
                              case=sm.params.point, replica=k,
                              out=os.path.join(scratch, f"replica{k}.h5"), log=print)
            record = {"collapsed": False, "t": run["t_end"], "cause": "",
                      "collisions": result["counts"]["collisions"]}
        except CollapseError as err:
            record = {"collapsed": True, "t": err.time, "cause": err.cause,
                      "collisions": err.counts["collisions"]}
        record.update(replica=k, spawn_key=list(seed_seq.spawn_key),
                      wall_s=time.perf_counter() - start, cpu_s=time.process_time() - cpu_start)
        print(record, flush=True)
        replicas.append(record)

doc = {**provenance(), "artifact": "onset_run", "fidelity": sm.params.fidelity,
       "point": sm.params.point, "params": run, "base_seed": sm.params.base_seed,
       "replicas": replicas}
write_text(json.dumps(doc, indent=1), sm.output[0])
