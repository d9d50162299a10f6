"""Lees–Edwards box: wrapping, minimum image, tilt equivalence, pair lists."""

import itertools

import numba
import numpy as np
import pytest

from fsd import Box
from fsd.kernels import cells


def brute_pairs(box, x, rc):
    """All pair images within rc by explicit image enumeration."""
    H = box.lattice
    K = int(np.ceil(rc / box.widths.min())) + 2
    found = set()
    n = len(x)
    for n_img in itertools.product(range(-K, K + 1), repeat=3):
        shift = H @ np.array(n_img, dtype=float)
        for i in range(n):
            d = x + shift - x[i]
            r = np.linalg.norm(d, axis=1)
            for j in np.nonzero(r < rc)[0]:
                if j < i or (j == i and n_img <= (0, 0, 0)):
                    continue
                found.add((i, int(j), n_img))
    return found


def test_tilt_wraps_and_half_tilts_are_one_lattice():
    b = Box(10.0, 0.5)
    assert b.tilt == -0.5
    assert Box(10.0, 1.25).tilt == pytest.approx(0.25)
    assert Box(10.0, -0.75).tilt == pytest.approx(0.25)
    plus = Box(10.0, 0.5, wrap=False).lattice
    minus = Box(10.0, -0.5).lattice
    # the two bases generate one lattice: the change of basis is unimodular
    T = np.linalg.solve(minus, plus)
    assert np.allclose(T, np.round(T)) and abs(round(np.linalg.det(T))) == 1


def test_non_cubic_tilt_period():
    b = Box((20.0, 10.0, 10.0), 1.2)  # period Lx/Ly = 2: [-1, 1)
    assert b.tilt == pytest.approx(-0.8)


def test_bad_box():
    with pytest.raises(ValueError):
        Box((1.0, -1.0, 1.0))
    with pytest.raises(ValueError):
        Box(1.0, float("nan"))


def test_wrap_lees_edwards():
    b = Box(10.0, 0.3)
    x = np.array([[1.0, 12.0, 3.0]])  # one period up in y: x shifts by -0.3*10
    w = b.wrap(x)
    assert np.allclose(w, [[1.0 - 3.0 + 10.0, 2.0, 3.0]])
    rng = np.random.default_rng(1)
    y = rng.uniform(-50, 50, (200, 3))
    w = b.wrap(y)
    assert np.all((w >= 0) & (w < 10.0))
    # wrapped and original differ by a lattice vector
    n = np.linalg.solve(b.lattice, (y - w).T)
    assert np.allclose(n, np.round(n), atol=1e-9)


@pytest.mark.parametrize("tilt", [0.0, 0.3, -0.5, 0.49])
def test_minimum_image_is_shortest(tilt):
    b = Box((9.0, 10.0, 11.0), tilt)
    rng = np.random.default_rng(2)
    d = rng.uniform(-30, 30, (300, 3))
    m = b.minimum_image(d)
    H = b.lattice
    best = np.full(len(d), np.inf)
    for n_img in itertools.product(range(-5, 6), repeat=3):
        best = np.minimum(best, np.linalg.norm(m + H @ np.array(n_img, float), axis=1))
    assert np.allclose(np.linalg.norm(m, axis=1), best)
    n = np.linalg.solve(H, (d - m).T)
    assert np.allclose(n, np.round(n), atol=1e-9)


@pytest.fixture(params=["serial", "threaded"])
def search(request, monkeypatch):
    """Run Box.pairs on the serial or on the threaded cell-list kernel."""
    if request.param == "threaded":
        if numba.config.NUMBA_NUM_THREADS < 2:
            pytest.skip("numba has one thread")
        monkeypatch.setattr(cells, "PARALLEL_THRESHOLD", 1)
        monkeypatch.setattr(cells, "pair_images", None)  # fail if the serial one is called
        before = numba.get_num_threads()
        numba.set_num_threads(2)
        yield request.param
        numba.set_num_threads(before)
    else:
        monkeypatch.setattr(cells, "pair_images_parallel", None)
        yield request.param


@pytest.mark.parametrize("tilt", [0.0, 0.3, -0.5, 0.5])
@pytest.mark.parametrize("L,rc", [(10.0, 2.5), (6.0, 4.0), (5.0, 7.5)])
def test_pairs_match_brute_force(tilt, L, rc, search):
    b = Box((L, 1.1 * L, 0.9 * L), tilt, wrap=False)
    rng = np.random.default_rng(3)
    x = rng.uniform(0, L, (25, 3))
    if tilt != 0.3:  # unwrapped input must work too
        x = b.wrap(x)
    pl = b.pairs(x, rc)
    got = {(int(i), int(j), tuple(int(v) for v in m)) for i, j, m in zip(pl.i, pl.j, pl.image)}
    assert len(got) == len(pl)  # no pair image twice
    assert got == brute_pairs(b, x, rc)
    # d really is x_j + H n - x_i
    assert np.allclose(pl.d, x[pl.j] + pl.image @ b.lattice.T - x[pl.i])
    assert np.all(pl.r < rc)


@pytest.mark.parametrize("tilt", [0.0, 0.37])
def test_within_is_the_search_at_the_smaller_cutoff(tilt):
    b = Box((7.0, 8.0, 6.5), tilt)
    x = b.wrap(np.random.default_rng(8).uniform(0, 8, (40, 3)))
    wide = b.pairs(x, 5.5)
    for rc in (2.2, 4.0, 5.5):
        sub = wide.within(rc)
        got = {
            (int(i), int(j), tuple(int(v) for v in m)) for i, j, m in zip(sub.i, sub.j, sub.image)
        }
        assert got == brute_pairs(b, x, rc)
        assert sub.cutoff == rc and np.all(sub.r < rc)
        assert np.allclose(sub.d, x[sub.j] + sub.image @ b.lattice.T - x[sub.i])
    with pytest.raises(ValueError):
        wide.within(6.0)  # beyond what was searched


def test_self_images_when_cutoff_exceeds_box():
    b = Box(3.0)
    pl = b.pairs(np.array([[1.0, 1.0, 1.0]]), 3.5)
    assert len(pl) == 3  # +x, +y, +z neighbours (the -n copies are not repeated)
    assert np.allclose(np.sort(pl.r), 3.0)
