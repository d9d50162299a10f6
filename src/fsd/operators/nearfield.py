"""Sparse pairwise lubrication operator R_lub = Σ_pairs (R2B − R2B∞) (physics.md §4, §6).

Every pair and every periodic image closer than ``r_lub`` in the sheared box
(``Box.pairs``) contributes its 22×22 lubrication block, built from the
lubrication-only scalars (``fsd.operators.resistance``) and the tensor forms of
``fsd.kernels.lubrication``.  A particle interacting with its own image
(i == j rows in tiny boxes) adds all four 11×11 parts of the block to its
diagonal block: the listed image pair (i, i + n) contributes its (1, 1) and
(1, 2) parts, and the unlisted mirror pair (i − n, i) its (2, 1) and (2, 2) parts.

Convention (§6): rows (−F^H, −L^H, −S^H), columns (U − U∞, Ω − Ω∞, −E∞), per
particle [translation (3), rotation (3), strain (5 packed)].  The four blocks
are stored as scipy BSR matrices:

- ``R_FU`` (6N × 6N), ``R_FE`` (6N × 5N), ``R_SU`` (5N × 6N), ``R_SE`` (5N × 5N),

with R_SU = R_FEᵀ and R_FU, R_SE symmetric (the packing is orthonormal, so the
transpose is the stresslet contraction).  scipy's BSR product was measured
against a numba matrix-free product in ``bench/bench_nearfield.py``; BSR is used.
"""

from __future__ import annotations

import numba
import numpy as np
import scipy.sparse as sp
from numba import njit, prange

from ..kernels import lubrication as _lub
from . import resistance as _res

#: Pairs closer than this feed the preconditioner's near-contact R_FU (physics.md §4).
R_PRECOND = 2.1
#: From this N the blocks are filled, and R_FU V is applied, on numba's threads
#: (when it has more than one).
PARALLEL_THRESHOLD = 1024


@njit(cache=True, inline="always")  # in the per-pair loops
def _pair_block(
    p, d, r, h_min, r_lub, t_knots, coef, sing, below, below_sing, s0, hs, coef_rinf, B, sc, blk, du
):
    """The 22×22 lubrication block of pair p into blk (sc, du: scratch)."""
    s = r[p]
    for k in range(3):
        du[k] = d[p, k] / s
    _lub.lubrication_scalars(
        s, h_min, r_lub, t_knots, coef, sing, below, below_sing, s0, hs, coef_rinf, sc
    )
    _lub.pair_resistance_fast(du, sc, B, blk)


@njit(cache=True, inline="always")  # in the per-pair loops
def _pair_half(
    p, d, r, h_min, r_lub, t_knots, coef, sing, below, below_sing, s0, hs, coef_rinf, B, sc, h,
    du, w22, bd, pdd, ed, hY, bb,
):  # fmt: skip
    """The (1, 1) and (1, 2) parts of pair p's block into h (2, 11, 11)
    (``lubrication.pair_resistance_half``; the rest: scratch, allocated once
    per fill rather than once per pair)."""
    s = r[p]
    for k in range(3):
        du[k] = d[p, k] / s
    _lub.lubrication_scalars_into(
        s, h_min, r_lub, t_knots, coef, sing, below, below_sing, s0, hs, coef_rinf, sc, w22
    )
    _lub.pair_resistance_half_into(du, sc, B, h, bd, pdd, ed, hY, bb)


@njit(cache=True, inline="always")  # in the per-pair loops
def _set_half_both(h, q, qf, dFU, dFE, dSU, dSE):
    """Write the 11×11 part h into block slot q, and into slot qf with its
    entries odd in d negated (rows or columns 0–2 against the rest: the (2, ·)
    parts), in loops over the sub-blocks of one parity each (no branch per
    entry)."""
    for a in range(3):
        for b in range(3):
            v = h[a, b]
            dFU[q, a, b] = v
            dFU[qf, a, b] = v
        for b in range(3, 6):
            v = h[a, b]
            dFU[q, a, b] = v
            dFU[qf, a, b] = -v
        for b in range(5):
            v = h[a, 6 + b]
            dFE[q, a, b] = v
            dFE[qf, a, b] = -v
    for a in range(3, 6):
        for b in range(3):
            v = h[a, b]
            dFU[q, a, b] = v
            dFU[qf, a, b] = -v
        for b in range(3, 6):
            v = h[a, b]
            dFU[q, a, b] = v
            dFU[qf, a, b] = v
        for b in range(5):
            v = h[a, 6 + b]
            dFE[q, a, b] = v
            dFE[qf, a, b] = v
    for a in range(5):
        for b in range(3):
            v = h[6 + a, b]
            dSU[q, a, b] = v
            dSU[qf, a, b] = -v
        for b in range(3, 6):
            v = h[6 + a, b]
            dSU[q, a, b] = v
            dSU[qf, a, b] = v
        for b in range(5):
            v = h[6 + a, 6 + b]
            dSE[q, a, b] = v
            dSE[qf, a, b] = v


