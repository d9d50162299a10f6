"""Interparticle forces on a configuration in the sheared box."""

from dataclasses import dataclass

import numpy as np

from ..kernels.forces import exponential_repulsion


@dataclass(frozen=True)
class PairForces:
    force: np.ndarray  # (N,3) force on each particle
    virial: np.ndarray  # (N,3,3) per-particle -1/2 sum_j r_ij F_ij
    min_gap: float  # smallest surface gap among the pairs searched (inf if none)
    closest: tuple  # (i, j) of the closest pair, or ()
    pairs: object = None  # the PairList searched (gap < max(gap_cut, search))


def repulsion(
    positions, box, F0: float, kappa: float, gap_cut: float, search: float = 0.25, pairs=None
):
    """F0 exp(-κh) between all pair images with gap h < gap_cut.

    Pairs are searched out to a gap of max(gap_cut, search), so that the
    minimum gap is reported even when no pair feels the force.  ``pairs``: a
    pair list of these positions in this box reaching at least that far, used
    instead of the search.
    """
    x = np.asarray(positions, dtype=np.float64)
    reach = 2.0 + max(gap_cut, search)
    if pairs is not None and pairs.cutoff >= reach:
        pl = pairs.within(reach)
    else:
        pl = box.pairs(x, reach)
    force, virial = exponential_repulsion(
        x.shape[0], pl.i, pl.j, pl.d, pl.r, float(F0), float(kappa), float(gap_cut)
    )
    if len(pl):
        k = int(np.argmin(pl.r))
        closest = (int(pl.i[k]), int(pl.j[k]))
        return PairForces(force, virial, float(pl.r[k] - 2.0), closest, pl)
    return PairForces(force, virial, float("inf"), (), pl)
