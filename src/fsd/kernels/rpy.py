"""Unbounded Rotne–Prager–Yamakawa FTS mobility of two equal spheres.

Units a = 1, η = 1/(6π).  The pair coupling is built from the Oseen tensor
J_km(x) = (1/8πη)(δ_km/r + x_k x_m/r³) = (3/4)(2 δ_km/r − ∂_k∂_m r) with the
Faxén operators of Durlofsky, Brady & Bossis (J. Fluid Mech. 180, 21, 1987,
eqs. 2.13–2.16; Kim & Karrila §10.3, §11.2): a source force radiates
(1 + ∇²/6) J F, a stresslet S radiates (1 + ∇²/10) ∂_l J_km S_ml, a torque L
radiates the rotlet −½ ε_lmi ∂_l J_km L_i; the receiving sphere reads
U = (1 + ∇²/6) u, Ω = ½ ∇ × u and E = −(1 + ∇²/10) sym ∇u.
Since ∇⁴ J = 0 and ∇² J = −(3/2) ∇∇(1/r), every block is a finite sum of
derivatives of r and 1/r.

Conventions (project brief): per sphere the generalised vector is
[U (3), Ω (3), E (5 packed with ``fsd.tensors.BASIS``)] = M · [F, L, S], where
F, L are exerted on the fluid, S is the stresslet with S = +(10/9) E∞ for a
rigid force-free sphere, and E is minus the Faxén-averaged disturbance strain.
Self blocks are 1, 3/4 and 9/10 times the identity; the matrix is symmetric
and positive definite for s ≥ 2.  Only s ≥ 2 is supported (no overlap
correction).
"""

import numpy as np
from numba import njit

from ..tensors import BASIS as _BASIS

_B = np.ascontiguousarray(_BASIS, dtype=np.float64)
_EPS = np.zeros((3, 3, 3))
_EPS[0, 1, 2] = _EPS[1, 2, 0] = _EPS[2, 0, 1] = 1.0
_EPS[0, 2, 1] = _EPS[2, 1, 0] = _EPS[1, 0, 2] = -1.0


@njit(cache=True)
def _derivatives(x):
    """Derivative tensors of r (orders 2–4) and 1/r (orders 2–4) at x."""
    r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2]
    r = np.sqrt(r2)
    ir = 1.0 / r
    ir3 = ir * ir * ir
    ir5 = ir3 * ir * ir
    ir7 = ir5 * ir * ir
    ir9 = ir7 * ir * ir
    d2r = np.empty((3, 3))
    d3r = np.empty((3, 3, 3))
    d4r = np.empty((3, 3, 3, 3))
    d2q = np.empty((3, 3))
    d3q = np.empty((3, 3, 3))
    d4q = np.empty((3, 3, 3, 3))
    for i in range(3):
        for j in range(3):
            dij = 1.0 if i == j else 0.0
            d2r[i, j] = dij * ir - x[i] * x[j] * ir3
            d2q[i, j] = 3.0 * x[i] * x[j] * ir5 - dij * ir3
            for k in range(3):
                dik = 1.0 if i == k else 0.0
                djk = 1.0 if j == k else 0.0
                s1 = dij * x[k] + dik * x[j] + djk * x[i]
                xxx = x[i] * x[j] * x[k]
                d3r[i, j, k] = -s1 * ir3 + 3.0 * xxx * ir5
                d3q[i, j, k] = 3.0 * s1 * ir5 - 15.0 * xxx * ir7
                for m in range(3):
                    dim = 1.0 if i == m else 0.0
                    djm = 1.0 if j == m else 0.0
                    dkm = 1.0 if k == m else 0.0
                    dd = dij * dkm + dik * djm + dim * djk
                    dxx = (
                        dij * x[k] * x[m]
                        + dik * x[j] * x[m]
                        + dim * x[j] * x[k]
                        + djk * x[i] * x[m]
                        + djm * x[i] * x[k]
                        + dkm * x[i] * x[j]
                    )
                    x4 = xxx * x[m]
                    d4r[i, j, k, m] = -dd * ir3 + 3.0 * dxx * ir5 - 15.0 * x4 * ir7
                    d4q[i, j, k, m] = 3.0 * dd * ir5 - 15.0 * dxx * ir7 + 105.0 * x4 * ir9
    return ir, d2r, d3r, d4r, d2q, d3q, d4q


