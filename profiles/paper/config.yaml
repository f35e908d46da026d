# Paper profile: the paper's sizes and lengths (also what plain `snakemake --cores 2` runs).
cores: 2
configfile:
  - profiles/paper/fidelity.yaml
rerun-incomplete: true
