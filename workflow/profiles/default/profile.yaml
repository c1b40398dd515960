# Default profile: plain `snakemake` uses both cores of the project's machines.
cores: 2
printshellcmds: true
rerun-triggers: [mtime, params, input, software-env, code]
# A job killed mid-run (Ctrl-C, a lost node) leaves its outputs marked incomplete: rebuild them
# instead of stopping with IncompleteFilesException.
rerun-incomplete: true
