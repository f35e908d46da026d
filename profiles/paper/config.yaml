# Paper profile: the paper's sizes and lengths (also what plain `snakemake --cores 2` runs).
cores: 2
config:
  - fidelity=paper
rerun-incomplete: true