@njit(cache=True, inline="always")  # in the per-pair loops
def _add_diagonal_parts(h0, A, a, b):
    """A[a] += h0 and A[b] += h0 with its entries odd in d negated, in loops
    over the parts of one parity each (no branch per entry)."""
    for u in range(3):
        for v in range(3):
            w = h0[u, v]
            A[a, u, v] += w
            A[b, u, v] += w
        for v in range(3, 11):
            w = h0[u, v]
            A[a, u, v] += w
            A[b, u, v] += -w
    for u in range(3, 11):
        for v in range(3):
            w = h0[u, v]
            A[a, u, v] += w
            A[b, u, v] += -w
        for v in range(3, 11):
            w = h0[u, v]
            A[a, u, v] += w
            A[b, u, v] += w


@njit(cache=True, inline="always")  # in the per-pair loops
def _add_part(blk, ro, co, q, dFU, dFE, dSU, dSE):
    """Add the 11×11 part (ro, co) of blk to block slot q."""
    for a in range(6):
        for b in range(6):
            dFU[q, a, b] += blk[ro + a, co + b]
        for b in range(5):
            dFE[q, a, b] += blk[ro + a, co + 6 + b]
    for a in range(5):
        for b in range(6):
            dSU[q, a, b] += blk[ro + 6 + a, co + b]
        for b in range(5):
            dSE[q, a, b] += blk[ro + 6 + a, co + 6 + b]


@njit(cache=True, inline="always")  # in the per-pair loops
def _set_part(blk, ro, co, q, dFU, dFE, dSU, dSE):
    """Write the 11×11 part (ro, co) of blk into block slot q."""
    for a in range(6):
        for b in range(6):
            dFU[q, a, b] = blk[ro + a, co + b]
        for b in range(5):
            dFE[q, a, b] = blk[ro + a, co + 6 + b]
    for a in range(5):
        for b in range(6):
            dSU[q, a, b] = blk[ro + 6 + a, co + b]
        for b in range(5):
            dSE[q, a, b] = blk[ro + 6 + a, co + 6 + b]


@njit(cache=True)
def _fill_blocks(
    d,
    r,
    pos_ii,
    pos_ij,
    pos_ji,
    pos_jj,
    h_min,
    r_lub,
    t_knots,
    coef,
    sing,
    below,
    below_sing,
    s0,
    hs,
    coef_rinf,
    B,
    dFU,
    dFE,
    dSU,
    dSE,
):
    """Accumulate the 22×22 lubrication block of every pair into the block arrays."""
    sc = np.empty(22)
    blk = np.empty((22, 22))
    du = np.empty(3)
    for p in range(r.shape[0]):
        _pair_block(
            p, d, r, h_min, r_lub, t_knots, coef, sing, below, below_sing, s0, hs, coef_rinf,
            B, sc, blk, du,
        )  # fmt: skip
        for part in range(4):  # one loop body, not four inlined copies
            if part == 0:
                q, ro, co = pos_ii[p], 0, 0
            elif part == 1:
                q, ro, co = pos_ij[p], 0, 11
            elif part == 2:
                q, ro, co = pos_ji[p], 11, 0
            else:
                q, ro, co = pos_jj[p], 11, 11
            _add_part(blk, ro, co, q, dFU, dFE, dSU, dSE)


