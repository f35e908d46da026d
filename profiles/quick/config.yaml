# Quick profile: every artifact in a few minutes on 2 cores (CI, first try).
# Shorter runs and fewer replicas only; the physics is the config's.
cores: 2
# greedy: Snakemake's default ILP scheduler solves a program at every round of ~100 short
# jobs; greedy picks at once (whole profile: 3:09 with another run competing, against
# 3:24 on the idle machine with ILP)
scheduler: greedy
config:
  - fidelity=quick
printshellcmds: true
rerun-incomplete: true
