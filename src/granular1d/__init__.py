"""granular1d: temperature control of 1D systems of elastic and inelastic particles.

Engines (`rigid`, `soft`) are plain functions of (parameters, observables, rng) that
return recordings; `store` writes them to HDF5 with provenance. Nothing here imports
Snakemake or plotting.
"""

__version__ = "0.1.0"