@njit(cache=True, inline="always")  # in the fills below
def _fill_owned(
    p0, p1, d, r, i, j, pos_ij, pos_ji, h_min, r_lub, t_knots, coef, sing, below, below_sing,
    s0, hs, coef_rinf, B, dFU, dFE, dSU, dSE, A,
):  # fmt: skip
    """Pairs p0 … p1 − 1: their off-diagonal slots written, their diagonal parts
    summed into A (n, 11, 11)."""
    sc = np.empty(22)
    h = np.empty((2, 11, 11))
    du = np.empty(3)
    w22 = np.empty(22)
    bd = np.empty((5, 3))
    pdd = np.empty(5)
    ed = np.empty((3, 3))
    hY = np.empty((5, 3))
    bb = np.empty((5, 5))
    A[:] = 0.0
    for p in range(p0, p1):
        _pair_half(
            p, d, r, h_min, r_lub, t_knots, coef, sing, below, below_sing, s0, hs,
            coef_rinf, B, sc, h, du, w22, bd, pdd, ed, hY, bb,
        )  # fmt: skip
        _set_half_both(h[1], pos_ij[p], pos_ji[p], dFU, dFE, dSU, dSE)
        _add_diagonal_parts(h[0], A, i[p], j[p])


@njit(cache=True, inline="always")  # in the fills below
def _set_diagonal(k, diag, acc, dFU, dFE, dSU, dSE):
    """Diagonal slot of particle k: the sum of the acc[t, k]."""
    tot = np.zeros((11, 11))
    for t in range(acc.shape[0]):
        for u in range(11):
            for v in range(11):
                tot[u, v] += acc[t, k, u, v]
    _set_part(tot, 0, 0, diag[k], dFU, dFE, dSU, dSE)


@njit(cache=True)
def _fill_blocks_owned(
    d, r, i, j, pos_ij, pos_ji, diag, h_min, r_lub, t_knots, coef, sing, below, below_sing, s0,
    hs, coef_rinf, B, dFU, dFE, dSU, dSE, acc,
):  # fmt: skip
    """``_fill_blocks`` for pairs that each own their two off-diagonal slots (no
    repeated images, no self pairs), serial: those slots are written, the
    diagonal parts summed into acc[0] (n, 11, 11) and then written.  Every slot
    is written, so the block arrays need no zeroing; the sums are those of
    ``_fill_blocks`` in the same order (bitwise the same operator), and only
    the (1, ·) parts of each pair block are computed (``lubrication.
    pair_resistance_half``; the (2, ·) parts are their exact sign flips).
    Measured (N = 1024, φ = 0.4, one thread, 2026-12-18, loaded machine): 28–30 ms
    against 38–41 ms with the zeroing, the full blocks and the scattered sums of
    ``_fill_blocks``."""
    _fill_owned(
        0, r.shape[0], d, r, i, j, pos_ij, pos_ji, h_min, r_lub, t_knots, coef, sing, below,
        below_sing, s0, hs, coef_rinf, B, dFU, dFE, dSU, dSE, acc[0],
    )  # fmt: skip
    for k in range(diag.shape[0]):
        _set_diagonal(k, diag, acc, dFU, dFE, dSU, dSE)


@njit(cache=True, parallel=True)
def _fill_blocks_parallel(
    d, r, i, j, pos_ij, pos_ji, diag, h_min, r_lub, t_knots, coef, sing, below, below_sing, s0,
    hs, coef_rinf, B, dFU, dFE, dSU, dSE, acc,
):  # fmt: skip
    """``_fill_blocks_owned`` on threads: each thread sums its pairs' diagonal
    parts into its own acc[t] (n, 11, 11), and a pass over particles adds the
    acc[t] into the diagonal slots ``diag``."""
    nt = acc.shape[0]
    npairs = r.shape[0]
    for t in prange(nt):
        _fill_owned(
            t * npairs // nt, (t + 1) * npairs // nt, d, r, i, j, pos_ij, pos_ji, h_min, r_lub,
            t_knots, coef, sing, below, below_sing, s0, hs, coef_rinf, B, dFU, dFE, dSU, dSE,
            acc[t],
        )  # fmt: skip
    for k in prange(diag.shape[0]):
        _set_diagonal(k, diag, acc, dFU, dFE, dSU, dSE)


