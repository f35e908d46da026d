# Paper profile: the paper's sizes and lengths (a run names its fidelity: the config sets none).
cores: 2
config:
  - fidelity=paper
rerun-incomplete: true
