"""Random initial packings (issue 2, item 6): fsd.runs.packing."""

import math

import numpy as np
import pytest
from numpy.polynomial import legendre
from scipy import stats

import fsd
from fsd.runs.packing import min_gap, random_packing


def brute_min_distance(x, box):
    """Smallest minimum-image centre distance over all pairs i < j (no cell list)."""
    i, j = np.triu_indices(len(x), 1)
    d = box.minimum_image(x[j] - x[i])
    return float(np.sqrt(np.einsum("pk,pk->p", d, d)).min())


def global_q6(x, box, cutoff):
    """Global bond-orientational order Q6 (Steinhardt, Nelson & Ronchetti, PRB 28, 784 (1983)).

    Q_l² = 4π/(2l+1) Σ_m |⟨Y_lm(b̂)⟩|² over bonds b̂; by the addition theorem this equals
    the mean of P_l(b̂_a · b̂_b) over all bond pairs (a, b).
    """
    pl = box.pairs(x, cutoff)
    u = pl.d / pl.r[:, None]
    c = np.clip(u @ u.T, -1.0, 1.0)
    return float(np.sqrt(legendre.legval(c, [0] * 6 + [1]).mean())), len(pl)


@pytest.fixture(scope="module")
def dense():
    return random_packing(500, 0.45, seed=7)


def test_no_overlaps_brute_force(dense):
    x, p, box = dense
    assert x.shape == (500, 3) and p.shape == (500, 3)
    # the box is wider than 2 + 2, so only the minimum image of a pair can be closer than 2
    assert np.min(box.widths) > 4.0
    assert brute_min_distance(x, box) >= 2.0


def test_tilted_box_no_overlaps():
    box = fsd.Box.cubic(400, 0.45, tilt=0.37)
    x, _, out = random_packing(400, 0.45, seed=2, box=box)
    assert out == box
    assert brute_min_distance(x, box) >= 2.0


def test_positions_wrapped_and_phi(dense):
    x, _, box = dense
    assert np.all(x >= 0.0) and np.all(x < box.L)
    assert np.array_equal(box.wrap(x), x)
    assert 500 * 4.0 * math.pi / 3.0 / box.volume == pytest.approx(0.45, rel=1e-12)


def test_min_gap_honoured():
    x, _, box = random_packing(400, 0.35, seed=11, min_gap=0.2)
    r = brute_min_distance(x, box)
    assert r >= 2.2
    # the helper (cell list over pair images) against brute force
    assert min_gap(x, box) == pytest.approx(r - 2.0, abs=1e-12)


def test_min_gap_helper_on_random_points():
    rng = np.random.default_rng(0)
    box = fsd.Box((9.0, 9.0, 9.0), 0.25)
    x = rng.random((60, 3)) * 9.0
    r = brute_min_distance(x, box)
    assert min_gap(x, box) == pytest.approx(r - 2.0, abs=1e-12)
    assert min_gap(x, box, cutoff=r + 0.1) == pytest.approx(r - 2.0, abs=1e-12)
    assert min_gap(x, box, cutoff=0.9 * r) == math.inf
    # a single sphere: its nearest own image is one box length away
    assert min_gap(np.zeros((1, 3)), fsd.Box((5.0, 5.0, 5.0))) == pytest.approx(3.0)


def test_reproducible_from_seed():
    a = random_packing(200, 0.4, seed=5)
    b = random_packing(200, 0.4, seed=5)
    c = random_packing(200, 0.4, seed=6)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]) and a[2] == b[2]
    assert not np.allclose(a[0], c[0]) and not np.allclose(a[1], c[1])


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(N=0, phi=0.3),
        dict(N=2.5, phi=0.3),
        dict(N=10, phi=0.0),
        dict(N=10, phi=-0.1),
        dict(N=10, phi=0.56),
        dict(N=10, phi=0.3, min_gap=-0.01),
        dict(N=10, phi=0.3, min_gap=float("nan")),
        dict(N=10, phi=0.5, min_gap=0.1),  # 0.5 * 1.05**3 = 0.579 > 0.55
        dict(N=10, phi=0.3, box=fsd.Box.cubic(10, 0.2)),  # box and phi disagree
        dict(N=1, phi=0.55),  # box side 1.97 < 2: the sphere overlaps its own image
        dict(N=10, phi=0.3, max_sweeps=0),
    ],
)
def test_bad_input(kwargs):
    kwargs.setdefault("seed", 1)
    with pytest.raises(ValueError, match="random_packing"):
        random_packing(**kwargs)


def test_budget_exhausted_raises():
    with pytest.raises(RuntimeError, match="max_sweeps"):
        random_packing(500, 0.45, seed=1, max_sweeps=3)


