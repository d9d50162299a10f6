# The verdicts: every claim of the paper (fsd.analysis.claims.CLAIMS) tested on this
# run's merged tables, and the figure of their z-scores (first in the report).
from fsd.analysis import claims as _claims_module


def claims_input(wildcards):
    """The merged tables of every configured figure (named <fig>__<kind>), the per-run
    scalar tables of every run they show (n_eff, steady state, status) and fig:snaps' runs."""
    out = {"code": _claims_module.__file__}
    names, snaps = set(), []
    for fig in CFG.figures:
        for kind, runs in figure_inputs(CFG, fig).items():
            names.update(runs)
            if kind == "runs":
                snaps = [f"results/runs/{name}.nc" for name in runs]
            else:
                out[f"{fig}__{kind}"] = f"results/tables/{fig}/{kind}.csv"
    out["run_scalars"] = [f"results/tables/runs/{name}/scalars.csv" for name in sorted(names)]
    out["snaps"] = snaps
    return out


rule claims:
    """A verdict, z-score and cost to decide for every claim of the paper."""
    input:
        unpack(claims_input),
    output:
        csv="results/claims/claims.csv",
        md="results/claims/claims.md",
    log:
        "results/logs/claims/claims.log",
    params:
        version=VERSION,
        benchmarks="results/benchmarks/simulate",
    localrule: True
    conda:
        "../envs/fsd.yaml"
    script:
        "../scripts/claims.py"


rule fig_claims:
    input:
        code=module_file("fig_claims"),
        claims="results/claims/claims.csv",
    output:
        pdf="results/figures/fig_claims.pdf",
        png=report(
            "results/figures/fig_claims.png", caption="../report/fig_claims.rst", category="Claims"
        ),
    log:
        "results/logs/figures/fig_claims.log",
    params:
        version=VERSION,
    localrule: True
    conda:
        "../envs/fsd.yaml"
    script:
        "../scripts/fig_claims.py"
