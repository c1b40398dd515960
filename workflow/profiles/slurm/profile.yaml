# SLURM profile: `snakemake --profile workflow/profiles/slurm` submits every rule as a SLURM job through
# snakemake-executor-plugin-slurm (install environment-slurm.lock). Made for the one-node cluster of
# tests/slurm/start_cluster.sh; on a real cluster change slurm_partition (and add slurm_account).
executor: slurm
jobs: 4
default-resources:
  slurm_partition: debug
  runtime: 30 # minutes
  mem_mb: 1000
  # A number here would override `threads:` (the plugin prefers cpus_per_task): follow each rule's threads.
  cpus_per_task: threads
# Shared file system on one machine: outputs appear at once, but leave room for NFS-like delays.
latency-wait: 30
printshellcmds: true
# No accounting database on the test cluster: `sacct` answers "Slurm accounting storage is disabled",
# so query job states with squeue (finished jobs stay visible for MinJobAge=600 s there).
slurm-status-command: squeue
# The first status check comes this many seconds after a submission (plugin default 40), and again this
# long after any check that found a job finished; after a check that found none, 10 s longer each time
# (plugin behaviour), and Snakemake waits one more interval before it exits. On the test cluster a
# job of this pipeline waits 1-3 s in the queue and runs 5-6 s (Snakemake starts anew in each job),
# so a value just above that saves the most. squeue is only kept while MinJobAge >= 3 x this value.
slurm-init-seconds-before-status-checks: 10
