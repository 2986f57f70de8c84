# Used by a bare `snakemake` in this folder.
cores: all
rerun-incomplete: true
# The console of a run is concise (stickslip.console): the plan, a few
# progress lines, and a failed job's error block with its log. Every rule is
# a script: there is no shell command to print.
quiet: [host]
show-failed-logs: true
# Snakemake's default triggers but "code": every rule's code=code_digest(...)
# parameter covers its script and the package modules it loads
# (stickslip.provenance.code_digest), so reruns follow what the code says;
# the code trigger would also rerun a rule whose script is merely newer than
# its outputs (a checkout, a touch).
rerun-triggers: [mtime, params, input, software-env]
