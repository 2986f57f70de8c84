# Used by a bare `snakemake` in this folder.
cores: all
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
