rule simulate:
    """One simulation per run configuration."""
    input:
        config=f"{config['runs_dir']}/{{run}}.yaml",
    output:
        "results/runs/{run}.nc",
    log:
        "results/logs/simulate/{run}.log",
    benchmark:
        "results/benchmarks/simulate/{run}.tsv"
    threads: config["threads"]
    resources:
        mem_mb=2000,
        runtime=60,
    params:
        version=__import__("fsd").__version__,
    shell:
        "NUMBA_NUM_THREADS={threads} python -m fsd run {input.config} --out {output} "
        "--threads {threads} --resume --no-progress > {log} 2>&1"