@njit(cache=True)
def _diagonal_slots(indptr, indices):
    """Slot of block (k, k) in each block row k."""
    n = indptr.shape[0] - 1
    out = np.empty(n, dtype=np.int64)
    for k in range(n):
        out[k] = _find(indices, indptr[k], indptr[k + 1], k)
    return out


def _scipy_index(indptr, indices):
    """BSR index arrays as int32 when they fit: scipy keeps int32 indices then,
    and handing it int32 spares the check and the copy of each constructor."""
    if indices.shape[0] < 2**31 - 1:
        return indptr.astype(np.int32), indices.astype(np.int32)
    return indptr, indices


@njit(cache=True)
def _bsr_matvec(indptr, indices, data, x, out):
    """out = A x for a BSR matrix, each entry summed from zero block by block
    and column by column: the order of scipy's ``bsr_matvec``, so the product
    is bitwise scipy's (``tests/test_nearfield.py``), without the Python of
    scipy's ``@`` (its checks cost more than the product at N = 128)."""
    nrow = indptr.shape[0] - 1
    R = data.shape[1]
    C = data.shape[2]
    for ib in range(nrow):
        for a in range(R):
            acc = 0.0
            for q in range(indptr[ib], indptr[ib + 1]):
                c = C * indices[q]
                for b in range(C):
                    acc += data[q, a, b] * x[c + b]
            out[ib * R + a] = acc


@njit(cache=True)
def _bsr_matvec_6(indptr, indices, data, x, out):
    """``_bsr_matvec`` for blocks of six rows (R_FU, R_FE): the six rows of a
    block row summed side by side, each in the same order as there (so bitwise
    the same), which turns one chain of dependent additions into six
    independent ones; the single chain was the product's bottleneck (its
    additions wait on each other, not on memory)."""
    nrow = indptr.shape[0] - 1
    C = data.shape[2]
    for ib in range(nrow):
        a0 = a1 = a2 = a3 = a4 = a5 = 0.0
        for q in range(indptr[ib], indptr[ib + 1]):
            c = C * indices[q]
            for b in range(C):
                xb = x[c + b]
                a0 += data[q, 0, b] * xb
                a1 += data[q, 1, b] * xb
                a2 += data[q, 2, b] * xb
                a3 += data[q, 3, b] * xb
                a4 += data[q, 4, b] * xb
                a5 += data[q, 5, b] * xb
        o = 6 * ib
        out[o] = a0
        out[o + 1] = a1
        out[o + 2] = a2
        out[o + 3] = a3
        out[o + 4] = a4
        out[o + 5] = a5


@njit(cache=True)
def _bsr_matvec_5(indptr, indices, data, x, out):
    """``_bsr_matvec_6`` for blocks of five rows (R_SU, R_SE)."""
    nrow = indptr.shape[0] - 1
    C = data.shape[2]
    for ib in range(nrow):
        a0 = a1 = a2 = a3 = a4 = 0.0
        for q in range(indptr[ib], indptr[ib + 1]):
            c = C * indices[q]
            for b in range(C):
                xb = x[c + b]
                a0 += data[q, 0, b] * xb
                a1 += data[q, 1, b] * xb
                a2 += data[q, 2, b] * xb
                a3 += data[q, 3, b] * xb
                a4 += data[q, 4, b] * xb
        o = 5 * ib
        out[o] = a0
        out[o + 1] = a1
        out[o + 2] = a2
        out[o + 3] = a3
        out[o + 4] = a4


@njit(cache=True, parallel=True)
def _bsr6_apply_parallel(indptr, indices, data, x, out):
    """out = A x for a BSR matrix of 6×6 blocks (R_FU), threaded over block
    rows; each row sums into its own six slots.  The fixed block size and the
    per-row sums are what make it pay: a version with run-time block sizes
    that added into ``out`` took 13.4 ms at N = 16384 against 8.3 ms."""
    nrow = indptr.shape[0] - 1
    for ib in prange(nrow):
        acc = np.zeros(6)
        for q in range(indptr[ib], indptr[ib + 1]):
            c = 6 * indices[q]
            for a in range(6):
                s = 0.0
                for b in range(6):
                    s += data[q, a, b] * x[c + b]
                acc[a] += s
        for a in range(6):
            out[6 * ib + a] = acc[a]


