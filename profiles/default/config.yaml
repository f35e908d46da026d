# Workflow profile: Snakemake reads it on every run from this folder (plain `snakemake
# --cores 2`, and under --profile quick, paper or slurm); `--workflow-profile none` skips it.
# greedy: the default ILP scheduler solves a program at every round of ~100-300 jobs in the
# main process, on the cores the jobs need; greedy picks at once, highest priority first
# (rule simulate: the estimated CPU seconds, so the longest jobs start first). Measured:
# docs/validation.md, "The pipeline's cost".
scheduler: greedy
