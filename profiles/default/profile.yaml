# Used by a bare `snakemake` in this folder.
cores: all
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
# Snakemake's default triggers but "code": every rule's code=code_digest(...)
# parameter covers its script and the package modules it loads
# (stickslip.provenance.code_digest), and the code trigger read every job's
# script, a third of the time of planning a large scan.
rerun-triggers: [mtime, params, input, software-env]
