# Local runs (picked up automatically by Snakemake as the workflow-specific profile).
cores: 2
rerun-incomplete: true
printshellcmds: true
# the ILP scheduler cost the main process a third of a core on the default
# config (~1000 jobs); greedy is enough for independent runs
scheduler: greedy
show-failed-logs: true
default-resources:
  mem_mb: 2000
  runtime: 60
  # a fixed disk_mb: Snakemake's default (2 x input.size_mb) is evaluated while the
  # DAG is built and printed "coroutine ... was never awaited" three times per call
  disk_mb: 1000
# resources of the whole machine (a 2-core, few-GB box); raise them on bigger hosts
resources:
  mem_mb: 6000
