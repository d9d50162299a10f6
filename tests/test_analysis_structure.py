"""Pair structure: ideal gas, simple cubic lattice, tilted boxes, a brute-force image sum."""

import itertools
import math

import numpy as np
import pytest

from fsd import Box
from fsd.analysis.structure import StructureAccumulator, structure_observables
from fsd.analysis.synthetic import trajectory_dataset


def _lattice(n, a=1.0):
    g = np.arange(n) * a + 0.5 * a
    return np.array(list(itertools.product(g, g, g)), dtype=np.float64)


def test_ideal_gas_rdf_is_one(rng):
    N, L, frames = 300, 10.0, 30
    acc = StructureAccumulator(N, L**3, r_max=5.0, dr=0.25)
    for _ in range(frames):
        acc.add(rng.uniform(0, L, (N, 3)), Box((L, L, L)))
    g = acc.rdf()
    ok = g["r"] > 0.75  # the first bins hold few pairs
    z = (g["g"][ok] - 1.0) / g["g_stderr"][ok]
    assert np.all(np.abs(z) < 4.5)
    assert abs(np.mean(z)) < 1.0
    # the whole-range average is 1 to within a percent
    w = 4 * np.pi * g["r"][ok] ** 2
    assert np.sum(g["g"][ok] * w) / np.sum(w) == pytest.approx(1.0, abs=0.01)


@pytest.mark.parametrize("tilt", [0.3, -0.5, 0.5])
def test_ideal_gas_rdf_in_tilted_box_beyond_half_box(rng, tilt):
    # r_max beyond half the face width: every periodic image must be counted
    N, L = 150, 8.0
    box = Box((L, L, L), tilt)
    acc = StructureAccumulator(N, L**3, r_max=6.0, dr=0.5)
    for _ in range(20):
        acc.add(box.wrap(rng.uniform(0, L, (N, 3))), box)
    g = acc.rdf()
    ok = g["r"] > 1.0
    z = (g["g"][ok] - 1.0) / g["g_stderr"][ok]
    assert np.all(np.abs(z) < 4.5)


def test_simple_cubic_shells_and_coordination():
    n, a = 5, 1.0
    x = _lattice(n, a)
    L = n * a
    acc = StructureAccumulator(x.shape[0], L**3, r_max=2.1, dr=0.03)
    acc.add(x, Box((L, L, L)))
    g = acc.rdf()
    nb = g["neighbours"]
    # simple cubic shells: distance² = 1, 2, 3, 4 with 6, 12, 8, 6 neighbours
    for d2, z in ((1, 6), (2, 12), (3, 8), (4, 6)):
        k = np.searchsorted(acc.edges, math.sqrt(d2) * a) - 1
        assert nb[k] == pytest.approx(z)
    assert nb.sum() == pytest.approx(6 + 12 + 8 + 6)


@pytest.mark.parametrize("n,tilt", [(5, 0.2), (5, -0.4), (4, 0.5), (4, -0.5), (4, 0.25)])
def test_lattice_invariant_under_lattice_shift_tilt(n, tilt):
    # with n sites per side, a tilt that is a multiple of 1/n shifts the images
    # by whole lattice spacings: g(r) must not change
    x = _lattice(n)
    L = float(n)
    ref = StructureAccumulator(x.shape[0], L**3, r_max=2.1, dr=0.03)
    ref.add(x, Box((L, L, L)))
    acc = StructureAccumulator(x.shape[0], L**3, r_max=2.1, dr=0.03)
    box = Box((L, L, L), tilt, wrap=False)
    acc.add(box.wrap(x), box)
    np.testing.assert_allclose(acc.rdf()["neighbours"], ref.rdf()["neighbours"])


def test_lattice_changes_under_non_lattice_tilt():
    # negative control: a shift of half a spacing moves the images off the lattice
    n = 5
    x = _lattice(n)
    L = float(n)
    ref = StructureAccumulator(x.shape[0], L**3, r_max=2.1, dr=0.03)
    ref.add(x, Box((L, L, L)))
    acc = StructureAccumulator(x.shape[0], L**3, r_max=2.1, dr=0.03)
    box = Box((L, L, L), 0.1)
    acc.add(box.wrap(x), box)
    assert not np.allclose(acc.rdf()["neighbours"], ref.rdf()["neighbours"])


def test_tilt_plus_minus_half_same_structure(rng):
    N, L = 120, 7.0
    x = rng.uniform(0, L, (N, 3))
    p = rng.standard_normal((N, 3))
    p /= np.linalg.norm(p, axis=1)[:, None]
    res = []
    for tilt in (0.5, -0.5):
        box = Box((L, L, L), tilt, wrap=False)
        acc = StructureAccumulator(N, L**3, r_max=5.0, dr=0.1)
        acc.add(box.wrap(x), box, p)
        res.append(acc)
    np.testing.assert_allclose(res[0].rdf()["g"], res[1].rdf()["g"])
    np.testing.assert_allclose(res[0].shear_plane()["g"], res[1].shear_plane()["g"], atol=1e-12)
    np.testing.assert_allclose(res[0].h_mu, res[1].h_mu)


