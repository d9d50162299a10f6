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

import numpy as np
import scipy.sparse as sp
from numba import njit

from ..kernels import lubrication as _lub
from . import resistance as _res

#: Pairs closer than this feed the preconditioner's near-contact R_FU (physics.md §4).
R_PRECOND = 2.1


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
    eps,
    dFU,
    dFE,
    dSU,
    dSE,
):
    """Accumulate the 22×22 lubrication block of every pair into the block arrays."""
    sc = np.empty(22)
    blk = np.empty((22, 22))
    du = np.empty(3)
    npairs = r.shape[0]
    for p in range(npairs):
        s = r[p]
        for k in range(3):
            du[k] = d[p, k] / s
        _lub.lubrication_scalars(
            s, h_min, r_lub, t_knots, coef, sing, below, below_sing, s0, hs, coef_rinf, sc
        )
        _lub.pair_resistance_fast(du, sc, B, blk)
        for part in range(4):
            if part == 0:
                q, ro, co = pos_ii[p], 0, 0
            elif part == 1:
                q, ro, co = pos_ij[p], 0, 11
            elif part == 2:
                q, ro, co = pos_ji[p], 11, 0
            else:
                q, ro, co = pos_jj[p], 11, 11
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


@njit(cache=True)
def _bsr_apply(indptr, indices, data, x, out):
    """out = A x for a BSR matrix with (R, C) blocks (matrix-free reference)."""
    nrow = indptr.shape[0] - 1
    R = data.shape[1]
    C = data.shape[2]
    for ib in range(nrow):
        for a in range(R):
            out[ib * R + a] = 0.0
        for q in range(indptr[ib], indptr[ib + 1]):
            jb = indices[q]
            for a in range(R):
                acc = 0.0
                for b in range(C):
                    acc += data[q, a, b] * x[jb * C + b]
                out[ib * R + a] += acc


def _structure(n, i, j):
    """Block sparsity (indptr, indices) with all diagonals, and the four block slots per pair."""
    off = i != j
    a = np.minimum(i[off], j[off])
    b = np.maximum(i[off], j[off])
    keys = np.unique(a * n + b)
    ua, ub = keys // n, keys % n
    diag = np.arange(n, dtype=np.int64)
    rows = np.concatenate([diag, ua, ub])
    cols = np.concatenate([diag, ub, ua])
    order = np.lexsort((cols, rows))
    rows, cols = rows[order], cols[order]
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.add.at(indptr, rows + 1, 1)
    indptr = np.cumsum(indptr)
    flat = rows * n + cols

    def slot(r_, c_):
        return np.searchsorted(flat, r_ * n + c_).astype(np.int64)

    return indptr, cols.astype(np.int64), slot(i, i), slot(i, j), slot(j, i), slot(j, j)


class NearField:
    """Sparse lubrication resistance of N unit spheres in a sheared periodic box.

    ``r_lub`` (default ``resistance.R_LUB`` = 4) is the cutoff beyond which
    lubrication is zero; ``h_min`` (default ``resistance.H_MIN`` = 1e-3) the
    gap at which it saturates.  ``pairs`` is the ``Box.pairs`` list used.
    """

    def __init__(self, positions, box, *, r_lub: float = _res.R_LUB, h_min: float = _res.H_MIN):
        s_tab = _res.load_tables()[0]
        if not 2.0 < r_lub <= s_tab[-1]:
            raise ValueError(f"NearField: r_lub must be in (2, {s_tab[-1]}], got {r_lub}")
        if not h_min > 0.0:
            raise ValueError(f"NearField: h_min must be > 0, got {h_min}")
        x = np.ascontiguousarray(np.atleast_2d(np.asarray(positions, dtype=np.float64)))
        self.n = x.shape[0]
        self.box = box
        self.r_lub = float(r_lub)
        self.h_min = float(h_min)
        self.pairs = box.pairs(x, self.r_lub)
        # gaps below h_min (even overlaps) use the saturated value at h_min
        self.min_distance = float(self.pairs.r.min()) if len(self.pairs) else np.inf
        self.R_FU, self.R_FE, self.R_SU, self.R_SE = self._assemble(np.ones(len(self.pairs), bool))

    def _assemble(self, mask):
        n = self.n
        pl = self.pairs
        i = pl.i[mask].astype(np.int64)
        j = pl.j[mask].astype(np.int64)
        d = np.ascontiguousarray(pl.d[mask])
        r = np.ascontiguousarray(pl.r[mask])
        indptr, indices, pii, pij, pji, pjj = _structure(n, i, j)
        nb = indices.shape[0]
        dFU = np.zeros((nb, 6, 6))
        dFE = np.zeros((nb, 6, 5))
        dSU = np.zeros((nb, 5, 6))
        dSE = np.zeros((nb, 5, 5))
        _, lu = _res.interpolants()
        _fill_blocks(
            d,
            r,
            pii,
            pij,
            pji,
            pjj,
            self.h_min,
            self.r_lub,
            *lu.args(),
            _lub.BASIS,
            _lub.EPS,
            dFU,
            dFE,
            dSU,
            dSE,
        )

        def bsr(data, R, C):
            return sp.bsr_matrix((data, indices, indptr), shape=(n * R, n * C))

        return bsr(dFU, 6, 6), bsr(dFE, 6, 5), bsr(dSU, 5, 6), bsr(dSE, 5, 5)

    def close_R_FU(self, r_cut: float = R_PRECOND) -> sp.bsr_matrix:
        """R_FU (6N × 6N) of the pairs closer than ``r_cut`` only (FSD preconditioner)."""
        mask = self.pairs.r < float(r_cut)
        return self._assemble(mask)[0]

    def apply(self, V, E):
        """(−F^H, −S^H) = R_lub · (V, E): V (N, 6) or (6N,), E (N, 5) or (5N,) → ((N, 6), (N, 5))."""
        V = np.asarray(V, dtype=np.float64).reshape(-1)
        E = np.asarray(E, dtype=np.float64).reshape(-1)
        F = self.R_FU @ V + self.R_FE @ E
        S = self.R_SU @ V + self.R_SE @ E
        return F.reshape(self.n, 6), S.reshape(self.n, 5)

    def apply_matrix_free(self, V, E):
        """Same as ``apply`` with the numba block product (benchmark reference)."""
        V = np.ascontiguousarray(np.asarray(V, dtype=np.float64).reshape(-1))
        E = np.ascontiguousarray(np.asarray(E, dtype=np.float64).reshape(-1))
        out6 = np.empty(6 * self.n)
        out5 = np.empty(5 * self.n)
        tmp6 = np.empty(6 * self.n)
        tmp5 = np.empty(5 * self.n)
        m = self.R_FU
        _bsr_apply(m.indptr, m.indices, m.data, V, out6)
        m = self.R_FE
        _bsr_apply(m.indptr, m.indices, m.data, E, tmp6)
        out6 += tmp6
        m = self.R_SU
        _bsr_apply(m.indptr, m.indices, m.data, V, out5)
        m = self.R_SE
        _bsr_apply(m.indptr, m.indices, m.data, E, tmp5)
        out5 += tmp5
        return out6.reshape(self.n, 6), out5.reshape(self.n, 5)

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
