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
    """One simulation; NUMBA_NUM_THREADS and --threads follow the rule's threads.

    Under SLURM (SLURM_JOB_ID set) the run gets --max-wall: the job's runtime
    less a margin (max_wall_seconds), so it stops with a checkpoint (exit 75)
    before the time limit, and the profile's retries continue it (--resume).
    Exit 3 is a physical failure with the trajectory written (status 'failed'):
    the job succeeds, the failure is in the log and in results/tables/failures.csv."""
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
        max_wall=lambda wc, resources: max_wall_seconds(resources.runtime),
    conda:
        "../envs/fsd.yaml"
    shell:
        "date -u +'== %F %T UTC: fsd run' >> {log}; "
        "NUMBA_NUM_THREADS={threads} OMP_NUM_THREADS={threads} '{params.python}' -m fsd run "
        "{input} --out {output} --threads {threads} --resume --no-progress "
        "${{SLURM_JOB_ID:+--max-wall {params.max_wall}}} >> {log} 2>&1 "
        "|| {{ status=$?; [ $status -eq 3 ] || exit $status; "
        "echo 'a failed run: its trajectory is kept, marked failed' >> {log}; }}"


rule failures:
    """Runs that stopped on a physical failure (overlap, GMRES, adaptive step at its
    floor): one row each with the reason, for the report (empty when every run is complete)."""
    input:
        [run_record(name) for name in sorted(set(FIGURE_RUNS + D0_RUNS))],
    output:
        report(
            "results/tables/failures.csv", caption="../report/failures.rst", category="Runs"
        ),
    log:
        "results/logs/failures.log",
    localrule: True
    run:
        from fsd.analysis.figures.data import list_failures

        list_failures(list(input), output[0], log=log[0])