def test_rdf_counts_match_brute_force_image_sum(rng):
    # second method: explicit sum over the images n of the tilted lattice
    N, L, tilt, r_max = 40, 5.0, 0.37, 4.0
    box = Box((L, L, L), tilt)
    x = box.wrap(rng.uniform(0, L, (N, 3)))
    edges = np.arange(0, r_max + 1e-9, 0.5)
    H = box.lattice
    brute = np.zeros(edges.size - 1)
    for img in itertools.product(range(-3, 4), repeat=3):
        shift = H @ np.array(img, dtype=float)
        d = x[None, :, :] + shift - x[:, None, :]
        r = np.linalg.norm(d, axis=-1)
        if img == (0, 0, 0):
            r = r[~np.eye(N, dtype=bool)]
        brute += np.histogram(r.ravel(), bins=edges)[0]  # ordered pairs
    acc = StructureAccumulator(N, L**3, r_max=r_max, dr=0.5)
    acc.add(x, box)
    np.testing.assert_allclose(acc.h_r, brute)


def test_contact_distributions_uniform_and_aligned(rng):
    N, L = 400, 9.0
    acc = StructureAccumulator(N, L**3, r_max=3.0, dr=0.1, contact=(0.0, 2.2), n_mu=10)
    for _ in range(10):
        p = rng.standard_normal((N, 3))
        p /= np.linalg.norm(p, axis=1)[:, None]
        acc.add(rng.uniform(0, L, (N, 3)), Box((L, L, L), 0.2), p)
    m = acc.contact_orientation()
    assert np.sum(m["density"] * np.diff(acc.mu_edges)) == pytest.approx(2.0)
    assert np.all(np.abs(m["density"] - 1) < 4.5 * m["density_stderr"])
    d = acc.contact_directions()
    assert np.mean(d["P"]) == pytest.approx(1.0)
    assert np.all(np.abs(d["P"] - 1) < 5 * d["P_stderr"] + 1e-12)
    # shear-plane g(r, θ) of an ideal gas is 1 on average in every θ column
    sp = acc.shear_plane()
    band = (sp["r"] > 2.0) & (sp["r"] < 3.0)
    assert np.mean(sp["g"][band]) == pytest.approx(1.0, abs=0.05)


def test_contact_orientation_of_chains_along_p():
    # pairs along x at contact distance, every p along +x: p·r̂ = +1 for i→j and −1 for j→i
    x = np.array([[1.0, 1.0, 1.0], [3.0, 1.0, 1.0], [10.0, 10.0, 10.0], [12.0, 10.0, 10.0]])
    p = np.tile([1.0, 0.0, 0.0], (4, 1))
    L = 20.0
    acc = StructureAccumulator(4, L**3, r_max=3.0, contact=(0.0, 2.2), n_mu=4)
    acc.add(x, Box((L, L, L)), p)
    assert acc.h_mu.tolist() == [2, 0, 0, 2]
    d = acc.contact_directions()
    # all contact directions are ±x: the map centre (λ = 0, β = 0) and its antipode
    lon = np.degrees(d["lon"][d["P"] > 0])
    assert set(np.round(np.abs(lon)).tolist()) <= {5.0, 175.0}


def test_shear_plane_angle_convention():
    # one pair displaced along the compression axis (−1, 1)/√2, in the shear plane
    L = 20.0
    h = 2.2 / math.sqrt(2)
    x = np.array([[5.0, 5.0, 5.0], [5.0 - h, 5.0 + h, 5.0]])
    acc = StructureAccumulator(2, L**3, r_max=3.0, dr=0.5, n_theta=12)
    acc.add(x, Box((L, L, L)))
    sp = acc.shear_plane()
    hit = np.argwhere(acc.h_rt > 0)
    thetas = sorted(np.degrees(sp["theta"][hit[:, 1]]).round().tolist())
    # θ from +x towards +y: 135° (compression quadrant) and its antipode 315°
    assert thetas == [135.0, 315.0]
    assert sp["r"][hit[0, 0]] == pytest.approx(2.25)  # |r| = 2.2 lies in the bin [2, 2.5)


def test_structure_observables_from_dataset(rng):
    N, L, nf = 100, 8.0, 6
    t = np.arange(nf) * 1.0
    xu = rng.uniform(0, L, (nf, N, 3))
    ds = trajectory_dataset(box_L=(L, L, L), frame_time=t, unwrapped_position=xu, shear_rate=0.3)
    acc = structure_observables(ds, t0=0.0, dr=0.5)
    assert acc.frames == nf
    g = acc.rdf()
    assert np.sum(g["g"] * g["r"] ** 2) / np.sum(g["r"] ** 2) == pytest.approx(1.0, abs=0.1)


def test_block_errors_of_ideal_gas_match_counting_errors(rng):
    N, L, nf = 120, 8.0, 48
    xu = rng.uniform(0, L, (nf, N, 3))
    ds = trajectory_dataset(
        box_L=(L, L, L), frame_time=np.arange(nf) * 1.0, unwrapped_position=xu, shear_rate=0.2
    )
    acc = structure_observables(ds, t0=0.0, dr=0.25, n_blocks=8)
    assert len(acc.blocks) == 8 and acc.frames == nf
    g = acc.rdf()
    # counting (Poisson) error of independent frames, computed from the summed histogram
    e = acc.edges
    shell = 4 * np.pi / 3 * (e[1:] ** 3 - e[:-1] ** 3)
    poisson = 2 * np.sqrt(acc.h_r / 2) / (nf * N * (N - 1) / L**3 * shell)
    ok = g["r"] > 1.5
    assert np.median(g["g_stderr"][ok] / poisson[ok]) == pytest.approx(1.0, rel=0.25)
    z = (g["g"][ok] - 1) / g["g_stderr"][ok]
    assert np.mean(z**2) < 3.0
