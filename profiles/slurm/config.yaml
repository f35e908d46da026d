# SLURM profile: every job goes to the cluster through snakemake-executor-plugin-slurm
# (pinned in environment.lock), with the threads, runtime (minutes) and mem_mb its rule
# declares (workflow/rules/common.smk). Fidelity: the config's (paper), or `--config
# fidelity=quick`.
# The same file serves the local test cluster (bin/slurm-local) and a real site.
executor: slurm
jobs: 50
rerun-incomplete: true
printshellcmds: true
# A shared filesystem may show a finished job's outputs a little later.
latency-wait: 30
# Your site: uncomment and set. Unset, jobs go to the cluster's default partition and the
# plugin guesses the account from your past jobs (a harmless warning where none exists).
# default-resources:
#   - slurm_partition=compute
#   - slurm_account=myproject
# Status checks with squeue, not sacct: sacct needs an accounting database, which small
# clusters (and bin/slurm-local) lack, and the plugin then polls forever. squeue sees a
# finished job for MinJobAge seconds (slurm.conf; default 300): it must be at least 3x the
# first wait below, or the plugin falls back to sacct, and above the poll interval, which
# grows by 10 s up to 180 s while no job finishes. Where sacct works, drop this line.
slurm-status-command: squeue
# First status check 5 s after a submission, not the default 40 s (a small run is mostly
# waiting otherwise).
slurm-init-seconds-before-status-checks: 5
# Keep every job's SLURM log (.snakemake/slurm_logs/rule_*/...), not only the failed ones'.
slurm-keep-successful-logs: true
