"""Interparticle forces on a configuration in the sheared box."""

from dataclasses import dataclass

import numpy as np

from ..kernels.forces import contact_repulsion


@dataclass(frozen=True)
class PairForces:
    force: np.ndarray  # (N,3) force on each particle
    virial: np.ndarray  # (N,3,3) per-particle -1/2 sum_j r_ij F_ij
    min_gap: float  # smallest surface gap among the pairs searched (inf if none)
    closest: tuple  # (i, j) of the closest pair, or ()
    pairs: object = None  # the PairList searched (gap < max(gap_cut, search))


def repulsion(
    positions,
    box,
    F0: float,
    kappa: float,
    gap_cut: float,
    search: float = 0.25,
    pairs=None,
    *,
    roughness: float = 0.0,
    k_n: float = 0.0,
):
    """The contact law between all pair images with gap h = r - 2 < gap_cut.

    F0 exp(-κ(r - r_col)), r_col = 2 + ``roughness``; below r_col, with a
    collision stiffness ``k_n`` > 0, the spring F0 + k_n (r_col - r) instead
    (``docs/contact_law.md``).  The defaults give F0 exp(-κh).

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
    if roughness < 0.0 or k_n < 0.0:
        raise ValueError(f"repulsion: roughness and k_n must be >= 0, got {roughness}, {k_n}")
    force, virial = contact_repulsion(
        x.shape[0],
        pl.i,
        pl.j,
        pl.d,
        pl.r,
        float(F0),
        float(kappa),
        float(gap_cut),
        2.0 + float(roughness),
        float(k_n),
    )
    if len(pl):
        k = int(np.argmin(pl.r))
        closest = (int(pl.i[k]), int(pl.j[k]))
        return PairForces(force, virial, float(pl.r[k] - 2.0), closest, pl)
    return PairForces(force, virial, float("inf"), (), pl)


def contact_length(F0: float, kappa: float, k_n: float = 0.0) -> float:
    """The length over which the contact force grows by its own size near contact.

    κ⁻¹ for the exponential; with a collision spring k_n > 0 also F0/k_n,
    the compression that adds F0 to the force at r_col; the smaller of the
    two (the adaptive step's approach limit, ``fsd.runs.driver``).
    """
    ell = 1.0 / kappa
    if k_n > 0.0 and F0 > 0.0:
        ell = min(ell, F0 / k_n)
    return ell
