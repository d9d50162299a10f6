"""Reuse of the saddle-point preconditioner across the solves of a run.

The preconditioner of ``fsd.model.saddle`` (the incomplete Cholesky factor
of the near-contact R_FU and the long-wave Woodbury factors) costs about as
much to build as the far-field products of a warm-started solve, and it
changes little from one step to the next.  It is only a preconditioner: a
solve with the factors of an earlier configuration still meets the GMRES
tolerance against the operator of its own configuration; only the number of
iterations can grow.  ``PreconditionerReuse`` keeps the factors for up to
``every`` solves and builds new ones at the next solve when

- ``every`` solves have used them, or
- a solve needed more than ``ref + 1`` iterations, where
  ``ref`` is the larger count of the first two solves with these factors
  (the two solves of a Heun step differ: the predictor starts from the last
  step's solution, the corrector from the predictor's, which is closer), or
- the particle number changed.

Measured (N = 128, φ = 0.4, shakers, t = 3–6, 2026-12-17): at γ̇ = 0.01 the
kept factors cost no iterations (predictor 3.2, corrector 0.9 per solve with
either); at γ̇ = 1, where contacts change within a few steps, the predictor
took 4.9 iterations instead of 3.9 with new factors at every solve, and the
run was still cheaper (23.5 against 28.6 CPU-s for t = 6).

The schedule depends only on the solve count and the iteration counts, which
are themselves reproducible, so a run is deterministic.  For a resumed run
to repeat an uninterrupted one bitwise, its checkpoint holds ``to_arrays()``:
the positions and tilt the factors were built at and the counters; the
factors are then rebuilt from those positions (``fsd.model.solve.
rebuild_preconditioner``), by the same code from the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .saddle import PreconditionerFactors

#: solves per preconditioner at most (measured in bench/throughput.py and
#: bench/README.md, "Throughput of a run")
DEFAULT_EVERY = 8


def extrapolate(z, z_before, weight: float, gain: float = 1.0):
    """The warm start z + gain · weight (z − z_before) of the next solve, from
    the solutions of the last two states (weight = next step / last step):
    with gain 1 linear extrapolation in time, a guess off by O(Δt²) instead of
    O(Δt) where the solution is smooth in time.  ``z`` itself when either is
    missing or their sizes differ."""
    if z is None or z_before is None or np.shape(z) != np.shape(z_before):
        return z
    if not math.isfinite(weight) or weight <= 0.0 or gain <= 0.0:
        return z
    return z + (gain * weight) * (z - z_before)


def trend_step(z, z1, z2, tau1: float, tau2: float, h: float):
    """The step d of the warm start z + gain · d of the next solve, a time h
    after the solution z, from z and the solutions z1, z2 of the two states
    before it, at times tau1, tau2 (< 0) relative to z's: the least-squares
    line through the three (τ, z) evaluated at h, minus z.

    The last solves each carry an error of the order of the GMRES tolerance;
    the two-point extrapolation z + w (z − z1) adds them up with weights
    (1 + w, −w), √5 times one error for w = 1, which left the predictor's
    initial residual at 3–6× the tolerance (N = 128, φ = 0.4, γ̇ = 0.01); the
    line through three states weights them (4/3, 1/3, −2/3) (√21/3 ≈ 1.5)
    at the cost of an O(Δt²) bias where the solution curves.  Measured
    (bench/throughput.py, bench/README.md, "Throughput of a run",
    2026-12-21): far-field applies per step 7.85 → 6.0 at N = 128 and
    7.2 → 6.1 at N = 1024 (shakers, φ = 0.4, γ̇ = 0.01), 9.4 → 8.6 at
    γ̇ = 1 (t = 3–6).  None when a solution is missing or the sizes or times
    do not fit."""
    if z is None or z1 is None or z2 is None:
        return None
    if not (np.shape(z) == np.shape(z1) == np.shape(z2)):
        return None
    taus = (0.0, float(tau1), float(tau2))
    if not all(math.isfinite(t) for t in taus) or not (h > 0.0 and tau2 < tau1 < 0.0):
        return None
    mean = sum(taus) / 3.0
    spread = sum((t - mean) ** 2 for t in taus)
    c1 = 1.0 / 3.0 + (h - mean) * (taus[1] - mean) / spread
    c2 = 1.0 / 3.0 + (h - mean) * (taus[2] - mean) / spread
    # Σ c = 1, so the fit at h minus z is c1 (z1 − z) + c2 (z2 − z)
    return c1 * (z1 - z) + c2 * (z2 - z)


def gain_along(z_new, z, d) -> float:
    """``extrapolation_gain`` for a step d of ``trend_step``: the projection
    of z_new − z on d, in [0, 1] (1 when d is zero or missing)."""
    if z_new is None or d is None or np.shape(z_new) != np.shape(d):
        return 1.0
    dd = float(d @ d)
    if not dd > 0.0:
        return 1.0
    return float(min(1.0, max(0.0, float((z_new - z) @ d) / dd)))


def extrapolation_gain(z_new, z, z_before, weight: float) -> float:
    """The gain in [0, 1] that would have put ``extrapolate`` closest to the
    solution ``z_new`` of the solve it started: the projection of z_new − z on
    the extrapolation step.  Where the solution is smooth in time it is near 1;
    where it decorrelates within a step (contacts under strong shear, measured
    at φ = 0.4, γ̇ = 1: a full extrapolation cost more iterations than none)
    it falls, and the next guess extrapolates less."""
    if z_new is None or extrapolate(z, z_before, weight) is z:
        return 1.0
    d = weight * (z - z_before)
    dd = float(d @ d)
    if not dd > 0.0:
        return 1.0
    return float(min(1.0, max(0.0, float((z_new - z) @ d) / dd)))


@dataclass(frozen=True)
class ReuseState:
    """The schedule's state: factors, where they were built, counters."""

    factors: PreconditionerFactors | None = None
    x: np.ndarray | None = None  # positions the factors were built at
    L: np.ndarray | None = None  # box sides and tilt they were built in
    tilt: float = math.nan
    age: int = 0  # solves that used these factors
    first: int = -1  # the most iterations of the first two of them (-1: none yet)
    last: int = -1  # iterations of the latest


