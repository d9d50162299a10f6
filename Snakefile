# fsd workflow: simulate -> reduce -> plot (architecture.md).
# This first version runs the example configurations in config/runs/; the
# figure targets of the paper are added by the workflow issue.

configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"


rule all:
    input:
        expand("results/runs/{run}.nc", run=RUNS),
