# Snakemake 9 profile for snakemake-executor-plugin-slurm 2.8.
#
#   pip install -e '.[cluster]'     # the plugin is the `cluster` extra
#   PATH=$PWD/.venv/bin:$PATH snakemake --profile profiles/slurm ...
#
# (or STICKSLIP_EXTRAS=cluster python3 scripts/in_venv.py snakemake --profile
# profiles/slurm ...; docs/guide/cluster.md).
#
# Works as is on the single-node CI cluster of .ci/slurm/setup.sh
# (partition "debug", no accounting database).  On a real cluster copy this
# directory and edit the lines marked EDIT.
#
# Executor settings are the fields of ExecutorSettings in
# snakemake_executor_plugin_slurm/__init__.py, spelled "slurm-<field with - for _>".
#
# Environment of the jobs: sbatch is called with --export=ALL, and each job
# runs `<the submitting python (sys.executable)> -m snakemake`, so Snakemake
# itself is the venv's.  But a `shell:` rule that calls plain `python` gets
# whatever is first on the submitting PATH: run Snakemake with the venv's bin
# directory on PATH (activate it), as in the line above.

executor: slurm

# As in profiles/default (why, there): Snakemake's triggers but "code" and "input".
rerun-triggers: [mtime, params, software-env]

# How many SLURM jobs Snakemake keeps submitted (pending + running) at once.
# EDIT: a real cluster can take far more (e.g. 100).
jobs: 4

default-resources:
  # EDIT: your cluster's partition (`sinfo -s` lists them).
  slurm_partition: debug
  # EDIT: if your cluster has accounting (slurmdbd) and wants an account:
  # slurm_account: my_project
  # Never set slurm_account where there is no accounting (as in CI): there
  # it means nothing and cannot be checked (sacctmgr needs slurmdbd; the
  # plugin warns "Proceeding without account validation" and passes -A as
  # is).  Left unset, the plugin tries to guess one with sacct, warns
  # ("Unable to guess SLURM account. Trying to proceed without.") and
  # submits without -A.
  # (slurm-no-account exists as an option in 2.8 but is not used by it.)
  runtime: 30          # EDIT: wall time in minutes (sbatch -t)
  mem_mb: 1000         # EDIT: sbatch --mem, per job
  # No cpus_per_task: the plugin then asks for the job's threads
  # (--cpus-per-task).

# Per-rule sizes: none here. Every rule declares its threads and resources
# (mem_mb, runtime) in rules/*.smk, the one place they are written, about
# twice what its benchmark file measured (results/benchmarks/, max_rss in
# MB). A simulate job is a batch of points (stickslip.workflow.planning.batches): its
# runtime is stickslip.workflow.planning.time_limit_minutes, 6x its estimate and at
# least 2 minutes. The force tables, the trace, aggregate, compare, the
# figures and the summary run where Snakemake runs (localrules).
# EDIT (in rules/*.smk, or here with set-resources for your cluster only):
# more memory if your scans run far longer points.

# Batch size: one SLURM job per batch of points. Locally a batch carries at
# least 20 s of estimated simulation; on a cluster at least 600 s
# (stickslip.workflow.planning.CLUSTER_BATCH_SECONDS), so that queueing, the job's
# Snakemake start and the imports (a few seconds) are a small part of it,
# and a call of N CPU-hours makes about N * 6 jobs: a multiple of `jobs:`
# (below) when there is work for that many, else as many as hold 600 s each
# (at least one). Each point inside a batch runs on the rule's
# threads (simulate.threads, config/schema.yaml).
# EDIT: --config batch_seconds=N for longer (or shorter) jobs.

# The threads of every job, simulate included, are capped at --cores of the
# submitting Snakemake, which the workflow profile profiles/default sets to
# all the cores of the submitting machine: where the compute nodes have more
# cores than that machine and simulate.threads is larger, pass --cores N.

# Job status polling.  There is no slurmdbd in CI, so `sacct` fails
# ("Slurm accounting storage is disabled"), yet the plugin defaults to sacct
# whenever the sacct binary exists: poll with squeue.  squeue only sees a job
# for MinJobAge seconds after it ended, so this is valid while
# MinJobAge >= 3 x slurm-init-seconds-before-status-checks (CI: MinJobAge=600).
# EDIT: on a cluster with accounting, `sacct` is the more robust choice.
slurm-status-command: squeue
# The plugin's polling interval: used after every status check in which some
# job finished (and while no job is active); after a check in which nothing
# finished the plugin adds 10 s to the interval, up to 180 s (both fixed in
# the plugin), so a long job may be noticed up to 3 minutes late.
slurm-init-seconds-before-status-checks: 10
# Snakemake's own interval: here only the value the first +10 s starts from.
seconds-between-status-checks: 10
# slurm-status-attempts: 5

# SLURM job logs: .snakemake/slurm_logs/rule_<rule>/<wildcards>/<jobid>.log,
# deleted for successful jobs unless:
# slurm-keep-successful-logs: true

# Same machine / shared file system: the jobs see the working directory and
# the submitting interpreter; keep the default --shared-fs-usage (all).
latency-wait: 10
retries: 0
