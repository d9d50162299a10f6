"""A value with its standard error and effective sample count, and error propagation."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .steady import BlockAverage

__all__ = [
    "Estimate",
    "from_block",
    "ratio",
    "scale",
    "memory_floor",
    "cover",
    "orientation_memory",
    "is_time_average",
]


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


# -- errors that cover: the orientation memory as a floor ---------------------------
#
# The blocking estimate of one run (:func:`.steady.block_average`) sees the
# correlations its window can show.  A window of a few orientation memories
# cannot show them: on the decider's 28 seeds per sign (φ = 0.4, γ̇ = 0.015,
# windows of ~310) the per-run errors were 2–6 times below the spread of the
# runs (χ²/dof 3.6–21, workflow/README.md), because blocking saw τ ≈ 8–12 while
# the seeds' pooled autocorrelation gives τ_int ≈ 20–45.  The memory of every
# quantity of an active suspension is bounded below by that of the
# orientations that drive it, which is measured apart from the run (the
# orientation autocorrelation C_p of long rest runs, :mod:`.d0`) or set by the
# model (τ_r of ABPs).  :func:`memory_floor` turns it into a floor on each
# quantity's τ_int and :func:`cover` into a standard error.

#: Quantities whose memory is that of the first-rank orientation p itself.
FIRST_RANK = frozenset({"polar"})
#: Orientation quantities of the in-plane second-rank part (p_x p_y), which
#: the vorticity turns at the rate γ̇.  Their floor holds while the turn in one
#: memory is below a radian (γ̇τ_2 ≤ 1): on the decider's seeds (γ̇τ_2 ≈
#: 0.5–0.7) the pooled memory of ⟨p_x p_y⟩ is the unturned τ_2 (28 and 44
#: against τ_p/3 = 32 and 45; a floor τ_2/(1 + (γ̇τ_2)²) left χ²/dof at
#: 2.4–2.6), and on the default's seed pairs at γ̇ ≥ 0.1 (γ̇τ_2 ≥ 3) blocking
#: alone covers them (χ²/dof 0.2–0.5; measured 2026-12-22).
IN_PLANE = frozenset({"pxpy", "eta_r_dilute"})
#: The other orientation order parameters: τ_2 at every shear rate (the
#: nematic order's seed pairs at γ̇ = 0.1–1 need a memory of 40–55, τ_p/3 = 46).
ORIENTATION = frozenset({"nematic"}) | FIRST_RANK | IN_PLANE
#: Strains over which a sheared structure renews: the memory of a stress or a
#: dissipation is at most this over γ̇ (where that is below the orientation
#: floor).  Set from the default's seed pairs of shakers at γ̇ = 0.1–3
#: (η_r, N1, N2, Φ_int need γ̇τ ≈ 0.2–3.3 to cover, 2026-12-22); it applies to
#: passive spheres too, which have no orientation floor.
STRAIN_MEMORY = 3.0
#: Scalars that are not time averages of a series (fits, parameters): left as they are.
NOT_TIME_AVERAGES = ("D_", "C_", "msd_fit", "D0", "Pe")


def is_time_average(quantity: str) -> bool:
    return not str(quantity).startswith(NOT_TIME_AVERAGES)


def memory_floor(quantity: str, tau_p: float, shear_rate: float) -> float:
    """Floor on the integrated correlation time of ``quantity`` (time units).

    ``tau_p``: the orientation memory (C_p(τ_p) = 1/e; for ABPs τ_r, since
    C_p = exp(−t/τ_r)); NaN for passive spheres.  Under rotational diffusion
    the second-rank order (p p) forgets three times faster than p
    (C_l ∝ exp(−l(l+1) D_r t)), so τ_2 = τ_p/3.  Orientation order
    (:data:`ORIENTATION`): τ_p for ``polar`` (:data:`FIRST_RANK`), τ_2 for
    the rest, except the in-plane part (:data:`IN_PLANE`), floored only while
    γ̇τ_2 ≤ 1.  Stresses and dissipations (every other quantity): the smaller
    of τ_2 and :data:`STRAIN_MEMORY`/γ̇ (at rest τ_2; passive spheres
    :data:`STRAIN_MEMORY`/γ̇).
    """
    has_p = bool(tau_p > 0 and math.isfinite(tau_p))
    gd = abs(float(shear_rate)) if math.isfinite(float(shear_rate)) else 0.0
    t2 = tau_p / 3.0 if has_p else 0.0
    if quantity in ORIENTATION:
        if not has_p:
            return 0.0
        if quantity in FIRST_RANK:
            return float(tau_p)
        if quantity in IN_PLANE and gd * t2 > 1.0:
            return 0.0
        return float(t2)
    strain = STRAIN_MEMORY / gd if gd > 0 else math.inf
    if not has_p:
        return float(strain) if math.isfinite(strain) else 0.0
    return float(min(t2, strain))


def cover(stderr: float, n_eff: float, window: float, tau_floor: float) -> tuple[float, float]:
    """(standard error, n_eff) of a window mean whose memory is at least ``tau_floor``.

    ``stderr`` and ``n_eff`` are the blocking estimate's; the window's sample
    variance is stderr²·n_eff and its blocking memory τ_b = window/(2 n_eff).
    With τ = max(τ_b, ``tau_floor``) the variance of the mean is
    var/(1 − c) · 2τ/window: the sample variance of a window of length T
    falls short of the variance by the variance of its mean, a fraction
    c = 2τ/T (capped at 1/2), and n_eff = T/(2τ) (capped at 1 in the error:
    a window shorter than its memory is one sample).  On AR(1) series with
    τ = 100 in windows of 3–5 τ and the floor τ, 2σ intervals cover the
    mean in 95–97 % of series, against 38–40 % for blocking alone
    (tests/test_estimate.py).  Non-finite inputs are returned unchanged.
    """
    vals = (stderr, n_eff, window)
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in vals):
        return stderr, n_eff
    if n_eff <= 0 or window <= 0 or stderr < 0:
        return stderr, n_eff
    var = stderr * stderr * n_eff
    tau = max(window / (2.0 * n_eff), float(tau_floor) if tau_floor > 0 else 0.0)
    c = min(2.0 * tau / window, 0.5)
    neff = window / (2.0 * tau)
    return math.sqrt(var / (1.0 - c) / max(neff, 1.0)), neff


def orientation_memory(kind: str, phi: float, B2: float, tau_r: float, d0_table=None) -> tuple:
    """(τ_p, source) of a run: the orientation memory that floors its errors.

    ABPs: τ_r.  Shakers: ``tau_p`` of a D0 table (:mod:`.d0`: C_p of long
    rest runs fallen to 1/e) at the closest φ, same sign of B2 where there is
    one, scaled by τ_a (τ_p ∝ a/|B2|) to the run's |B2|; without a table (or a
    row) the packaged one.  Passive spheres: no orientation, NaN.
    """
    if kind == "abp":
        return (float(tau_r), "tau_r") if math.isfinite(float(tau_r)) else (math.nan, "")
    if kind != "shaker" or not B2:
        return math.nan, ""
    import pandas as pd

    from .d0 import packaged_d0

    for table, name in ((d0_table, "D0 table"), (None, "packaged D0 table")):
        if table is None:
            if name == "D0 table":
                continue
            table = packaged_d0()
        if "tau_p" not in table.columns or not len(table):
            continue
        t = table[np.isfinite(pd.to_numeric(table["tau_p"], errors="coerce"))]
        if not len(t):
            continue
        same = t[np.sign(t["B2"].astype(float)) == np.sign(B2)]
        t = same if len(same) else t
        dphi = np.abs(t["phi"].astype(float).to_numpy() - float(phi))
        t = t[dphi <= dphi.min() + 1e-9]
        ref = t.iloc[int(np.argmin(np.abs(np.abs(t["B2"].astype(float).to_numpy()) - abs(B2))))]
        tau = float(ref["tau_p"]) * abs(float(ref["B2"])) / abs(float(B2))
        return tau, f"{name}: phi = {float(ref['phi']):g}, B2 = {float(ref['B2']):g}"
    return math.nan, ""
