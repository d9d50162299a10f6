# One run configuration and one simulation per parameter point.


rule run_config:
    """Write the run configuration of one parameter point (YAML, fsd.runs.config keys)."""
    output:
        "results/configs/{scene}/{point}.yaml",
    params:
        config=lambda wc: RUNS[f"{wc.scene}/{wc.point}"][1],
    log:
        "results/logs/configs/{scene}/{point}.log",
    localrule: True
    run:
        from fsd.workflow_config import write_run_config

        write_run_config(output[0], params.config, log=log[0])


rule simulate:
    """One simulation; NUMBA_NUM_THREADS and --threads follow the rule's threads."""
    input:
        "results/configs/{scene}/{point}.yaml",
    output:
        "results/runs/{scene}/{point}.nc",
    log:
        "results/logs/simulate/{scene}/{point}.log",
    benchmark:
        "results/benchmarks/simulate/{scene}/{point}.tsv"
    threads: lambda wc: run_setting(wc, "threads")
    resources:
        mem_mb=lambda wc: run_setting(wc, "mem_mb"),
        runtime=lambda wc: run_setting(wc, "runtime"),
    params:
        version=VERSION,
        python=PYTHON,
    conda:
        "../envs/fsd.yaml"
    shell:
        "NUMBA_NUM_THREADS={threads} OMP_NUM_THREADS={threads} '{params.python}' -m fsd run "
        "{input} --out {output} --threads {threads} --resume --no-progress > {log} 2>&1"
