"""granular1d: temperature control of 1D systems of elastic and inelastic particles.

Subpackages in layers, each importing only from those before it (tests/test_layout.py):
`engine` the simulation and run library (engines, thermostats, observables, parameters,
run files, checkpointed runs), `stats` statistics and fits, `pipeline` what the Snakemake
workflow stands on, `paper` the logic of this paper's artifacts, `report` the comparison with
its published numbers. `errors` is shared by all; `cli` is the command line. Engines are plain
functions of (parameters, observables, rng) that return recordings; only
`pipeline.snakemake_compat` imports Snakemake, and nothing here plots.
"""

__version__ = "0.1.0"
