"""Restarted, right-preconditioned GMRES (Saad & Schultz 1986; Saad,
"Iterative Methods for Sparse Linear Systems", 2003, §6.5 and §9.3.2).

Arnoldi with classical Gram–Schmidt (two matrix–vector BLAS products per
pass instead of a Python loop of dot products), repeated once when the first
pass cancels most of the vector (the DGKS criterion), Givens
rotations for the least-squares problem, and right preconditioning, so the
residual it monitors is the true residual of A x = b.  scipy's ``gmres``
spent more time in its own bookkeeping than in our operator products at
N = 1024 (bench/bench_solve.py); this one spends almost none.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg.lapack import dtrtrs

#: A second Gram–Schmidt pass is made when the first one left less than this
#: fraction of the vector's norm (Daniel, Gragg, Kaufman & Stewart, Math. Comp.
#: 30, 772, 1976: 1/√2); otherwise the vector is orthogonal to rounding already.
REORTHOGONALIZE = 1.0 / math.sqrt(2.0)


def _norm(v) -> float:
    """‖v‖₂ of a 1-D float64 array: what ``np.linalg.norm`` computes for one
    (the square root of ``v.dot(v)``), bitwise, without its Python checks."""
    return math.sqrt(float(v.dot(v)))


def _solve_upper(R, g):
    """R⁻¹ g for the upper triangular R (k, k), a row-major view: the LAPACK
    call ``scipy.linalg.solve_triangular(R, g)`` makes for it (dtrtrs on Rᵀ as
    a lower triangle, transposed), so bitwise its result, without its Python
    wrapper (its checks and look-ups took longer than the k ≤ restart solve).
    Like it, refuses non-finite input."""
    if not (np.isfinite(R).all() and np.isfinite(g).all()):
        raise ValueError("array must not contain infs or NaNs")
    x, info = dtrtrs(R.T, g, lower=1, trans=1)
    if info > 0:
        raise np.linalg.LinAlgError(f"singular matrix: resolution failed at diagonal {info - 1}")
    if info < 0:
        raise ValueError(f"illegal value in {-info}-th argument of internal trtrs")
    return x


def gmres(A, b, *, x0=None, M=None, tol=1e-3, restart=50, maxiter=500):
    """Solve A x = b to ‖b − A x‖ ≤ tol ‖b‖.

    ``A`` and ``M`` (the preconditioner inverse, applied on the right) are
    callables on 1-D float64 arrays.  Returns ``(x, iterations, residual)``
    with the relative residual of the Arnoldi estimate; the caller may check
    the true residual.  A cold start (``x0`` None) spends no product on the
    initial residual, which is b; a warm start spends one.
    """
    b = np.asarray(b, dtype=np.float64)
    n = b.shape[0]
    cold = x0 is None
    x = np.zeros(n) if cold else np.array(x0, dtype=np.float64)
    bnorm = _norm(b)
    if bnorm == 0.0:
        return np.zeros(n), 0, 0.0
    m = max(1, min(restart, n))
    target = tol * bnorm
    total = 0
    resid = math.inf
    V = np.empty((m + 1, n))
    while True:
        r = b.copy() if cold else b - A(x)  # at x = 0 the residual is b
        cold = False
        beta = _norm(r)
        resid = beta / bnorm
        if beta <= target or total >= maxiter:
            return x, total, resid
        V[0] = r / beta
        H = np.zeros((m + 1, m))
        g = np.zeros(m + 1)
        g[0] = beta
        cs = np.zeros(m)
        sn = np.zeros(m)
        k = 0
        for j in range(m):
            w = A(M(V[j]) if M is not None else V[j])
            Vj = V[: j + 1]
            w0 = _norm(w)
            h = Vj @ w
            w -= h @ Vj
            hn = _norm(w)
            if hn < REORTHOGONALIZE * w0:  # cancellation: a second pass (DGKS)
                h2 = Vj @ w
                w -= h2 @ Vj
                h += h2
                hn = _norm(w)
            H[: j + 1, j] = h
            H[j + 1, j] = hn
            for i in range(j):  # earlier rotations on the new column
                t = cs[i] * H[i, j] + sn[i] * H[i + 1, j]
                H[i + 1, j] = -sn[i] * H[i, j] + cs[i] * H[i + 1, j]
                H[i, j] = t
            rho = math.hypot(H[j, j], H[j + 1, j])
            if rho == 0.0:
                cs[j], sn[j] = 1.0, 0.0
            else:
                cs[j], sn[j] = H[j, j] / rho, H[j + 1, j] / rho
            H[j, j] = rho
            H[j + 1, j] = 0.0
            g[j + 1] = -sn[j] * g[j]
            g[j] = cs[j] * g[j]
            k = j + 1
            total += 1
            breakdown = hn <= 1e-14 * beta
            if not breakdown:
                V[j + 1] = w / hn
            if abs(g[j + 1]) <= target or total >= maxiter or breakdown:
                break
        y = _solve_upper(H[:k, :k], g[:k])  # upper triangular after the rotations
        dx = y @ V[:k]
        x = x + (M(dx) if M is not None else dx)
        resid = abs(g[k]) / bnorm
        if resid <= tol or total >= maxiter:
            return x, total, resid