@njit(cache=True)
def rpy_cross_block(x, B, eps, out):
    """Fill out (11, 11) with M[receiver, source] for x = x_receiver − x_source.

    ``B`` is the (5, 3, 3) packing basis and ``eps`` the Levi-Civita tensor
    (pass ``fsd.kernels.rpy.BASIS`` and ``fsd.kernels.rpy.EPS``).  |x| ≥ 2.
    """
    ir, d2r, d3r, d4r, d2q, d3q, d4q = _derivatives(x)
    # J, ∂J, ∂∂J and their Laplacians; index order J[k, m], dJ[l, k, m], ddJ[n, l, k, m]
    J = np.empty((3, 3))
    LJ = np.empty((3, 3))
    dJ = np.empty((3, 3, 3))
    LdJ = np.empty((3, 3, 3))
    ddJ = np.empty((3, 3, 3, 3))
    LddJ = np.empty((3, 3, 3, 3))
    for k in range(3):
        for m in range(3):
            dkm = 1.0 if k == m else 0.0
            J[k, m] = 0.75 * (2.0 * dkm * ir - d2r[k, m])
            LJ[k, m] = -1.5 * d2q[k, m]
            for l in range(3):
                # ∂_l (1/r) = -x_l / r³
                dq = -x[l] * ir * ir * ir
                dJ[l, k, m] = 0.75 * (2.0 * dkm * dq - d3r[l, k, m])
                LdJ[l, k, m] = -1.5 * d3q[l, k, m]
                for n in range(3):
                    ddJ[n, l, k, m] = 0.75 * (2.0 * dkm * d2q[n, l] - d4r[n, l, k, m])
                    LddJ[n, l, k, m] = -1.5 * d4q[n, l, k, m]
    for a in range(11):
        for b in range(11):
            out[a, b] = 0.0
    # U from F, L, S
    for k in range(3):
        for m in range(3):
            out[k, m] = J[k, m] + LJ[k, m] / 3.0
        for i in range(3):
            acc = 0.0
            for l in range(3):
                for m in range(3):
                    acc += dJ[l, k, m] * eps[l, m, i]
            out[k, 3 + i] = -0.5 * acc
        for q in range(5):
            acc = 0.0
            for l in range(3):
                for m in range(3):
                    acc += (dJ[l, k, m] + (4.0 / 15.0) * LdJ[l, k, m]) * B[q, m, l]
            out[k, 6 + q] = acc
    # Ω from F, L, S
    for i in range(3):
        for m in range(3):
            acc = 0.0
            for j in range(3):
                for k in range(3):
                    acc += eps[i, j, k] * (dJ[j, k, m] + LdJ[j, k, m] / 6.0)
            out[3 + i, m] = 0.5 * acc
        for n in range(3):
            acc = 0.0
            for j in range(3):
                for k in range(3):
                    if eps[i, j, k] == 0.0:
                        continue
                    for l in range(3):
                        for m in range(3):
                            acc += eps[i, j, k] * eps[l, m, n] * ddJ[j, l, k, m]
            out[3 + i, 3 + n] = -0.25 * acc
        for q in range(5):
            acc = 0.0
            for j in range(3):
                for k in range(3):
                    if eps[i, j, k] == 0.0:
                        continue
                    for l in range(3):
                        for m in range(3):
                            acc += (
                                eps[i, j, k]
                                * (ddJ[j, l, k, m] + 0.1 * LddJ[j, l, k, m])
                                * B[q, m, l]
                            )
            out[3 + i, 6 + q] = 0.5 * acc
    # E (packed, minus the Faxén strain) from F, L, S
    for p in range(5):
        for m in range(3):
            acc = 0.0
            for a in range(3):
                for b in range(3):
                    acc += B[p, a, b] * (dJ[a, b, m] + (4.0 / 15.0) * LdJ[a, b, m])
            out[6 + p, m] = -acc
        for n in range(3):
            acc = 0.0
            for a in range(3):
                for b in range(3):
                    for l in range(3):
                        for m in range(3):
                            acc += B[p, a, b] * eps[l, m, n] * ddJ[a, l, b, m]
            out[6 + p, 3 + n] = 0.5 * acc
        for q in range(5):
            acc = 0.0
            for a in range(3):
                for b in range(3):
                    for l in range(3):
                        for m in range(3):
                            acc += (
                                B[p, a, b] * (ddJ[a, l, b, m] + 0.2 * LddJ[a, l, b, m]) * B[q, m, l]
                            )
            out[6 + p, 6 + q] = -acc


@njit(cache=True)
def rpy_self_block(out):
    """Isolated-sphere block: diag(1·I3, (3/4)·I3, (9/10)·I5)."""
    for a in range(11):
        for b in range(11):
            out[a, b] = 0.0
    for a in range(3):
        out[a, a] = 1.0
        out[3 + a, 3 + a] = 0.75
    for a in range(5):
        out[6 + a, 6 + a] = 0.9


@njit(cache=True)
def rpy_pair_mobility_kernel(d_unit, s, B, eps, out):
    """Fill out (22, 22): the pair mobility, d_unit from sphere 1 to sphere 2."""
    blk = np.empty((11, 11))
    rpy_self_block(blk)
    for a in range(11):
        for b in range(11):
            out[a, b] = blk[a, b]
            out[11 + a, 11 + b] = blk[a, b]
    x = np.empty(3)
    for k in range(3):
        x[k] = -s * d_unit[k]  # receiver 1, source 2
    rpy_cross_block(x, B, eps, blk)
    for a in range(11):
        for b in range(11):
            out[a, 11 + b] = blk[a, b]
    for k in range(3):
        x[k] = s * d_unit[k]  # receiver 2, source 1
    rpy_cross_block(x, B, eps, blk)
    for a in range(11):
        for b in range(11):
            out[11 + a, b] = blk[a, b]


#: Packing basis and Levi-Civita tensor to pass to the kernels.
BASIS = _B
EPS = _EPS


def rpy_pair_mobility(d_unit, s) -> np.ndarray:
    """The (22, 22) unbounded RPY FTS mobility of two unit spheres at distance s ≥ 2.

    ``d_unit`` points from sphere 1 to sphere 2; order [U1, Ω1, E1, U2, Ω2, E2]
    against [F1, L1, S1, F2, L2, S2] (module docstring).
    """
    d = np.asarray(d_unit, dtype=np.float64).reshape(3)
    d = d / np.linalg.norm(d)
    s = float(s)
    if not s >= 2.0:
        raise ValueError(f"rpy_pair_mobility: s must be >= 2 (no overlap correction), got {s}")
    out = np.empty((22, 22))
    rpy_pair_mobility_kernel(np.ascontiguousarray(d), s, _B, _EPS, out)
    return out
