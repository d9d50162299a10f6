"""Thin wrapper: curve tables of one run (fsd.analysis.figures.data.reduce_run_curves)."""

from pathlib import Path

from fsd.analysis.figures.data import log_to, reduce_run_curves

sm = snakemake  # noqa: F821 (injected by Snakemake)
with log_to(sm.log[0]):
    outputs = {Path(p).stem: p for p in sm.output}
    reduce_run_curves(sm.input[0], outputs, stride=sm.params.stride)