def test_orientations_uniform_on_sphere():
    N = 4000
    _, p, _ = random_packing(N, 0.05, seed=3)
    assert np.allclose(np.linalg.norm(p, axis=1), 1.0, atol=1e-14)
    # for uniform unit vectors 3N |<p>|^2 is chi-square with 3 degrees of freedom
    assert 3 * N * np.sum(p.mean(axis=0) ** 2) < stats.chi2.ppf(1 - 1e-4, 3)
    # <p p> = I/3; Var(p_x^2) = 1/5 - 1/9 = 4/45, Var(p_x p_y) = 1/15 (<p^4> = 1/5, <px^2 py^2> = 1/15)
    Q = p.T @ p / N - np.eye(3) / 3
    sig = np.where(np.eye(3, dtype=bool), math.sqrt(4 / 45 / N), math.sqrt(1 / 15 / N))
    assert np.all(np.abs(Q) < 5 * sig)
    # Archimedes: each Cartesian component of a uniform unit vector is uniform on [-1, 1]
    for k in range(3):
        assert stats.kstest(p[:, k], stats.uniform(-1, 2).cdf).pvalue > 1e-3


def test_balanced_orientations_have_exact_zero_moments():
    N = 1024
    _, p, _ = random_packing(N, 0.05, seed=3, orientations="balanced")
    assert p.shape == (N, 3)
    assert np.allclose(np.linalg.norm(p, axis=1), 1.0, atol=1e-14)
    Q = p.T @ p / N
    # exactly: no polar order, no off-diagonal second moment, p_x^2 and p_y^2 alike
    assert np.abs(p.mean(axis=0)).max() < 1e-15
    assert abs(Q[0, 1]) < 1e-15 and abs(Q[0, 2]) < 1e-15 and abs(Q[1, 2]) < 1e-15
    assert abs(Q[0, 0] - Q[1, 1]) < 1e-15
    # only <p_z^2> is left to chance: 1/3 within the sampling error of N/8 draws
    assert abs(Q[2, 2] - 1 / 3) < 5 * math.sqrt(4 / 45 / (N // 8))
    # the set members are uniform on the sphere, like the random draw
    for k in range(3):
        assert stats.kstest(p[:, k], stats.uniform(-1, 2).cdf).pvalue > 1e-3
    # the random draw of the same size does have a nonzero <p_x p_y> (so the check can fail)
    _, q, _ = random_packing(N, 0.05, seed=3)
    assert abs((q.T @ q / N)[0, 1]) > 1e-6


def test_balanced_orientations_input_checks():
    with pytest.raises(ValueError, match="divisible by 8"):
        random_packing(12, 0.1, seed=1, orientations="balanced")
    with pytest.raises(ValueError, match="orientations must be one of"):
        random_packing(16, 0.1, seed=1, orientations="isotropic")
    a = random_packing(16, 0.1, seed=5, orientations="balanced")
    b = random_packing(16, 0.1, seed=5, orientations="balanced")
    assert all(np.array_equal(u, v) for u, v in zip(a[:2], b[:2]))


def test_q6_reference_lattices():
    """The Q6 checker reproduces Steinhardt et al. (1983), Table I: fcc 0.575, sc 0.354."""
    n = 4
    cell = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.array([[i, j, k] for i in range(n) for j in range(n) for k in range(n)], float)
    a = 2.0 * math.sqrt(2.0)  # touching unit spheres
    fcc = ((grid[:, None, :] + cell[None]) * a).reshape(-1, 3)
    q_fcc, _ = global_q6(fcc, fsd.Box((n * a,) * 3), 2.4)
    assert q_fcc == pytest.approx(0.57452, abs=1e-4)
    sc = grid * 2.0
    q_sc, _ = global_q6(sc, fsd.Box((2.0 * n,) * 3), 2.4)
    assert q_sc == pytest.approx(1 / math.sqrt(8), abs=1e-4)


def test_packing_is_disordered(dense):
    x, _, box = dense
    # bonds = first neighbour shell; for isotropically random bonds E[Q6^2] = 1/N_bonds
    q6, nb = global_q6(x, box, 2.4)
    assert nb > 1000
    assert q6 < 4.0 / math.sqrt(nb)  # fcc would give 0.575
    # centres uniform in each coordinate (chi-square over 10 bins)
    s = box.fractional(x)
    for k in range(3):
        counts = np.bincount((s[:, k] * 10).astype(int), minlength=10)
        assert stats.chisquare(counts).pvalue > 1e-3


def test_tiny_feasible_systems():
    # N = 2 in a cube at phi = 0.55 fits as bcc: centre distance L*sqrt(3)/2 = 2.147 > 2
    x, _, box = random_packing(2, 0.55, seed=4)
    assert brute_min_distance(x, box) >= 2.0 and min_gap(x, box) >= 0.0
    for seed in range(5):
        x, _, box = random_packing(8, 0.55, seed=seed)
        assert min_gap(x, box) >= 0.0


def test_infeasible_tiny_box_raises():
    # tilt -1/2, side L: the lattice's deepest hole is 5L/8 from the nearest point in the
    # shear plane and L/2 out of it, sqrt((5L/8)^2 + (L/2)^2) = 1.984 < 2 for N = 2 at 0.55,
    # so a second sphere cannot fit anywhere
    box = fsd.Box.cubic(2, 0.55, tilt=-0.5)
    L = box.L[0]
    assert math.hypot(5 * L / 8, L / 2) < 2.0
    with pytest.raises(RuntimeError, match="no packing"):
        random_packing(2, 0.55, seed=1, box=box, max_sweeps=4000)
