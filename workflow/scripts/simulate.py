"""Run one replica of one case of a scene and write its HDF5 file (rule simulate)."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from granular1d.runner import run_case  # noqa: E402

sm = snakemake  # noqa: F821
result = run_case(
    sm.params.engine, dict(sm.params.run), list(sm.params.observables), sm.params.base_seed,
    sm.wildcards.scene, sm.wildcards.case, int(sm.wildcards.seed), sm.output[0],
    extra_attrs={"fidelity": sm.params.fidelity},
)
print("counts:", result["counts"])
print("attrs:", result["attrs"])
