# Quick profile: every artifact in a few minutes on 2 cores (CI, first try).
# Shorter runs and fewer replicas only; the physics is the config's.
cores: 2
# The scheduler (greedy) comes from the workflow profile, profiles/default.
configfile:
  - profiles/quick/fidelity.yaml
printshellcmds: true
rerun-incomplete: true
