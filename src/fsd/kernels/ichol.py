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


@njit(cache=True)
def solve_llt_permuted(indptr, indices, val, perm, inv, b):
    """``solve_llt`` for one right-hand side b (n,) given in the original
    order: y = b[perm] solved in the factor's order and returned as y[inv],
    the same operations on the same numbers (bitwise ``IncompleteCholesky.
    solve``'s gather, solve and scatter), in one call."""
    n = indptr.shape[0] - 1
    y = np.empty(n)
    for i in range(n):
        y[i] = b[perm[i]]
    for i in range(n):  # L y = b
        acc = y[i]
        for p in range(indptr[i], indptr[i + 1] - 1):
            acc -= val[p] * y[indices[p]]
        y[i] = acc / val[indptr[i + 1] - 1]
    for i in range(n - 1, -1, -1):  # Lᵀ x = y, column-oriented
        yi = y[i] / val[indptr[i + 1] - 1]
        y[i] = yi
        for p in range(indptr[i], indptr[i + 1] - 1):
            k = indices[p]
            y[k] -= val[p] * yi
    out = np.empty(n)
    for j in range(n):
        out[j] = y[inv[j]]
    return out


#: right-hand sides per call of ``solve_llt``: a call walks all n rows of its
#: block, which should stay in cache (n × 16 × 8 bytes: 12.6 MB at N = 16384).
#: Measured at N = 16384 (6N = 98304 rows): 0.30 ms per column in blocks of
#: 16, 0.34 in 32, 0.64 in 64 and 0.63 in 128.
COLUMNS_PER_SWEEP = 16


@njit(cache=True)
def permuted_lower(indptr, indices, data, perm, inv):
    """The lower triangle of P A Pᵀ in CSR with sorted columns, for A in CSR
    without duplicates: row r is row perm[r] of A, column c becomes inv[c],
    entries kept if inv[c] ≤ r, values copied (explicit zeros too).  This is
    what scipy's ``A[perm][:, perm]``, ``tril`` and ``sort_indices`` give,
    entry for entry, without their Python (they were most of the
    preconditioner's build at N = 128)."""
    n = perm.shape[0]
    ptr = np.zeros(n + 1, dtype=np.int64)
    for r in range(n):
        i = perm[r]
        c = 0
        for q in range(indptr[i], indptr[i + 1]):
            if inv[indices[q]] <= r:
                c += 1
        ptr[r + 1] = ptr[r] + c
    idx = np.empty(ptr[n], dtype=np.int64)
    val = np.empty(ptr[n])
    for r in range(n):
        i = perm[r]
        lo = ptr[r]
        k = lo
        for q in range(indptr[i], indptr[i + 1]):
            c = inv[indices[q]]
            if c <= r:
                w = k  # insertion sort by the new column (rows are short)
                while w > lo and idx[w - 1] > c:
                    idx[w] = idx[w - 1]
                    val[w] = val[w - 1]
                    w -= 1
                idx[w] = c
                val[w] = data[q]
                k += 1
    return ptr, idx, val


@njit(cache=True)
def bsr_plus_diagonal(indptr, indices, data, diag):
    """CSR of B + diag(diag) for a BSR matrix B of square blocks (sorted block
    columns): rows in order, columns sorted, the sum on the diagonal, and the
    entries that are exactly zero dropped.  Entry for entry what scipy's
    ``csr_matrix(B) + diags(diag)`` gives (its sum drops zeros), without its
    Python."""
    nb = indptr.shape[0] - 1
    R = data.shape[1]
    n = nb * R
    ptr = np.zeros(n + 1, dtype=np.int64)
    cap = indices.shape[0] * R * R
    idx = np.empty(cap, dtype=np.int64)
    val = np.empty(cap)
    k = 0
    for ib in range(nb):
        for a in range(R):
            row = ib * R + a
            for q in range(indptr[ib], indptr[ib + 1]):
                c0 = indices[q] * R
                for b in range(R):
                    v = data[q, a, b]
                    if c0 + b == row:
                        v = v + diag[row]
                    if v != 0.0:
                        idx[k] = c0 + b
                        val[k] = v
                        k += 1
            ptr[row + 1] = k
    return ptr, idx[:k].copy(), val[:k].copy()
