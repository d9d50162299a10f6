"""Orientational order, P(p) on the equal-area map grid, and eq:visc_sq."""

import math

import numpy as np
import pytest

from fsd.analysis.estimate import Estimate
from fsd.analysis.orientation import (
    dilute_shaker_viscosity,
    map_coordinates,
    nematic_order,
    orientation_distribution,
    orientation_observables,
    polar_order,
    sphere_grid,
    sphere_histogram,
)
from fsd.analysis.synthetic import trajectory_dataset


def _uniform(rng, n):
    p = rng.standard_normal((n, 3))
    return p / np.linalg.norm(p, axis=1)[:, None]


def test_aligned_nematic_and_polar_order_are_one():
    p = np.tile([0.6, 0.8, 0.0], (50, 1))
    assert nematic_order(p) == pytest.approx(1.0)
    assert polar_order(p) == pytest.approx(1.0)
    # apolar alignment (half the particles flipped): nematic 1, polar 0
    p[::2] *= -1
    assert nematic_order(p) == pytest.approx(1.0)
    assert polar_order(p) == pytest.approx(0.0, abs=1e-12)


def test_planar_isotropic_nematic_is_one_quarter():
    # p uniform on a circle in the xy plane: ⟨pp⟩ = diag(1/2, 1/2, 0), Q eigenvalues 1/4, 1/4, −1/2
    a = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    p = np.column_stack([np.cos(a), np.sin(a), np.zeros_like(a)])
    assert nematic_order(p) == pytest.approx(0.25)


def test_isotropic_order_at_the_finite_N_level(rng):
    N, reps = 1000, 300
    lam, pol = [], []
    for _ in range(reps):
        p = _uniform(rng, N)
        lam.append(nematic_order(p))
        pol.append(polar_order(p))
    lam, pol = np.array(lam), np.array(pol)
    # ⟨|⟨p⟩|²⟩ = 1/N exactly for independent unit vectors
    assert np.mean(pol**2) == pytest.approx(1.0 / N, rel=0.15)
    # E tr Q² = (9/4)(2/3)/N = 3/(2N); a traceless 3x3 has sqrt(T/6) ≤ λ_max ≤ sqrt(2T/3),
    # so λ lies between 0.5/√N and 1/√N on the scale of sqrt(E tr Q²)
    assert 0.5 / math.sqrt(N) < np.mean(lam) < 1.0 / math.sqrt(N)
    # and λ falls as 1/√N
    lam_small = np.mean([nematic_order(_uniform(rng, N // 16)) for _ in range(reps)])
    assert lam_small / np.mean(lam) == pytest.approx(4.0, rel=0.15)


def test_map_orientation_convention():
    # flow x at the centre, y at the north pole, −z eastward (λ = +90°)
    lon, lat = map_coordinates(np.array([[1, 0, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1.0]]))
    np.testing.assert_allclose(np.degrees(lat), [0, 90, 0, 0], atol=1e-12)
    np.testing.assert_allclose(np.degrees(lon[[0, 2, 3]]), [0, 90, -90], atol=1e-12)


def test_grid_is_equal_area():
    # each bin's solid angle from the spherical-rectangle formula Δλ·(sin β2 − sin β1)
    g = sphere_grid(24, 12)
    lat_e = np.arcsin(g.sinlat_edges)
    area = np.diff(g.lon_edges)[None, :] * np.diff(np.sin(lat_e))[:, None]
    np.testing.assert_allclose(area, g.solid_angle)
    assert area.sum() == pytest.approx(4 * np.pi)


def test_uniform_distribution_is_one_and_normalised(rng):
    nf, N = 40, 500
    p = np.stack([_uniform(rng, N) for _ in range(nf)])
    ds = trajectory_dataset(box_L=10.0, frame_time=np.arange(nf), orientation=p)
    grid = sphere_grid(18, 9)
    res = orientation_distribution(ds, t0=0.0, grid=grid)
    P = res["P"]
    # ∫ P dΩ = 4π (uniform = 1)
    assert np.sum(P) * grid.solid_angle == pytest.approx(4 * np.pi)
    # block errors (8 blocks): z follows Student's t with 7 d.o.f., variance 7/5
    z = (P - 1) / res["P_stderr"]
    assert 0.7 < np.mean(z**2) < 3.0
    assert abs(np.mean(z)) < 0.5 and np.max(np.abs(z)) < 10
    # the block errors agree with the counting error of m independent axes, each
    # giving half a count at ±p: var(P) = nb² q(1 − 2q)/(2m), q = 1/nb
    m = nf * N
    nb = grid.n_lat * grid.n_lon
    counting = nb * np.sqrt((1 / nb) * (1 - 2 / nb) / (2 * m))
    assert np.median(res["P_stderr"]) == pytest.approx(counting, rel=0.25)
    assert np.std(P[: grid.n_lat // 2]) == pytest.approx(counting, rel=0.25)
    # apolar: P(p) = P(−p), i.e. the map is symmetric under (λ, β) → (λ + π, −β)
    np.testing.assert_allclose(P, np.roll(P[::-1, :], grid.n_lon // 2, axis=1))


def test_distribution_peaks_where_particles_point():
    grid = sphere_grid(36, 18)
    # every particle along the extensional axis (1, 1, 0)/√2: latitude 45°, longitude 0
    v = np.tile([1.0, 1.0, 0.0], (10, 1)) / math.sqrt(2)
    h = sphere_histogram(v, grid, apolar=False)
    i, j = np.unravel_index(np.argmax(h), h.shape)
    assert math.degrees(grid.lat[i]) == pytest.approx(45, abs=6)
    assert abs(math.degrees(grid.lon[j])) < 10
    assert h.sum() == pytest.approx(10)
    # apolar: half the weight at p, half at −p (latitude −45°, longitude 180°)
    ha = sphere_histogram(v, grid, apolar=True)
    assert ha[i, j] == pytest.approx(5)
    k = np.argwhere(ha == 5)
    assert len(k) == 2 and math.degrees(grid.lat[k[0][0]]) == pytest.approx(-45, abs=6)


def test_orientation_observables_and_dilute_viscosity(rng):
    nf, N = 30, 400
    a = math.radians(30)
    base = np.array([math.cos(a), math.sin(a), 0.0])
    p = np.tile(base, (nf, N, 1))
    ds = trajectory_dataset(
        box_L=12.0, frame_time=np.arange(nf), orientation=p, shear_rate=0.5, B2=0.2
    )
    obs = orientation_observables(ds, t0=0.0)
    assert obs["pxpy"].value == pytest.approx(math.cos(a) * math.sin(a))
    assert obs["nematic"].value == pytest.approx(1.0)
    phi = ds.attrs["phi"]
    # eq:visc_sq with the known ⟨p_x p_y⟩
    expect = 1 + (2.5 + 3 * 0.2 / 0.5 * math.cos(a) * math.sin(a)) * phi
    assert obs["eta_r_dilute"].value == pytest.approx(expect)


def test_dilute_viscosity_limits():
    # ⟨p_x p_y⟩ = 0 gives Einstein's 1 + 2.5φ; the error propagates linearly
    e = dilute_shaker_viscosity(0.1, 0.2, 0.1, Estimate(0.0, 0.01))
    assert e.value == pytest.approx(1.25)
    assert e.stderr == pytest.approx(3 * 0.2 / 0.1 * 0.1 * 0.01)
