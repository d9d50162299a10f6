"""Kernels of the long-wave preconditioner columns (``fsd.operators.longwave``)."""

import math

import numpy as np
from numba import njit


@njit(cache=True)
def scatter_columns(T, E, m0, m1, rows, B):
    """Write columns 4 m0 … 4 m1 of U into the rows ``rows`` of B, in place.

    T (N, nk, 2) holds cos and sin of k_m·x_p, E (nk, 2, 3) the two unit vectors
    transverse to each k_m; column 4 (m − m0) + 2a + b of B gets T[p, m, a] E[m, b, d]
    in row rows[3p + d].  Other rows of B are left as they are.
    """
    n = T.shape[0]
    for p in range(n):
        for d in range(3):
            row = rows[3 * p + d]
            for m in range(m0, m1):
                c = 4 * (m - m0)
                for a in range(2):
                    t = T[p, m, a]
                    for b in range(2):
                        B[row, c + 2 * a + b] = t * E[m, b, d]


@njit(cache=True)
def mode_table(theta, ns, nmax, T):
    """cos and sin of k_m·x_p = Σ_d n_md θ_pd into T (N, nk, 2), in place.

    θ_pd = b_d·x_p with b_d the reciprocal basis vectors and n_m (nk, 3) the
    integer indices of the wave vectors (|n|∞ ≤ nmax).  The phase factors
    e^{i j θ_pd} are built by products from one cosine and sine per particle
    and direction, so each mode costs two complex products instead of a
    cosine and a sine.
    """
    n = theta.shape[0]
    w = 2 * nmax + 1
    re = np.empty((3, w))
    im = np.empty((3, w))
    for p in range(n):
        for d in range(3):
            c = math.cos(theta[p, d])
            s = math.sin(theta[p, d])
            re[d, nmax] = 1.0
            im[d, nmax] = 0.0
            for j in range(1, nmax + 1):
                a = re[d, nmax + j - 1]
                b = im[d, nmax + j - 1]
                re[d, nmax + j] = a * c - b * s
                im[d, nmax + j] = a * s + b * c
                re[d, nmax - j] = re[d, nmax + j]
                im[d, nmax - j] = -im[d, nmax + j]
        for m in range(ns.shape[0]):
            i0 = ns[m, 0] + nmax
            i1 = ns[m, 1] + nmax
            i2 = ns[m, 2] + nmax
            a = re[0, i0] * re[1, i1] - im[0, i0] * im[1, i1]
            b = re[0, i0] * im[1, i1] + im[0, i0] * re[1, i1]
            T[p, m, 0] = a * re[2, i2] - b * im[2, i2]
            T[p, m, 1] = a * im[2, i2] + b * re[2, i2]
