# Expected cost of the configuration (fsd.cost, the measured table in
# src/fsd/data/cost/): not part of `all`.
#
#   snakemake cost                                   # config/config.yaml
#   snakemake cost --configfile config/paper.yaml


rule cost:
    """Print the expected CPU hours of every scene of the configuration and in total,
    and what is left once the runs in the run archive are taken from there, and
    how many archived runs are stale (another model revision) and what rerunning
    them costs (also written to the log)."""
    log:
        "results/logs/cost.log",
    localrule: True
    run:
        workflow_cost_report(workflow.cores or 1, log[0])
