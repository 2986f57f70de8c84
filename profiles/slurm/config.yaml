# Snakemake 9 profile for snakemake-executor-plugin-slurm 2.8.
#
#   snakemake --profile profiles/slurm ...
#
# Works as is on the single-node CI cluster of .ci/slurm/setup.sh
# (partition "debug", no accounting database).  On a real cluster copy this
# directory and edit the lines marked EDIT.
#
# Option names were checked against the plugin's own source
# (snakemake_executor_plugin_slurm/__init__.py, class ExecutorSettings):
# executor settings become "slurm-<field name with - for _>".

executor: slurm

# How many SLURM jobs Snakemake keeps submitted (pending + running) at once.
# EDIT: a real cluster can take far more (e.g. 100).
jobs: 4

default-resources:
  # EDIT: your cluster's partition (`sinfo -s` lists them).
  slurm_partition: debug
  # EDIT: if your cluster has accounting (slurmdbd) and wants an account:
  # slurm_account: my_project
  # Never set slurm_account where there is no accounting (as in CI): the
  # plugin validates it with sacctmgr/sshare and aborts when that fails.
  # Left unset, the plugin tries to guess one with sacct, warns, and goes on
  # without -A.
  runtime: 30          # wall time in minutes (sbatch -t)
  mem_mb: 1000         # sbatch --mem, per job
  cpus_per_task: 1     # sbatch --cpus-per-task

# Per-rule overrides (EDIT and uncomment; rules of the stickslip workflow):
# set-resources:
#   simulate:
#     runtime: 120
#     mem_mb: 4000
#     cpus_per_task: 1
#   fit:
#     runtime: 60
#     mem_mb: 2000
#   figures:
#     runtime: 10
#   # forces, aggregate, trace, compare: the defaults above are usually enough.
# set-threads:
#   simulate: 1

# Job status polling.  There is no slurmdbd in CI, so `sacct` fails
# ("Slurm accounting storage is disabled") and the plugin's default (sacct,
# whenever the sacct binary exists) would not work: poll with squeue.  squeue
# only sees a job for MinJobAge seconds after it ends, so this is valid while
# MinJobAge >= 3 x slurm-init-seconds-before-status-checks (CI: MinJobAge=600).
# EDIT: on a cluster with accounting, `sacct` is the more robust choice.
slurm-status-command: squeue
# Seconds before the first status check *and* the interval the plugin falls
# back to after a check in which some job finished; after checks in which
# nothing finished it adds 10 s each time, up to 180 s (fixed in the plugin).
slurm-init-seconds-before-status-checks: 5
# Snakemake's own status-check interval: only the starting point of that
# growing interval.
seconds-between-status-checks: 5
# slurm-status-attempts: 5

# Logs of SLURM jobs go to .snakemake/slurm_logs/ (kept only for failed jobs).
# slurm-keep-successful-logs: true

# Same machine / shared file system: the jobs see the working directory and
# run the submitting interpreter (sys.executable) for `python -m snakemake`,
# which needs the default --shared-fs-usage (all); keep it that way.
latency-wait: 10
retries: 0
printshellcmds: true
