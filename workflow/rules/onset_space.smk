# The parameter space of the collapse-onset sweep (config `onset`) as a Paramspace, the
# run parameters of one point (every point is checked before any job: the Snakefile's
# granular1d.pipeline.configcheck.check_onset).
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
    return configcheck.onset_run(ONSET, point, FIDELITY)
