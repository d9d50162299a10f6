"""A value with its standard error and effective sample count, and error propagation."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from .steady import BlockAverage

__all__ = ["Estimate", "from_block", "ratio", "scale"]


@dataclass(frozen=True)
class Estimate:
    """``value ± stderr``; ``n_eff`` independent samples behind it (NaN if not applicable)."""

    value: float
    stderr: float
    n_eff: float = math.nan

    def as_dict(self) -> dict:
        return asdict(self)


def from_block(b: BlockAverage) -> Estimate:
    return Estimate(b.mean, b.stderr, b.n_eff)


def scale(e: Estimate, factor: float, offset: float = 0.0) -> Estimate:
    """offset + factor · e (exact propagation of a linear map)."""
    return Estimate(offset + factor * e.value, abs(factor) * e.stderr, e.n_eff)


def ratio(num: Estimate, den: Estimate) -> Estimate:
    """num / den for independent estimates (first-order propagation)."""
    if den.value == 0 or not math.isfinite(den.value):
        return Estimate(math.nan, math.nan, math.nan)
    r = num.value / den.value
    rel2 = 0.0
    if num.value != 0:
        rel2 += (num.stderr / num.value) ** 2
    else:
        return Estimate(0.0, abs(num.stderr / den.value), num.n_eff)
    rel2 += (den.stderr / den.value) ** 2
    return Estimate(r, abs(r) * math.sqrt(rel2), min(num.n_eff, den.n_eff))
