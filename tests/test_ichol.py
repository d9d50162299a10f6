"""IC(0): the defining property (L Lᵀ = A on A's pattern), exactness without
fill, the shift on a failed pivot, and its use as a preconditioner."""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, cg

from fsd.operators.ichol import FactorizationError, IncompleteCholesky


def random_spd(n, density, rng):
    B = sp.random(n, n, density=density, random_state=np.random.RandomState(1), format="csr")
    A = B @ B.T + sp.identity(n) * 0.5
    return sp.csr_matrix(A)


def test_llt_matches_a_on_its_pattern(rng):
    A = random_spd(120, 0.03, rng)
    ic = IncompleteCholesky(A)
    assert ic.shift == 0.0
    L = ic.L
    Ap = A[ic.perm][:, ic.perm].tocoo()
    LLt = (L @ L.T).tocsr()
    assert np.allclose(LLt[Ap.row, Ap.col].A1, Ap.data, rtol=1e-10, atol=1e-12)
    assert sp.tril(L, -0).nnz == L.nnz  # lower triangular


def test_no_fill_pattern_is_exact_cholesky():
    n = 50
    main = 4.0 + np.arange(n) * 0.01
    A = sp.diags([-np.ones(n - 1), main, -np.ones(n - 1)], [-1, 0, 1], format="csr")
    ic = IncompleteCholesky(A)
    b = np.linspace(-1, 1, n)
    assert np.allclose(ic.solve(b), np.linalg.solve(A.toarray(), b), rtol=1e-12)


def test_many_right_hand_sides_at_once():
    """solve on an (n, m) block: each column is the exact Cholesky solve (a
    tridiagonal matrix has no fill) and matches the one-vector solve."""
    n = 50
    main = 4.0 + np.arange(n) * 0.01
    A = sp.diags([-np.ones(n - 1), main, -np.ones(n - 1)], [-1, 0, 1], format="csr")
    ic = IncompleteCholesky(A)
    B = np.random.default_rng(3).standard_normal((n, 7))
    X = ic.solve(B)
    assert X.shape == (n, 7)
    assert np.allclose(X, np.linalg.solve(A.toarray(), B), rtol=1e-12)
    assert np.array_equal(X[:, 4], ic.solve(B[:, 4]))
    with pytest.raises(ValueError, match="must be"):
        ic.solve(np.ones(n + 1))
    # in the factor's own ordering: the same solution, rows at ``position``
    at = ic.position
    Bp = np.empty_like(B)
    Bp[at] = B
    assert np.allclose(ic.solve_in_order(Bp)[at], X, rtol=1e-12)
    rows = np.array([3, 0, 17])
    assert np.allclose(ic.solve(B, rows=rows), X[rows], rtol=1e-12)


def test_failed_pivot_raises_the_shift():
    # symmetric, positive diagonal, indefinite: IC(0) must shift the diagonal
    A = sp.csr_matrix(np.array([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))
    ic = IncompleteCholesky(A)
    assert ic.shift > 0 and ic.tries > 1
    L = ic.L.toarray()
    assert np.all(np.diag(L) > 0)
    with pytest.raises(FactorizationError):
        IncompleteCholesky(sp.csr_matrix(np.array([[1.0, 0.0], [0.0, -1.0]])))


def test_preconditioner_cuts_cg_iterations(rng):
    A = random_spd(400, 0.01, rng) + sp.diags(np.linspace(1, 1e3, 400))
    b = rng.standard_normal(400)
    counts = {}
    for name, M in (("plain", None), ("ic0", IncompleteCholesky(A))):
        it = [0]
        op = None if M is None else LinearOperator(A.shape, matvec=M.solve)
        x, info = cg(
            A, b, rtol=1e-10, M=op, callback=lambda _x, it=it: it.__setitem__(0, it[0] + 1)
        )
        assert info == 0
        assert np.allclose(A @ x, b, atol=1e-7 * np.linalg.norm(b))
        counts[name] = it[0]
    assert counts["ic0"] < counts["plain"] / 2


def test_permuted_lower_triangle_is_scipys_entry_for_entry(rng):
    """The factor is IC(0) of exactly the matrix scipy's A[perm][:, perm],
    tril and sort_indices give (pattern, order and values), explicit zeros
    included."""
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    from fsd.kernels.ichol import ic0

    A = random_spd(150, 0.03, rng).tocsr()
    A.data[::7] = 0.0  # explicit zeros off the diagonal stay in the pattern
    A.setdiag(A.diagonal() + 10.0)  # IC(0) without a shift
    A.sort_indices()
    ic = IncompleteCholesky(A)
    assert ic.shift == 0.0
    perm = reverse_cuthill_mckee(A, symmetric_mode=True).astype(np.int64)
    low = sp.tril(A[perm][:, perm], format="csr")
    low.sort_indices()
    assert np.array_equal(ic.perm, perm)
    assert np.array_equal(ic._indptr, low.indptr) and np.array_equal(ic._indices, low.indices)
    val, ok, _ = ic0(low.indptr.astype(np.int64), low.indices.astype(np.int64), low.data.copy())
    assert ok and np.array_equal(ic._val, val)
