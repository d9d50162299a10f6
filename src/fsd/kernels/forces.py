"""Interparticle pair forces (pure numba kernels)."""

import numpy as np
from numba import njit


@njit(cache=True)
def exponential_repulsion(n, i, j, d, r, F0, kappa, gap_cut):
    """Repulsion F0 exp(-kappa h) along the line of centres, h = r - 2.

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
        mag = F0 * np.exp(-kappa * h)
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
