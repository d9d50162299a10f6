"""Verlet lists with a skin under Lees–Edwards: the pairs of a new search, in an
order that does not depend on when the list was built."""

import numpy as np
import pytest

from fsd import Box
from fsd.verlet import VerletList, canonical


def _key_set(pl):
    """(i, j, image) of each pair image, self images with either sign mapped
    to one, so that two conventions compare."""
    out = set()
    for i, j, m in zip(pl.i, pl.j, pl.image):
        m = tuple(int(v) for v in m)
        if i > j:
            i, j, m = j, i, tuple(-v for v in m)
        if i == j:
            m = max(m, tuple(-v for v in m))
        out.add((int(i), int(j), m))
    return out


def _move(x, box, rng, step, strain):
    """Positions sheared by ``strain`` (affine), jiggled by up to ``step``, wrapped
    into the box advanced by that strain."""
    y = x + rng.uniform(-step, step, x.shape) / np.sqrt(3.0)
    y[:, 0] += strain * x[:, 1]
    nb = box.advanced(strain)
    return nb.wrap(y), nb


def _check_same(vl_pl, x, box, rc):
    direct = box.pairs(x, rc)
    assert _key_set(vl_pl) == _key_set(direct)
    assert len(vl_pl) == len(direct)
    # the vectors are x_j + H image - x_i of the current box
    assert np.allclose(vl_pl.d, x[vl_pl.j] + vl_pl.image @ box.lattice.T - x[vl_pl.i], atol=1e-12)
    assert np.allclose(vl_pl.r, np.linalg.norm(vl_pl.d, axis=1), rtol=1e-14)
    ci, cj, cimg, cd = canonical(direct)  # the order of the list's output
    assert np.array_equal(vl_pl.i, ci) and np.array_equal(vl_pl.j, cj)
    assert np.array_equal(vl_pl.image, cimg)
    assert np.allclose(vl_pl.d, cd, atol=1e-12)


@pytest.mark.parametrize("tilt", [0.0, 0.45, -0.3])
@pytest.mark.parametrize("L,rc", [(12.0, 4.0), (7.0, 4.5)])  # 7.0: several images per pair
def test_pairs_follow_the_motion_and_the_strain(tilt, L, rc):
    """Along a sheared trajectory crossing faces and the tilt's wrap, every call
    returns the set, vectors and canonical order of a new search."""
    rng = np.random.default_rng(11)
    box = Box((L, 1.1 * L, 0.95 * L), tilt)
    x = box.wrap(rng.uniform(0, L, (60, 3)))
    vl = VerletList(skin=0.6)
    for _ in range(40):
        for cut in (rc, 2.3):  # a smaller cutoff from the same candidates
            _check_same(vl.pairs(x, box, cut), x, box, cut)
        x, box = _move(x, box, rng, 0.05, 0.04)
    # strained by 1.6 in all: the tilt wrapped, and the list was kept for a while
    assert 1 < vl.builds < 40


def test_rebuilt_when_a_particle_moves_half_the_skin():
    box = Box(10.0)
    x = box.wrap(np.random.default_rng(2).uniform(0, 10, (30, 3)))
    vl = VerletList(skin=0.4)
    vl.pairs(x, box, 3.0)
    y = x.copy()
    y[5, 0] += 0.19  # 2 |ν| = 0.38 < 0.4: kept
    vl.pairs(box.wrap(y), box, 3.0)
    assert vl.builds == 1
    y[5, 0] += 0.02  # 0.42 > 0.4: rebuilt
    _check_same(vl.pairs(box.wrap(y), box, 3.0), box.wrap(y), box, 3.0)
    assert vl.builds == 2
    # a larger cutoff than the list reaches, or another box: rebuilt
    vl.pairs(box.wrap(y), box, 3.5)
    assert vl.builds == 3
    other = Box(11.0)
    _check_same(vl.pairs(other.wrap(y), other, 3.0), other.wrap(y), other, 3.0)
    assert vl.builds == 4


def test_rebuilt_when_the_strain_reaches_the_skin():
    box = Box(10.0)
    x = box.wrap(np.random.default_rng(4).uniform(0, 10, (30, 3)))
    vl = VerletList(skin=0.5)
    vl.pairs(x, box, 3.0)
    # (rc + skin) |ε| / 2 < skin: ε < 2 · 0.5 / 3.5 = 0.2857
    for strain, builds in ((0.28, 1), (0.29, 2)):
        y = x.copy()
        y[:, 0] += strain * x[:, 1]
        b = box.advanced(strain)
        _check_same(vl.pairs(b.wrap(y), b, 3.0), b.wrap(y), b, 3.0)
        assert vl.builds == builds


