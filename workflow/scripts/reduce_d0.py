"""Thin wrapper: D0 of one long rest run (fsd.analysis.figures.data.reduce_run_d0)."""

from fsd.analysis.figures.data import log_to, reduce_run_d0
from fsd.runs.archive import restore_tables

sm = snakemake  # noqa: F821 (injected by Snakemake)
with log_to(sm.log[0]):
    if "archived" in sm.input.keys():  # the run archive holds them (fsd.runs.archive)
        print("\n".join(map(str, restore_tables(sm.input.archived, list(sm.output)))))
    else:
        reduce_run_d0(sm.input.trajectory, sm.output.row, sm.output.curves, groups=sm.params.groups)