@njit(cache=True)
def _find(indices, lo, hi, c):
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if indices[mid] <= c:
            lo = mid
        else:
            hi = mid
    return lo


@njit(cache=True)
def _structure_kernel(n, i, j):
    """Block rows with sorted, unique columns (diagonal always present) and pair slots."""
    count = np.ones(n, dtype=np.int64)
    P = i.shape[0]
    for p in range(P):
        if i[p] != j[p]:
            count[i[p]] += 1
            count[j[p]] += 1
    start = np.zeros(n + 1, dtype=np.int64)
    for r in range(n):
        start[r + 1] = start[r] + count[r]
    cols = np.empty(start[n], dtype=np.int64)
    fill = start[:n].copy()
    for r in range(n):
        cols[fill[r]] = r
        fill[r] += 1
    for p in range(P):
        if i[p] != j[p]:
            cols[fill[i[p]]] = j[p]
            fill[i[p]] += 1
            cols[fill[j[p]]] = i[p]
            fill[j[p]] += 1
    # sort each row (short: insertion sort) and drop duplicate images of a pair
    indptr = np.zeros(n + 1, dtype=np.int64)
    indices = np.empty(start[n], dtype=np.int64)
    q = 0
    for r in range(n):
        lo = start[r]
        hi = start[r + 1]
        for u in range(lo + 1, hi):
            v = cols[u]
            w = u - 1
            while w >= lo and cols[w] > v:
                cols[w + 1] = cols[w]
                w -= 1
            cols[w + 1] = v
        for u in range(lo, hi):
            if u == lo or cols[u] != cols[u - 1]:
                indices[q] = cols[u]
                q += 1
        indptr[r + 1] = q
    indices = indices[:q].copy()
    pii = np.empty(P, dtype=np.int64)
    pij = np.empty(P, dtype=np.int64)
    pji = np.empty(P, dtype=np.int64)
    pjj = np.empty(P, dtype=np.int64)
    for p in range(P):
        a = i[p]
        b = j[p]
        pii[p] = _find(indices, indptr[a], indptr[a + 1], a)
        pij[p] = _find(indices, indptr[a], indptr[a + 1], b)
        pji[p] = _find(indices, indptr[b], indptr[b + 1], a)
        pjj[p] = _find(indices, indptr[b], indptr[b + 1], b)
    return indptr, indices, pii, pij, pji, pjj


def _structure(n, i, j):
    """Block sparsity (indptr, indices) with all diagonals, and the four block slots per pair."""
    return _structure_kernel(
        int(n), np.ascontiguousarray(i, dtype=np.int64), np.ascontiguousarray(j, dtype=np.int64)
    )


