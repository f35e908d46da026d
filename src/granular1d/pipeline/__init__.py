"""What the Snakemake workflow stands on: config, replicas, run files, outputs."""
