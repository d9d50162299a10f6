# One run configuration and one simulation per parameter point.


rule run_config:
    """Write the run configuration of one parameter point (YAML, fsd.runs.config keys).

    The text is made here, while the workflow is parsed; the job is one printf
    (a `run:` job costs a Snakemake subprocess, about 3 s, for each of hundreds of
    points).  A changed configuration changes params.text and so reruns the job."""
    output:
        "results/configs/{scene}/{point}.yaml",
    params:
        text=lambda wc: run_config_text(RUNS[f"{wc.scene}/{wc.point}"][1]),
    log:
        "results/logs/configs/{scene}/{point}.log",
    localrule: True
    conda:
        "../envs/fsd.yaml"
    shell:
        "printf '%s' {params.text:q} > {output} && echo 'wrote {output}' > {log}"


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
