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
- a solve needed more than ``ref + max(2, ref // 2)`` iterations, where
  ``ref`` is the larger count of the first two solves with these factors
  (the two solves of a Heun step differ: the predictor starts from the last
  step's solution, the corrector from the predictor's, which is closer), or
- the particle number changed.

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


def extrapolate(z, z_before, weight: float):
    """The warm start z + weight (z − z_before) of the next solve, from the
    solutions of the last two states (weight = next step / last step): linear
    extrapolation in time, so the guess is off by O(Δt²) instead of O(Δt).
    ``z`` itself when either is missing or their sizes differ."""
    if z is None or z_before is None or np.shape(z) != np.shape(z_before):
        return z
    if not math.isfinite(weight) or weight <= 0.0:
        return z
    return z + weight * (z - z_before)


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
        return s.age > 2 and s.last > s.first + max(2, s.first // 2)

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
