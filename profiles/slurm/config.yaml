# SLURM cluster profile (needs `pip install -r requirements-slurm.txt`):
#   snakemake --workflow-profile profiles/slurm --configfile config/paper.yaml
# (--workflow-profile, so that it replaces the local profiles/default, which
# Snakemake would otherwise load on top of a --profile and cap jobs at 2 cores)
# Run it from a login node inside tmux/screen; set your account and partition.
executor: slurm
# Job states come from sacct (accounting through slurmdbd).  A cluster without
# it (sacct: "Slurm accounting storage is disabled") needs squeue instead:
#   slurm-status-command: squeue      (MinJobAge >= 3 x the first check, 40 s)
# (tests/test_slurm.py passes both on the command line; workflow/README.md, "Cluster")
jobs: 200
latency-wait: 60
rerun-incomplete: true
# A simulation longer than its job's time limit (scenes.<scene>.resources.runtime)
# stops before the limit with a checkpoint (fsd run --max-wall, exit 75) and is
# resubmitted; each attempt continues from the checkpoint (--resume).  So a run
# can span retries + 1 time limits: raise it for runs longer than that.  A
# physical failure (overlap, GMRES) ends its job successfully and is not retried.
retries: 20
printshellcmds: true
default-resources:
  slurm_account: "YOUR_ACCOUNT"
  slurm_partition: "YOUR_PARTITION"
  mem_mb: 4000
  runtime: 120
# per-rule threads and resources on the cluster (the simulate values per scene
# come from the configuration: scenes.<scene>.threads and .resources)
set-resources:
  reduce_curves:
    mem_mb: 16000
    runtime: 240
  reduce_run:
    mem_mb: 8000
    runtime: 120
