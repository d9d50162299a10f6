"""Thin wrapper: curve tables of one run (fsd.analysis.figures.data.reduce_run_curves)."""

from pathlib import Path

from fsd.analysis.figures.data import log_to, reduce_run_curves
from fsd.runs.archive import restore_tables

sm = snakemake  # noqa: F821 (injected by Snakemake)
with log_to(sm.log[0]):
    if "archived" in sm.input.keys():  # the run archive holds them (fsd.runs.archive)
        print("\n".join(map(str, restore_tables(sm.input.archived, list(sm.output)))))
    else:
        outputs = {Path(p).stem: p for p in sm.output}
        reduce_run_curves(sm.input.trajectory, outputs, stride=sm.params.stride)
