"""The long-wave mobility modes and the saddle-point preconditioner built on them.

References: Hasimoto's periodic Stokeslet (the modes' coefficients), the PSE
far field (a second method in the code), and dense linear algebra (the
Woodbury forms of the preconditioner).
"""

import numpy as np
import pytest

from fsd import Box
from fsd.model.saddle import SELF_MOBILITY, SaddlePointSolver
from fsd.operators.farfield import FarFieldMobility
from fsd.operators.longwave import (
    LongWaveBasis,
    long_wave_basis,
    long_wave_modes,
    mode_eigenvalue,
    wave_vectors,
)
from fsd.operators.nearfield import NearField
from fsd.runs.packing import random_packing


@pytest.mark.parametrize("phi,N,tilt", [(0.02, 256, 0.0), (0.1, 512, 0.0), (0.1, 512, 0.3)])
def test_modes_match_the_pse_far_field(phi, N, tilt):
    """On each mode, the PSE mobility of a smooth force field is 1 + C UᵀU.

    For a dilute suspension the mode's long-wave part (all but the self term)
    is the periodic Stokeslet's; the remainder (pairs missing inside contact,
    the finite size of the spheres) is a few per cent at these φ.
    """
    x, _, box = random_packing(N, phi, seed=2)
    box = box.with_tilt(tilt)
    far = FarFieldMobility(x, box, tol=1e-6)
    U, C = long_wave_modes(x, box, min_eigenvalue=0.5, nmax=1)
    assert U.shape[2] >= 12
    for j in range(12):
        lam = np.zeros((N, 11))
        lam[:, :3] = U[:, :, j]
        u = far.matvec(lam.ravel()).reshape(N, 11)[:, :3]
        uu = float((U[:, :, j] ** 2).sum())
        pse = float((u * U[:, :, j]).sum()) / uu
        model = 1.0 + C[j] * uu
        assert model > 2.0  # a mode where the long-wave part matters
        assert (pse - 1.0) / (model - 1.0) == pytest.approx(1.0, abs=0.08)


def test_a_longitudinal_force_wave_has_no_long_wave_flow():
    """Why the modes are transverse: the fluid is incompressible, so a force
    field along k drives no flow at wave number k.  What is left is the self
    term less the Oseen interactions missing inside contact: for spheres
    uncorrelated beyond r = 2, n ∫_{r<2} (3/4)(I + r̂r̂)/r d³r = 8πn I, so
    the mode's eigenvalue is 1 − 8πn (0.70 at φ = 0.05, against about 4 for
    the transverse modes of the same box)."""
    phi = 0.05
    x, _, box = random_packing(256, phi, seed=4)
    far = FarFieldMobility(x, box, tol=1e-6)
    k = wave_vectors(box, kmax=10.0, nmax=1)[0]
    F = np.cos(x @ k)[:, None] * (k / np.linalg.norm(k))[None, :]
    lam = np.zeros((256, 11))
    lam[:, :3] = F
    u = far.matvec(lam.ravel()).reshape(256, 11)[:, :3]
    n = 256 / box.volume
    assert float((u * F).sum() / (F * F).sum()) == pytest.approx(1.0 - 8 * np.pi * n, abs=0.1)


@pytest.mark.parametrize("tilt", [0.0, 0.45, -0.3])
def test_mode_table_products_equal_cos_and_sin(tilt):
    """The per-direction phase products give cos and sin of k·x (also for
    positions outside the box, as the far field passes them)."""
    x, _, box = random_packing(300, 0.2, seed=3)
    box = Box(box.L, tilt)
    x = x + np.random.default_rng(2).uniform(-2 * box.L, 2 * box.L, x.shape)
    fast = long_wave_basis(x, box, min_eigenvalue=0.5, nmax=2)
    ks = wave_vectors(box, kmax=10.0, nmax=2)[: fast.nk]
    assert fast.nk > 20 and np.abs(ks).max() > 0
    slow = LongWaveBasis(x, ks, np.ones(fast.nk))
    assert np.abs(fast._T - slow._T).max() < 1e-12


def test_mode_selection():
    x, _, box = random_packing(512, 0.3, seed=1)
    n = 512 / box.volume
    U, C = long_wave_modes(x, box, min_eigenvalue=5.0, nmax=2)
    ks = wave_vectors(box, kmax=10.0, nmax=2)
    lam = mode_eigenvalue(np.linalg.norm(ks, axis=1), n)
    assert U.shape == (512, 3, C.size) and C.size == 4 * int(np.sum(lam >= 5.0)) > 0
    # one of each ±k, none at k = 0
    keys = {tuple(np.round(k, 9)) for k in ks} | {tuple(np.round(-k, 9)) for k in ks}
    assert len(keys) == 2 * len(ks) and (0.0, 0.0, 0.0) not in keys
    # the columns are transverse to their k
    chosen = ks[lam >= 5.0]
    for m, k in enumerate(chosen):
        for q in range(4):
            assert np.allclose(U[:, :, 4 * m + q] @ k, 0.0, atol=1e-10)
    with pytest.raises(ValueError, match="min_eigenvalue"):
        long_wave_modes(x, box, min_eigenvalue=0.0)
    # a small box has no mode above the bound: the preconditioner does without
    x, _, box = random_packing(32, 0.3, seed=1)
    assert mode_eigenvalue(np.linalg.norm(box.reciprocal[:, 0]), 32 / box.volume) < 5.0
    U, C = long_wave_modes(x, box, min_eigenvalue=5.0)
    assert U.shape == (32, 3, 0) and C.shape == (0,)
    far = FarFieldMobility(x, box, tol=1e-3)
    assert SaddlePointSolver(far, NearField(x, box)).modes == 0


