"""The fast-Stokesian-dynamics saddle-point solve (physics.md §4).

Unknowns: the far-field multipoles λ = (F, L, S) that the particles exert on
the fluid (11N, packed per particle as in ``FarFieldMobility``) and the
particle velocities relative to the imposed and swimming motion,
V = (U − U∞ − U_s, Ω − Ω∞ − Ω_s) (6N).  With Ẽ = E∞ + E_s (the strain each
particle resists, packed) and the lubrication operator in the §6 convention
(rows −F^H, columns (V, −Ẽ)):

    M∞ λ − Σᵀ V          = (0, Ẽ)               far field reproduces the rigid motion
    Σ λ + R_lub,FU V     = F_ext + R_lub,FE Ẽ   force and torque balance

where Σ picks the force and torque slots of λ.  The hydrodynamic stresslet is
S^H = λ_S − R_lub,SU V + R_lub,SE Ẽ.  Without lubrication (``near=None``) this
is the far-field (``"farfield"``) level.

GMRES is right-preconditioned by

    P = [[Â, −Σᵀ], [0, Ŝ]],   Â = isolated-sphere mobility (1, 3/4, 9/10),
    Ŝ = R_lub,FU(r < 2.1) + Σ Â⁻¹ Σᵀ,

with Ŝ⁻¹ applied by incomplete Cholesky (Fiore & Swan, JFM 2019, §3).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, gmres

from ..operators.ichol import IncompleteCholesky

#: isolated-sphere self mobilities per packed slot [F(3), L(3), S(5)]
SELF_MOBILITY = np.array([1.0] * 3 + [0.75] * 3 + [0.9] * 5)
#: and the inverse of its force-torque part, per velocity slot
SELF_RESISTANCE_FU = np.array([1.0] * 3 + [4.0 / 3.0] * 3)


class SolverError(RuntimeError):
    """A hydrodynamic solve that did not converge."""

    def __init__(self, message: str, iterations: int = 0, residual: float = float("nan")):
        super().__init__(message)
        self.iterations = iterations
        self.residual = residual


@dataclass(frozen=True)
class SaddleSolution:
    V: np.ndarray  # (N, 6) velocities relative to U∞ + U_s, Ω∞ + Ω_s
    multipoles: np.ndarray  # (N, 11) far-field F, L, S
    S: np.ndarray  # (N, 5) hydrodynamic stresslets S^H, packed
    iterations: int
    residual: float  # relative residual |b - K z| / |b|
    z: np.ndarray  # the raw solution vector, for warm starts


class SaddlePointSolver:
    """Build once per configuration, solve for any right-hand side."""

    def __init__(self, far, near=None, *, precondition: bool = True, r_precond: float = 2.1):
        self.far = far
        self.near = near
        self.n = n = far.n
        self.size = 17 * n
        diag = np.tile(SELF_RESISTANCE_FU, n)
        if near is not None:
            A = sp.csr_matrix(near.close_R_FU(r_precond)) + sp.diags(diag)
        else:
            A = sp.diags(diag, format="csr")
        self.precondition = precondition
        self._schur = IncompleteCholesky(A) if precondition else None
        self._ahat_inv = 1.0 / np.tile(SELF_MOBILITY, n)
        #: seconds spent in each stage since construction (far, near, precond)
        self.timings = {"far": 0.0, "near": 0.0, "precond": 0.0}

    # -- the operator --------------------------------------------------------
    def _split(self, z):
        n = self.n
        return z[: 11 * n].reshape(n, 11), z[11 * n :].reshape(n, 6)

    def matvec(self, z):
        lam, V = self._split(np.asarray(z, dtype=np.float64))
        t0 = time.perf_counter()
        top = self.far.matvec(lam).reshape(self.n, 11)
        t1 = time.perf_counter()
        top[:, :6] -= V
        bottom = lam[:, :6].copy()
        if self.near is not None:
            bottom += (self.near.R_FU @ V.ravel()).reshape(self.n, 6)
        self.timings["far"] += t1 - t0
        self.timings["near"] += time.perf_counter() - t1
        return np.concatenate([top.ravel(), bottom.ravel()])

    def precond(self, r):
        """P⁻¹ r (upper block triangular, see module docstring)."""
        t0 = time.perf_counter()
        r1, r2 = self._split(np.asarray(r, dtype=np.float64))
        y2 = self._schur.solve(r2.ravel()).reshape(self.n, 6)
        t = r1.copy()
        t[:, :6] += y2
        y1 = t.ravel() * self._ahat_inv
        self.timings["precond"] += time.perf_counter() - t0
        return np.concatenate([y1, y2.ravel()])

    def rhs(self, E_tilde, F_ext):
        """Right-hand side for packed strains Ẽ (N,5) and forces/torques (N,6)."""
        n = self.n
        b1 = np.zeros((n, 11))
        b1[:, 6:] = E_tilde
        b2 = np.array(F_ext, dtype=np.float64).reshape(n, 6)
        if self.near is not None:
            b2 += (self.near.R_FE @ np.asarray(E_tilde).ravel()).reshape(n, 6)
        return np.concatenate([b1.ravel(), b2.ravel()])

    # -- the solve -----------------------------------------------------------
    def solve(self, E_tilde, F_ext, *, tol=1e-3, x0=None, restart=50, maxiter=500):
        b = self.rhs(E_tilde, F_ext)
        bnorm = float(np.linalg.norm(b))
        n = self.n
        if bnorm == 0.0:
            z = np.zeros(self.size)
            return self._finish(z, E_tilde, 0, 0.0)
        z0 = np.zeros(self.size) if x0 is None else np.asarray(x0, dtype=np.float64).copy()
        r0 = b - self.matvec(z0)
        r0norm = float(np.linalg.norm(r0))
        if r0norm <= tol * bnorm:
            return self._finish(z0, E_tilde, 0, r0norm / bnorm)
        count = [0]

        def _count(_):
            count[0] += 1

        if self.precondition:
            op = LinearOperator(
                (self.size,) * 2, matvec=lambda w: self.matvec(self.precond(w)), dtype=np.float64
            )
        else:  # dtype given: scipy would otherwise probe with one extra product
            op = LinearOperator((self.size,) * 2, matvec=self.matvec, dtype=np.float64)
        w, info = gmres(
            op,
            r0,
            rtol=tol * bnorm / r0norm,
            atol=0.0,
            restart=min(restart, self.size),
            maxiter=max(1, maxiter // max(1, min(restart, self.size))),
            callback=_count,
            callback_type="pr_norm",
        )
        dz = self.precond(w) if self.precondition else w
        z = z0 + dz
        res = float(np.linalg.norm(b - self.matvec(z))) / bnorm
        if info != 0 or not np.isfinite(res) or res > 1.5 * tol:
            raise SolverError(
                f"GMRES did not converge: relative residual {res:.3g} > {tol:g} "
                f"after {count[0]} iterations (N = {n})",
                iterations=count[0],
                residual=res,
            )
        return self._finish(z, E_tilde, count[0], res)

    def _finish(self, z, E_tilde, iterations, residual):
        lam, V = self._split(z)
        S = lam[:, 6:].copy()
        if self.near is not None:
            E = np.asarray(E_tilde, dtype=np.float64).ravel()
            S += (-(self.near.R_SU @ V.ravel()) + self.near.R_SE @ E).reshape(self.n, 5)
        return SaddleSolution(
            V=V.copy(), multipoles=lam.copy(), S=S, iterations=iterations, residual=residual, z=z
        )
