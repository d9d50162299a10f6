"""Thin wrapper: scalar and time-series tables of one run (fsd.analysis.figures.data.reduce_run)."""

from fsd.analysis.figures.data import log_to, reduce_run

sm = snakemake  # noqa: F821 (injected by Snakemake)
with log_to(sm.log[0]):
    reduce_run(
        sm.input[0], sm.output.scalars, sm.output.samples, sm.output.frames, groups=sm.params.groups
    )