class PreconditionerReuse:
    """When to build the preconditioner anew (module docstring)."""

    def __init__(self, every: int = DEFAULT_EVERY):
        if int(every) < 1:
            raise ValueError(f"PreconditionerReuse: every must be >= 1, got {every}")
        self.every = int(every)
        self.state = ReuseState()
        self.builds = 0  # preconditioners built through this object

    def _due(self, n: int) -> bool:
        s = self.state
        if s.factors is None or s.factors.n != n or s.age >= self.every:
            return True
        return s.age > 2 and s.last > s.first + 1

    def factors(self, n: int) -> PreconditionerFactors | None:
        """The factors for the next solve of N = ``n`` particles, or None:
        build new ones (and report them with ``built``)."""
        return None if self._due(n) else self.state.factors

    def built(self, factors: PreconditionerFactors, x, box) -> None:
        """New factors, built at positions ``x`` in ``box``."""
        self.builds += 1
        self.state = ReuseState(
            factors=factors,
            x=np.array(x, dtype=np.float64),
            L=np.array(box.L, dtype=np.float64),
            tilt=float(box.tilt),
        )

    def record(self, iterations: int) -> None:
        """A solve with the current factors took ``iterations``."""
        s = self.state
        it = int(iterations)
        first = max(s.first, it) if s.age < 2 else s.first
        self.state = replace(s, age=s.age + 1, first=first, last=it)

    def discard(self) -> None:
        """Build new factors at the next solve."""
        self.state = ReuseState()

    # -- snapshots and checkpoints -------------------------------------------
    def snapshot(self) -> ReuseState:
        return self.state  # immutable: holding it is a snapshot

    def restore(self, state: ReuseState) -> None:
        self.state = state

    def to_arrays(self, state: ReuseState | None = None) -> dict:
        """What a checkpoint needs to rebuild ``state`` (default: the current one)."""
        s = self.state if state is None else state
        if s.factors is None:
            return {"reuse_age": np.int64(-1)}
        return {
            "reuse_x": s.x,
            "reuse_L": s.L,
            "reuse_tilt": np.float64(s.tilt),
            "reuse_age": np.int64(s.age),
            "reuse_first": np.int64(s.first),
            "reuse_last": np.int64(s.last),
        }

    def from_arrays(self, arrays, rebuild) -> None:
        """Restore the state saved by ``to_arrays``; ``rebuild(x, box)`` returns
        the factors built at positions x in a box.  A checkpoint without the
        keys (written before this schedule existed) starts with new factors."""
        from ..box import Box

        if "reuse_age" not in arrays or int(arrays["reuse_age"]) < 0:
            self.discard()
            return
        x = np.array(arrays["reuse_x"], dtype=np.float64)
        box = Box(np.asarray(arrays["reuse_L"]), float(arrays["reuse_tilt"]))
        self.state = ReuseState(
            factors=rebuild(x, box),
            x=x,
            L=np.array(box.L),
            tilt=float(box.tilt),
            age=int(arrays["reuse_age"]),
            first=int(arrays["reuse_first"]),
            last=int(arrays["reuse_last"]),
        )
