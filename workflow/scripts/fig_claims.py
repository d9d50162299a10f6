"""Thin wrapper: figure fig_claims (fsd.analysis.figures.fig_claims)."""

from fsd.analysis.figures import fig_claims
from fsd.analysis.figures.data import log_to

sm = snakemake  # noqa: F821 (injected by Snakemake)
with log_to(sm.log[0]):
    fig_claims(sm.input.claims, pdf=sm.output.pdf, png=sm.output.png)
