"""Thin wrapper: D0 of one long rest run (fsd.analysis.figures.data.reduce_run_d0)."""

from fsd.analysis.figures.data import log_to, reduce_run_d0

sm = snakemake  # noqa: F821 (injected by Snakemake)
with log_to(sm.log[0]):
    reduce_run_d0(sm.input[0], sm.output.row, sm.output.curves, groups=sm.params.groups)
