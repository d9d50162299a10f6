"""Kernels of the long-wave preconditioner columns (``fsd.operators.longwave``)."""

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
