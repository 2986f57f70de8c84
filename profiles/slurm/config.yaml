# Snakemake 9 profile for snakemake-executor-plugin-slurm 2.8.
#
#   pip install -e '.[cluster]'     # the plugin is the `cluster` extra
#   PATH=$PWD/.venv/bin:$PATH snakemake --profile profiles/slurm ...
#
# (or STICKSLIP_EXTRAS=cluster python3 scripts/in_venv.py snakemake --profile
# profiles/slurm ...; README, "Running on a cluster").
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

# As in profiles/default: Snakemake's triggers but "code", which the rules'
# code=code_digest(...) parameters cover (scripts and package modules).
rerun-triggers: [mtime, params, input, software-env]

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
  # (--cpus-per-task), which for a group job is the threads of the jobs it
  # runs at once (below).

# Per-rule sizes: none here. Every rule declares its threads and resources
# (mem_mb, runtime) in rules/*.smk, the one place they are written, about
# twice what its benchmark file measured (results/benchmarks/, max_rss in MB,
# on the development machine): simulate 220 MB and 3.2 s for a paper point
# (16 replicas x 4e6 intervals), forces and trace 240 MB, fit 140 MB and
# 6.1 s. simulate's runtime is stickslip.planning.time_limit_minutes: 6x the
# estimate at the measured rates, at least 2 minutes. aggregate, compare, the
# figures and the summary run where Snakemake runs (localrules).
# EDIT (in rules/*.smk, or here with set-resources for your cluster only):
# more memory / time if your scans run far longer points.
set-resources:
  simulate:
    # One slot of the per-group pool below: a group runs its points one at a time.
    points_at_once: 1

# Grouped simulate jobs: one SLURM job simulates many points.
#
# Each point alone would be a cluster job of a few seconds, and queueing and
# scheduling cost far more than that (administrators object to thousands of
# tiny jobs). Every simulate job is put in the group "points", and
# group-components packs that many independent simulate jobs (points) into
# one SLURM job: N points make ceil(N / group-components) SLURM jobs
# (tests/system/test_slurm.py checks it). Inside, the plugin's Snakemake runs them
# one after another (the pool points_at_once = 1 is a "local" resource: each
# group job has its own), each on the rule's threads (simulate.threads,
# config/README.md), so a group job asks for --cpus-per-task =
# simulate.threads, --mem = one point's mem_mb and -t = the sum of its
# points' runtimes (the rule's limit, 6x the estimate and at least 2
# minutes per point, so the limit asked is generous).
#
# Size: at least ~2 minutes of simulation per SLURM job at the paper's point
# size, 16 replicas x (4e6 + 1000) intervals = 6.4e7 intervals. On force
# stream 2 (the shipped runs) the whole simulation of a point's 16 replicas
# side by side runs at 37-61 M intervals/s on one core of the 2-core
# development machine (`python -m stickslip.benchmark`, idle; its speed
# drifts from hour to hour), and in the paper run a point's simulation took
# about 1.5 s, its whole job 2.8 CPU-s with its start and write
# (results/benchmarks/). 120 s / 1.5 s = 80: 75 points, about 115 s of
# simulation here.
# Each point also costs a Snakemake start inside the job (the plugin runs
# every job of a group through `srun python -m snakemake --target-jobs ...`)
# and the script's start and write, a few seconds more (README, "Running on
# a cluster"), so a group job of 75 paper points runs for several minutes.
# With threads t per point, or a simulation at r M intervals/s, a point is
# 64 / (r t) s: keep 120 s of work with group-components >= 120 r t / 64
# (r = 40, t = 1: 75).
# EDIT: points per SLURM job (the 2 minutes are a floor, not a ceiling).
groups:
  - simulate=points
group-components:
  - points=75
resources:
  - points_at_once=1
set-resource-scopes:
  - points_at_once=local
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