class NearField:
    """Sparse lubrication resistance of N unit spheres in a sheared periodic box.

    ``r_lub`` (default ``resistance.R_LUB`` = 4) is the cutoff beyond which
    lubrication is zero; ``h_min`` (default ``resistance.H_MIN`` = 1e-3) the
    gap at which it saturates (closer pairs, even overlapping ones, get the
    value at h_min).  ``pairs`` is the ``Box.pairs`` list used.

    ``update(positions, box)`` rebuilds the operator for a new configuration
    and reuses the block storage (first-touch page faults of the ~200 MB at
    N = 8192 otherwise cost more than the assembly): matrices taken from the
    object before an update are overwritten by it.
    """

    def __init__(
        self, positions, box, *, r_lub: float = _res.R_LUB, h_min: float = _res.H_MIN, pairs=None
    ):
        s_tab = _res.load_tables()[0]
        if not 2.0 < r_lub <= s_tab[-1]:
            raise ValueError(f"NearField: r_lub must be in (2, {s_tab[-1]}], got {r_lub}")
        if not h_min > 0.0:
            raise ValueError(f"NearField: h_min must be > 0, got {h_min}")
        self.r_lub = float(r_lub)
        self.h_min = float(h_min)
        self._storage = None
        self.update(positions, box, pairs=pairs)

    def update(self, positions, box=None, pairs=None) -> NearField:
        """Rebuild for new positions (and optionally a new box, e.g. a new tilt).

        ``pairs``: a ``Box.pairs`` list of these positions in this box, searched
        with any cutoff (the far field's, say); it is used, instead of a new
        search, when its cutoff is at least ``r_lub``.
        """
        x = np.ascontiguousarray(np.atleast_2d(np.asarray(positions, dtype=np.float64)))
        if box is not None:
            self.box = box
        self.n = x.shape[0]
        if pairs is not None and pairs.cutoff >= self.r_lub:
            self.pairs = pairs.within(self.r_lub)
        else:
            self.pairs = self.box.pairs(x, self.r_lub)
        self.min_distance = float(self.pairs.r.min()) if len(self.pairs) else np.inf
        self._blocks = self._assemble(None, reuse=True)
        self._matrices = None
        return self

    def _scipy(self):
        if self._matrices is None:
            self._matrices = self._bsr(*self._blocks)
        return self._matrices

    # the four blocks as scipy BSR matrices, made when first asked for (the
    # solve itself uses the numba products below)
    @property
    def R_FU(self) -> sp.bsr_matrix:
        return self._scipy()[0]

    @property
    def R_FE(self) -> sp.bsr_matrix:
        return self._scipy()[1]

    @property
    def R_SU(self) -> sp.bsr_matrix:
        return self._scipy()[2]

    @property
    def R_SE(self) -> sp.bsr_matrix:
        return self._scipy()[3]

    def _bsr(self, indptr, indices, dFU, dFE, dSU, dSE):
        n = self.n
        indptr, indices = _scipy_index(indptr, indices)

        def bsr(data, R, C):
            return sp.bsr_matrix((data, indices, indptr), shape=(n * R, n * C), copy=False)

        return bsr(dFU, 6, 6), bsr(dFE, 6, 5), bsr(dSU, 5, 6), bsr(dSE, 5, 5)

    def _buffers(self, nb, reuse, zero=True):
        shapes = ((6, 6), (6, 5), (5, 6), (5, 5))
        if reuse and self._storage is not None and self._storage[0].shape[0] >= nb:
            bufs = [a[:nb] for a in self._storage]
            if zero:
                for a in bufs:
                    a.fill(0.0)
            return bufs
        cap = nb + nb // 10 + 16 if reuse else nb
        store = [(np.zeros if zero else np.empty)((cap,) + s) for s in shapes]
        if reuse:
            self._storage = store
        return [a[:nb] for a in store]

    def _assemble(self, mask, reuse=False):
        n = self.n
        pl = self.pairs
        if mask is None:
            i, j, d, r = pl.i, pl.j, pl.d, pl.r
        else:
            i, j, d, r = pl.i[mask], pl.j[mask], pl.d[mask], pl.r[mask]
        indptr, indices, pii, pij, pji, pjj = _structure(n, i, j)
        nb = indices.shape[0]
        _, lu = _res.interpolants()
        d = np.ascontiguousarray(d, dtype=np.float64)
        r = np.ascontiguousarray(r, dtype=np.float64)
        # (numba's thread count is asked only where it matters: the query costs
        # more than a small product)
        nt = numba.get_num_threads() if n >= PARALLEL_THRESHOLD else 1
        # threads: when every pair owns its two off-diagonal slots (no pair
        # repeated by images, no particle paired with its own image)
        self.owned_fill = nb == n + 2 * len(r)
        self.threaded_fill = nt > 1 and n >= PARALLEL_THRESHOLD and self.owned_fill
        if self.owned_fill:
            dFU, dFE, dSU, dSE = self._buffers(nb, reuse, zero=False)
            fill = _fill_blocks_parallel if self.threaded_fill else _fill_blocks_owned
            fill(
                d, r, np.ascontiguousarray(i, dtype=np.int64),
                np.ascontiguousarray(j, dtype=np.int64), pij, pji,
                _diagonal_slots(indptr, indices), self.h_min, self.r_lub, *lu.args(),
                _lub.BASIS, dFU, dFE, dSU, dSE,
                np.empty((nt if self.threaded_fill else 1, n, 11, 11)),
            )  # fmt: skip
        else:
            dFU, dFE, dSU, dSE = self._buffers(nb, reuse)
            _fill_blocks(
                d, r, pii, pij, pji, pjj, self.h_min, self.r_lub, *lu.args(), _lub.BASIS,
                dFU, dFE, dSU, dSE,
            )  # fmt: skip

        return indptr, indices, dFU, dFE, dSU, dSE

    def _product(self, k, x, rows):
        indptr, indices = self._blocks[:2]
        out = np.empty(rows * self.n)
        x = np.ascontiguousarray(x, dtype=np.float64).reshape(-1)
        data = self._blocks[2 + k]
        if rows == 6:
            _bsr_matvec_6(indptr, indices, data, x, out)
        elif rows == 5:
            _bsr_matvec_5(indptr, indices, data, x, out)
        else:
            _bsr_matvec(indptr, indices, data, x, out)
        return out

    def apply_FU(self, V) -> np.ndarray:
        """R_FU V for V (6N,): on numba's threads from N = PARALLEL_THRESHOLD
        (``bench/bench_nearfield.py --threads 2``, φ = 0.4: 16.6 → 8.0 ms at
        N = 16384 against scipy's serial product, 1.46 → 0.86 ms at 4096,
        0.40 → 0.31 ms at 1024), else serial, bitwise scipy's product."""
        if self.n >= PARALLEL_THRESHOLD and numba.get_num_threads() > 1:
            indptr, indices, data = self._blocks[0], self._blocks[1], self._blocks[2]
            out = np.empty(6 * self.n)
            x = np.ascontiguousarray(V, dtype=np.float64).reshape(-1)
            _bsr6_apply_parallel(indptr, indices, data, x, out)
            return out
        return self._product(0, V, 6)

    def apply_FE(self, E) -> np.ndarray:
        """R_FE E for E (5N,), bitwise scipy's product (6N,)."""
        return self._product(1, E, 6)

    def apply_SU(self, V) -> np.ndarray:
        """R_SU V for V (6N,), bitwise scipy's product (5N,)."""
        return self._product(2, V, 5)

    def apply_SE(self, E) -> np.ndarray:
        """R_SE E for E (5N,), bitwise scipy's product (5N,)."""
        return self._product(3, E, 5)

    def close_R_FU(self, r_cut: float = R_PRECOND) -> sp.bsr_matrix:
        """R_FU (6N × 6N) of the pairs closer than ``r_cut`` only (FSD preconditioner)."""
        indptr, indices, data = self.close_FU_blocks(r_cut)
        indptr, indices = _scipy_index(indptr, indices)
        n6 = 6 * self.n
        return sp.bsr_matrix((data, indices, indptr), shape=(n6, n6), copy=False)

    def close_FU_blocks(self, r_cut: float = R_PRECOND):
        """``close_R_FU`` as BSR arrays (indptr, indices, data (nb, 6, 6)), int64."""
        mask = self.pairs.r < float(r_cut)
        return self._assemble(mask)[:3]

    def apply(self, V, E):
        """(−F^H, −S^H) = R_lub · (V, E): V (N, 6) or (6N,), E (N, 5) or (5N,) → ((N, 6), (N, 5))."""
        V = np.asarray(V, dtype=np.float64).reshape(-1)
        E = np.asarray(E, dtype=np.float64).reshape(-1)
        F = self.R_FU @ V + self.R_FE @ E
        S = self.R_SU @ V + self.R_SE @ E
        return F.reshape(self.n, 6), S.reshape(self.n, 5)

    def apply_matrix_free(self, V, E):
        """Same as ``apply`` with the numba block products the solve uses
        (``apply_FU`` … ``apply_SE``), without scipy's matrices."""
        F = self.apply_FU(V) + self.apply_FE(E)
        S = self.apply_SU(V) + self.apply_SE(E)
        return F.reshape(self.n, 6), S.reshape(self.n, 5)

    def dense(self) -> np.ndarray:
        """The full (11N × 11N) matrix in per-particle order [U, Ω, E] (small N only)."""
        n = self.n
        full = np.zeros((11 * n, 11 * n))
        u = (np.arange(n)[:, None] * 11 + np.arange(6)).ravel()
        e = (np.arange(n)[:, None] * 11 + 6 + np.arange(5)).ravel()
        full[np.ix_(u, u)] = self.R_FU.toarray()
        full[np.ix_(u, e)] = self.R_FE.toarray()
        full[np.ix_(e, u)] = self.R_SU.toarray()
        full[np.ix_(e, e)] = self.R_SE.toarray()
        return full
