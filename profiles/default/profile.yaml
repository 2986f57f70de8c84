# Used by a bare `snakemake` in this folder.
cores: all
rerun-incomplete: true
# The console of a run is concise (stickslip.workflow.console): the plan, a few
# progress lines, and a failed job's error block with its log. Every rule is
# a script: there is no shell command to print.
quiet: [host]
show-failed-logs: true
# Snakemake's default triggers but "code" and "input". Every rule's
# code=code_digest(...) parameter covers its script and the package modules
# it loads (stickslip.code_digests.code_digest), so reruns follow what the code
# says; the code trigger would also rerun a rule whose script is merely newer
# than its outputs (a checkout, a touch). A run's dataset waits for the
# record of the batch that simulates a point while there is one, and for the
# list of the run's finished points afterwards (results/<run>/points.txt): the
# set of its input files changes, not what they hold, so the input trigger
# would rerun it for nothing. What changes a
# rule's inputs is in its configuration stamp (results/<run>/stamps/) or its
# params, which rerun it.
rerun-triggers: [mtime, params, software-env]
