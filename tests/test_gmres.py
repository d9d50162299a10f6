"""Our GMRES against a direct solve and against scipy's iteration counts."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from fsd.model.gmres import gmres


def system(n, rng):
    A = np.eye(n) * 4 + rng.standard_normal((n, n)) / np.sqrt(n)  # non-symmetric
    return A, rng.standard_normal(n)


@pytest.mark.parametrize("restart", [5, 20, 200])
def test_converges_to_the_direct_solution(restart, rng):
    A, b = system(120, rng)
    x, it, res = gmres(lambda v: A @ v, b, tol=1e-10, restart=restart, maxiter=2000)
    assert np.linalg.norm(b - A @ x) <= 1.01e-10 * np.linalg.norm(b)
    assert np.allclose(x, np.linalg.solve(A, b), rtol=1e-8)
    assert res <= 1e-10 and it > 0


def test_right_preconditioning_and_warm_start(rng):
    A, b = system(80, rng)
    D = np.diag(np.linspace(1, 100, 80))
    B = A @ D  # badly scaled columns: D^-1 is a good right preconditioner
    Dinv = np.diag(1 / np.diag(D))
    _, it_plain, _ = gmres(lambda v: B @ v, b, tol=1e-8, restart=80, maxiter=80)
    x, it_pre, _ = gmres(lambda v: B @ v, b, M=lambda v: Dinv @ v, tol=1e-8, restart=80)
    assert it_pre < it_plain
    assert np.linalg.norm(b - B @ x) <= 1.01e-8 * np.linalg.norm(b)
    # a warm start at the answer costs no iteration
    _, it_warm, _ = gmres(lambda v: B @ v, b, x0=x, tol=1e-6)
    assert it_warm == 0


def test_iteration_count_matches_scipy(rng):
    A, b = system(200, rng)
    count = [0]
    spla.gmres(
        A,
        b,
        rtol=1e-8,
        restart=30,
        callback=lambda _: count.__setitem__(0, count[0] + 1),
        callback_type="pr_norm",
    )
    _, it, _ = gmres(lambda v: A @ v, b, tol=1e-8, restart=30)
    assert abs(it - count[0]) <= 1


def test_stops_at_maxiter():
    A = np.diag(np.arange(1.0, 401.0))
    b = np.ones(400)
    x, it, res = gmres(lambda v: A @ v, b, tol=1e-12, restart=10, maxiter=25)
    assert it == 25 and res > 1e-12


def test_products_a_cold_start_spends_none_on_its_first_residual(rng):
    """Cold: one product per iteration (the residual of x = 0 is b); warm: one
    more, for the residual of x0; a restart computes its true residual."""
    A, b = system(100, rng)
    calls = [0]

    def op(v):
        calls[0] += 1
        return A @ v

    x, it, _ = gmres(op, b, tol=1e-8, restart=100)
    assert calls[0] == it > 0
    assert np.linalg.norm(b - A @ x) <= 1.01e-8 * np.linalg.norm(b)
    calls[0] = 0
    x1, it1, _ = gmres(op, b, x0=0.5 * x, tol=1e-8, restart=100)
    assert calls[0] == it1 + 1
    assert np.linalg.norm(b - A @ x1) <= 1.01e-8 * np.linalg.norm(b)
    calls[0] = 0
    x2, it2, _ = gmres(op, b, tol=1e-8, restart=4, maxiter=400)
    cycles = -(-it2 // 4)  # iterations in cycles of 4
    assert calls[0] == it2 + cycles - 1
    assert np.linalg.norm(b - A @ x2) <= 1.01e-8 * np.linalg.norm(b)


def test_norm_is_numpys_bitwise(rng):
    """GMRES's norm (the square root of v·v) is np.linalg.norm's, bitwise."""
    from fsd.model.gmres import _norm

    for n in (1, 7, 17 * 128, 17 * 1024 + 3):
        v = rng.normal(size=n) * 10.0 ** rng.uniform(-5, 5)
        assert _norm(v) == float(np.linalg.norm(v))