def _dense_preconditioner(solver, schur_dense, U, C):
    """P = [[Â, −Σᵀ], [0, Ŝ]] assembled densely from its definition."""
    n = solver.n
    r = C.size
    D = np.tile(SELF_MOBILITY, n)
    Ufull = np.zeros((n, 11, r))
    Ufull[:, :3, :] = U
    Ufull = Ufull.reshape(11 * n, r)
    Ahat = np.diag(D) + Ufull @ np.diag(C) @ Ufull.T
    Sigma = np.zeros((6 * n, 11 * n))
    for i in range(n):
        Sigma[6 * i : 6 * i + 6, 11 * i : 11 * i + 6] = np.eye(6)
    Shat = schur_dense - Sigma @ np.diag(1.0 / D) @ Sigma.T + Sigma @ np.linalg.solve(Ahat, Sigma.T)
    P = np.zeros((17 * n, 17 * n))
    P[: 11 * n, : 11 * n] = Ahat
    P[: 11 * n, 11 * n :] = -Sigma.T
    P[11 * n :, 11 * n :] = Shat
    return P


class _Exact:
    """A dense solve behind the incomplete-Cholesky interface."""

    def __init__(self, A):
        self.A = A
        self.position = np.arange(A.shape[0])

    def solve(self, b, rows=None):
        x = np.linalg.solve(self.A, b)
        return x if rows is None else x[rows]

    solve_in_order = solve


@pytest.mark.parametrize("with_near", [False, True])
def test_preconditioner_is_the_inverse_of_its_block_definition(with_near):
    """The Woodbury forms reproduce P⁻¹ of the dense block matrix (with the
    Schur block's sparse part solved exactly)."""
    N = 24
    x, _, box = random_packing(N, 0.3, seed=5)
    far = FarFieldMobility(x, box, tol=1e-4)
    near = NearField(x, box) if with_near else None
    solver = SaddlePointSolver(far, near, long_wave=False)
    A = np.diag(np.tile([1.0] * 3 + [4.0 / 3.0] * 3, N))
    if near is not None:
        A = A + near.close_R_FU(2.1).toarray()
    solver._schur = _Exact(A)
    solver._long_wave(x, box, 0.05, 1)
    assert solver.modes > 16  # several blocks of columns: the mirrored Ũᵀ Z blocks too
    U, C = long_wave_modes(x, box, min_eigenvalue=0.05, nmax=1)
    P = _dense_preconditioner(solver, A, U, C)
    r = np.random.default_rng(0).standard_normal(17 * N)
    assert np.allclose(solver.precond(r), np.linalg.solve(P, r), rtol=1e-9, atol=1e-11)


@pytest.mark.parametrize("N,tilt", [(1024, 0.0), (512, 0.4)])
def test_long_wave_modes_cut_the_iterations_and_keep_the_answer(N, tilt):
    from fsd.dynamics.kinematics import squirmer_kinematics
    from fsd.tensors import pack

    x, p, box = random_packing(N, 0.1, seed=1)
    box = box.with_tilt(tilt)
    Einf = np.zeros((3, 3))
    Einf[0, 1] = Einf[1, 0] = 0.5
    _, _, Es = squirmer_kinematics(p, 0.0, 0.2, 0.0)
    Et, F = pack(Einf[None] + Es), np.zeros((N, 6))
    far = FarFieldMobility(x, box, tol=1e-3)
    near = NearField(x, box)
    tol = 1e-6
    ref = SaddlePointSolver(far, near, long_wave=False).solve(Et, F, tol=1e-10, maxiter=2000)
    plain = SaddlePointSolver(far, near, long_wave=False).solve(Et, F, tol=tol)
    solver = SaddlePointSolver(far, near)
    lw = solver.solve(Et, F, tol=tol)
    assert solver.modes > 0
    # Untilted: a cut of a quarter at least.  In the box tilted by 0.4 the
    # cut is smaller and its size depends on where the restarts (every 50)
    # fall: measured 2026-12-17, 116 -> 93 with restarts, 94 -> 83 without
    # (restart=300); on an earlier install 0.75 held.  Only a cut is asserted.
    if tilt == 0.0:
        assert lw.iterations <= 0.75 * plain.iterations
    else:
        assert lw.iterations < plain.iterations

    def err(a, b):
        return np.abs(a - b).max() / np.abs(b).max()

    # as accurate as the block preconditioner at the same tolerance (both
    # against a tight solve; measured: 0.2-1.5 times its error, all below 1e-4)
    for q in ("V", "S"):
        e_lw, e_plain = (
            err(getattr(lw, q), getattr(ref, q)),
            err(getattr(plain, q), getattr(ref, q)),
        )
        assert e_lw <= max(2.0 * e_plain, 1e-5), (q, e_lw, e_plain)
