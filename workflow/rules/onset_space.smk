# The parameter space of the collapse-onset sweep (config `onset`) as a Paramspace, the
# run parameters of one point, and a check of every point before any job starts.
import itertools

import pandas as pd
from snakemake.utils import Paramspace

ONSET = config["onset"]
ONSET_SPACE = Paramspace(
    pd.DataFrame(list(itertools.product(*ONSET["space"][FIDELITY].values())),
                 columns=list(ONSET["space"][FIDELITY])))
ONSET_LENGTHS = ONSET["lengths"][FIDELITY]


def onset_params(wildcards):
    """Run parameters of one point of the space: the block's params, the point, lengths."""
    point = {k: v.item() if hasattr(v, "item") else v
             for k, v in ONSET_SPACE.instance(wildcards).items()}
    return {**ONSET["params"], **point, "t_end": ONSET_LENGTHS["t_end"],
            "sample_dt": ONSET_LENGTHS["t_end"]}


def check_onset():
    """Every point of both fidelities' spaces, checked before any job (as check_all_runs:
    parameters, then the CLI's memory and work bound per run)."""
    for fidelity, space in ONSET["space"].items():
        for point in itertools.product(*space.values()):
            run = {**ONSET["params"], **dict(zip(space, point)),
                   "t_end": ONSET["lengths"][fidelity]["t_end"],
                   "sample_dt": ONSET["lengths"][fidelity]["t_end"]}
            try:
                cost.check_cost("rigid", check_params("rigid", run))  # the CLI's bound
            except param_checks.ConfigError as err:
                raise WorkflowError(f"config: onset ({fidelity}, {dict(zip(space, point))}): "
                                    f"{err}") from None


check_onset()