def test_output_does_not_depend_on_the_build():
    """Two lists built from different past positions give bitwise the same pairs."""
    rng = np.random.default_rng(5)
    box = Box((8.0, 8.0, 9.0), 0.2)
    x = box.wrap(rng.uniform(0, 8, (50, 3)))
    early = VerletList(skin=0.8)
    early.pairs(x, box, 4.0)
    for _ in range(5):
        x, box = _move(x, box, rng, 0.04, 0.03)
        early.pairs(x, box, 4.0)
    late = VerletList(skin=0.8)
    a, b = early.pairs(x, box, 4.0), late.pairs(x, box, 4.0)
    assert early.builds == 1 and late.builds == 1
    for name in ("i", "j", "d", "r", "image"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_bad_skin():
    with pytest.raises(ValueError):
        VerletList(skin=0.0)
    with pytest.raises(ValueError):
        VerletList().pairs(np.zeros((2, 3)), Box(5.0), -1.0)


def test_solve_with_the_list_agrees_with_the_search():
    """One fsd solve in the sheared box, its operators built from a list made
    at earlier positions, against the same solve with its own searches."""
    from fsd.model.solve import solve
    from fsd.operators.farfield import far_cutoff
    from fsd.runs.packing import random_packing

    n, phi = 64, 0.35
    box = Box.cubic(n, phi, 0.3)
    x, p, _ = random_packing(n, phi, seed=3, min_gap=0.02, box=box)
    rng = np.random.default_rng(0)
    vl = VerletList()
    rc = far_cutoff(box, n, 1e-3)
    vl.pairs(x, box, rc)
    x, box = _move(x, box, rng, 0.01, 0.02)
    kw = dict(shear_rate=1.0, orientations=p, B2=0.2, model="fsd", tol=1e-8)
    pl = vl.pairs(x, box, rc)
    assert vl.builds == 1
    a = solve(x, box, pairs=pl, **kw)
    b = solve(x, box, **kw)
    for name in ("U", "Omega", "S"):
        u, v = getattr(a, name), getattr(b, name)
        assert np.max(np.abs(u - v)) < 1e-10 * np.max(np.abs(v)), name


def test_a_run_does_not_depend_on_when_the_list_is_rebuilt(tmp_path, monkeypatch):
    """A sheared fsd run with the kept list (rebuilt rarely) and one with a
    skin so thin that every solve rebuilds it: bitwise the same trajectory."""
    import fsd.runs.driver as driver
    from fsd.runs.trajectory import FRAME_VARS, SERIES_VARS, open_trajectory

    cfg = dict(
        N=32, phi=0.35, squirmer={"B2": 0.2}, shear_rate=1.0, model="fsd", dt=0.01,
        t_end=0.2, integrator="adaptive", seed=3,
        output={"frame_every": 5, "series_every": 1, "checkpoint_every": 10},
    )  # fmt: skip
    lists = []

    def run_with(skin, name):
        def make():
            lists.append(VerletList(skin=skin))
            return lists[-1]

        monkeypatch.setattr(driver, "VerletList", make)
        with open_trajectory(driver.run(cfg, tmp_path / name)) as ds:
            return {k: ds[k].values.copy() for k in (*FRAME_VARS, *SERIES_VARS)}

    kept = run_with(0.5, "kept.nc")
    assert lists[0].builds < lists[0].uses / 4
    thin = run_with(1e-9, "thin.nc")
    assert lists[-1].builds == lists[-1].uses
    for k in kept:
        assert np.array_equal(kept[k], thin[k]), k


def test_pair_order_is_the_stable_argsort():
    """The far field's pair order (a counting sort) is numpy's stable argsort."""
    from fsd.kernels.cells import pair_order

    rng = np.random.default_rng(9)
    for n, P in ((1, 5), (7, 0), (50, 3000)):
        pi, pj = rng.integers(0, n, P), rng.integers(0, n, P)
        ref = np.argsort(np.minimum(pi, pj), kind="stable")
        assert np.array_equal(pair_order(pi, pj, n), ref)
