"""Zero-fill incomplete Cholesky, IC(0), and triangular solves (numba).

The factor L is lower triangular with the sparsity pattern of the lower
triangle of A and satisfies (L Lᵀ)_ij = A_ij at every stored (i, j).  Rows of
L are stored in CSR with sorted column indices, the diagonal last.
"""

import numpy as np
from numba import njit


@njit(cache=True)
def ic0(indptr, indices, data):
    """IC(0) of the lower triangle (CSR, sorted columns, diagonal last).

    Returns (values, ok, row): ``ok`` is False when a pivot is not positive,
    and ``row`` is the row where that happened.
    """
    n = indptr.shape[0] - 1
    val = data.copy()
    for i in range(n):
        start = indptr[i]
        end = indptr[i + 1]
        for p in range(start, end - 1):
            k = indices[p]
            # sparse dot of rows i and k of L over columns j < k
            s = val[p]
            a = start
            b = indptr[k]
            bend = indptr[k + 1] - 1  # exclude the diagonal of row k
            while a < p and b < bend:
                ja = indices[a]
                jb = indices[b]
                if ja == jb:
                    s -= val[a] * val[b]
                    a += 1
                    b += 1
                elif ja < jb:
                    a += 1
                else:
                    b += 1
            val[p] = s / val[indptr[k + 1] - 1]
        d = val[end - 1]
        for p in range(start, end - 1):
            d -= val[p] * val[p]
        if not d > 0.0:
            return val, False, i
        val[end - 1] = np.sqrt(d)
    return val, True, -1


@njit(cache=True)
def solve_llt(indptr, indices, val, b):
    """x with L Lᵀ x = b for the CSR factor L (diagonal last in each row).

    ``b`` is (n, m): m right-hand sides at once, so that L is read once for all
    of them.  Keep m small (``IncompleteCholesky.solve`` passes at most
    ``COLUMNS_PER_SWEEP``): each sweep walks all n rows of y.
    """
    n = indptr.shape[0] - 1
    m = b.shape[1]
    y = b.copy()
    for i in range(n):  # L y = b
        for p in range(indptr[i], indptr[i + 1] - 1):
            v = val[p]
            k = indices[p]
            for c in range(m):
                y[i, c] -= v * y[k, c]
        d = val[indptr[i + 1] - 1]
        for c in range(m):
            y[i, c] /= d
    for i in range(n - 1, -1, -1):  # Lᵀ x = y, column-oriented
        d = val[indptr[i + 1] - 1]
        for c in range(m):
            y[i, c] /= d
        for p in range(indptr[i], indptr[i + 1] - 1):
            v = val[p]
            k = indices[p]
            for c in range(m):
                y[k, c] -= v * y[i, c]
    return y


#: right-hand sides per call of ``solve_llt``: a call walks all n rows of its
#: block, which should stay in cache (n × 16 × 8 bytes: 12.6 MB at N = 16384).
#: Measured at N = 16384 (6N = 98304 rows): 0.30 ms per column in blocks of
#: 16, 0.34 in 32, 0.64 in 64 and 0.63 in 128.
COLUMNS_PER_SWEEP = 16
