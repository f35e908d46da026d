"""All replicas of one point of the collapse-onset space (rule onset_run): a cooling rigid
gas per replica, recording whether and when the engine detects inelastic collapse."""
import json
import os
import sys
import time
from pathlib import Path

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402

from granular1d.errors import CollapseError  # noqa: E402
from granular1d.rigid import simulate  # noqa: E402
from granular1d.runner import replica_seed  # noqa: E402
from granular1d.store import provenance  # noqa: E402

sm = snakemake  # noqa: F821
run = dict(sm.params.run)
print(f"onset point {sm.params.point}: {run}, {sm.params.replicas} replicas", flush=True)
replicas = []
for k in range(sm.params.replicas):
    seed_seq = replica_seed(sm.params.base_seed, "onset", sm.params.point, k)
    start = time.perf_counter()
    try:
        result = simulate(run, [], np.random.default_rng(seed_seq))
        record = {"collapsed": False, "t": run["t_end"], "cause": "",
                  "collisions": result["counts"]["collisions"]}
    except CollapseError as err:
        record = {"collapsed": True, "t": err.time, "cause": err.cause,
                  "collisions": err.counts["collisions"]}
    record.update(replica=k, spawn_key=list(seed_seq.spawn_key),
                  wall_s=time.perf_counter() - start)
    print(record, flush=True)
    replicas.append(record)

out = Path(sm.output[0])
tmp = out.with_name(out.name + ".part")
doc = {**provenance(), "artifact": "onset_run", "fidelity": sm.params.fidelity,
       "point": sm.params.point, "params": run, "base_seed": sm.params.base_seed,
       "replicas": replicas}
tmp.write_text(json.dumps(doc, indent=1))
os.replace(tmp, out)
