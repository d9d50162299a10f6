"""Interparticle pair forces (pure numba kernels)."""

import numpy as np
from numba import njit


@njit(cache=True)
def contact_repulsion(n, i, j, d, r, F0, kappa, gap_cut, r_col, k_n):
    """The contact law along the line of centres (``docs/contact_law.md``).

    Magnitude, pushing the pair apart, for centre distance r < 2 + gap_cut:

    - F0 exp(-kappa (r - r_col)) for r >= r_col, or for every r when k_n = 0;
    - F0 + k_n (r_col - r) below r_col when k_n > 0 (the collision spring).

    r_col = 2 + roughness (2 for smooth spheres).  With r_col = 2 and k_n = 0
    this is F0 exp(-kappa h), h = r - 2, to the bit.

    For pair images (i, j, d = x_j - x_i) returns the force on every particle
    (n,3) and each particle's interparticle stresslet -1/2 sum_j r_ij F_ij
    (n,3,3), with r_ij = x_i - x_j and F_ij the force on i from j.  Each pair
    contributes +f to one particle and -f to the other (Newton's third law).
    """
    force = np.zeros((n, 3))
    virial = np.zeros((n, 3, 3))
    for p in range(i.shape[0]):
        h = r[p] - 2.0
        if h >= gap_cut or r[p] == 0.0:
            continue
        hc = r[p] - r_col
        if hc < 0.0 and k_n > 0.0:
            mag = F0 - k_n * hc
        else:
            mag = F0 * np.exp(-kappa * hc)
        a = i[p]
        b = j[p]
        for k in range(3):
            fk = -mag * d[p, k] / r[p]  # on a, pointing away from b
            force[a, k] += fk
            force[b, k] -= fk
            for m in range(3):
                # -1/2 r_ab F_ab with r_ab = -d
                w = 0.5 * d[p, m] * fk
                virial[a, m, k] += w
                virial[b, m, k] += w
    return force, virial
