"""The contact law (docs/contact_law.md): forces and stresses worked by hand,
the lubrication floor, and the options reaching a run."""

import math

import numpy as np
import pytest

import fsd
from fsd.dynamics.forces import contact_length, repulsion
from fsd.dynamics.integrators import approach_limited_step
from fsd.operators.nearfield import NearField
from fsd.runs.config import ConfigError, validate
from fsd.runs.driver import run
from fsd.runs.trajectory import open_trajectory

ROUGH = math.sqrt(1e-5)  # the authors' roughness sqrt(epsq)
KN = 1e4


def pair(r, L=20.0):
    """Two spheres on a line along x at centre distance r, in a box of side L."""
    box = fsd.Box(L)
    x = np.array([[5.0, 5.0, 5.0], [5.0 + r, 5.0, 5.0]])
    return x, box


def by_hand(r, F0=10.0, kappa=100.0, rough=0.0, k_n=0.0):
    """The law of docs/contact_law.md, written out."""
    rc = 2.0 + rough
    if r < rc and k_n > 0:
        return F0 + k_n * (rc - r)
    return F0 * math.exp(-kappa * (r - rc))


@pytest.mark.parametrize(
    "r, rough, k_n",
    [
        (2.013, 0.0, 0.0),  # the paper's text
        (1.995, 0.0, 0.0),  # overlapping: the exponential continues
        (2.0100, ROUGH, KN),  # above r_col: exponential from r_col
        (2.0020, ROUGH, KN),  # below r_col: the spring
        (1.9990, ROUGH, KN),  # overlapping: the spring
        (2.0020, ROUGH, 0.0),  # rough, no spring: the exponential continues
    ],
)
def test_force_and_stresslet_of_one_pair_by_hand(r, rough, k_n):
    x, box = pair(r)
    pf = repulsion(x, box, 10.0, 100.0, 0.1, roughness=rough, k_n=k_n)
    F = by_hand(r, rough=rough, k_n=k_n)
    # particle 0 is pushed in -x, particle 1 in +x
    assert pf.force[0] == pytest.approx([-F, 0.0, 0.0], rel=1e-10, abs=1e-12)
    assert pf.force[1] == pytest.approx([F, 0.0, 0.0], rel=1e-10, abs=1e-12)
    # the pair's stresslet -1/2 sum r_ij F_ij over both particles: -r F in xx
    S = pf.virial.sum(axis=0)
    expected = np.zeros((3, 3))
    expected[0, 0] = -r * F
    assert np.allclose(S, expected, rtol=1e-10, atol=1e-10)
    assert pf.min_gap == pytest.approx(r - 2.0)  # the overlap check: from contact


def test_worked_numbers():
    # the authors' law at r = 2.002: 10 + 1e4 (0.0031623 - 0.002) = 21.6228
    x, box = pair(2.002)
    pf = repulsion(x, box, 10.0, 100.0, 0.1, roughness=ROUGH, k_n=KN)
    assert -pf.force[0, 0] == pytest.approx(21.6227766, rel=1e-9)
    # at r = 2.01 the exponential from r_col: 10 exp(-100 (0.01 - 0.0031623)) = 5.0471
    x, box = pair(2.01)
    pf = repulsion(x, box, 10.0, 100.0, 0.1, roughness=ROUGH, k_n=KN)
    assert -pf.force[0, 0] == pytest.approx(10.0 * math.exp(-0.68377223), rel=1e-7)
    # smooth: 10 exp(-1) at h = 0.01
    pf = repulsion(x, box, 10.0, 100.0, 0.1)
    assert -pf.force[0, 0] == pytest.approx(10.0 / math.e, rel=1e-12)


def test_continuous_at_the_collision_distance():
    rc = 2.0 + ROUGH
    f = []
    for r in (rc - 1e-12, rc + 1e-12):
        x, box = pair(r)
        f.append(-repulsion(x, box, 10.0, 100.0, 0.1, roughness=ROUGH, k_n=KN).force[0, 0])
    assert f[0] == pytest.approx(10.0, abs=1e-7) and f[1] == pytest.approx(10.0, abs=1e-7)


def test_cutoff_is_measured_from_contact():
    for r, on in ((2.0999, True), (2.1001, False)):
        x, box = pair(r)
        pf = repulsion(x, box, 10.0, 100.0, 0.1, roughness=ROUGH, k_n=KN)
        assert (abs(pf.force[0, 0]) > 0) == on


def test_default_law_is_the_smooth_exponential_to_the_bit(rng):
    box = fsd.Box(8.0, 0.2)
    x = rng.uniform(0, 8, (50, 3))
    a = repulsion(x, box, 10.0, 100.0, 0.1)
    b = repulsion(x, box, 10.0, 100.0, 0.1, roughness=0.0, k_n=0.0)
    assert np.array_equal(a.force, b.force) and np.array_equal(a.virial, b.virial)
    # and the spring alone (no roughness) changes only overlapping pairs
    c = repulsion(x, box, 10.0, 100.0, 0.1, k_n=KN)
    overl = (a.pairs.r < 2.0).any()
    assert np.array_equal(a.force, c.force) != overl


def test_newton_and_positive_pressure_with_the_spring(rng):
    box = fsd.Box(6.0, -0.3)
    x = rng.uniform(0, 6, (40, 3))
    pf = repulsion(x, box, 10.0, 100.0, 0.1, roughness=ROUGH, k_n=KN)
    assert np.abs(pf.force).max() > 0
    assert np.allclose(pf.force.sum(axis=0), 0.0, atol=1e-12 * np.abs(pf.force).sum())
    assert -np.trace(pf.virial.sum(axis=0)) > 0  # repulsion: positive particle pressure


def test_contact_length():
    assert contact_length(10.0, 100.0) == pytest.approx(0.01)
    assert contact_length(10.0, 100.0, KN) == pytest.approx(1e-3)  # F0/k_n
    assert contact_length(10.0, 100.0, 10.0) == pytest.approx(0.01)  # soft spring: 1/kappa
    assert contact_length(0.0, 100.0, KN) == pytest.approx(0.01)


def test_approach_limit_counts_gaps_from_the_collision_distance():
    x, box = pair(2.0 + ROUGH + 0.02)
    pl = box.pairs(x, 2.25)
    U = np.array([[1.0, 0, 0], [-1.0, 0, 0]])  # closing at speed 2
    assert approach_limited_step(pl, U, 0.0, 20.0, 1.0, 0.01) == pytest.approx((0.02 + ROUGH) / 2)
    assert approach_limited_step(pl, U, 0.0, 20.0, 1.0, 0.01, contact=2.0 + ROUGH) == pytest.approx(
        0.02 / 2
    )
    # inside r_col the floor holds
    x, box = pair(2.0 + ROUGH / 2)
    pl = box.pairs(x, 2.25)
    assert approach_limited_step(pl, U, 0.0, 20.0, 1.0, 1e-3, contact=2.0 + ROUGH) == pytest.approx(
        1e-3 / 2
    )


def test_lubrication_floor_freezes_every_resistance():
    # two spheres at gaps below a floor of 0.004 see the resistances at 0.004
    mats = []
    for r in (2.001, 2.003, 2.004):
        x, box = pair(r)
        mats.append(NearField(x, box, h_min=0.004).dense())
    assert np.array_equal(mats[0], mats[2]) and np.array_equal(mats[1], mats[2])
    x, box = pair(2.003)
    assert not np.allclose(NearField(x, box, h_min=1e-3).dense(), mats[2])


def test_config_options_and_their_bounds():
    c = validate({"repulsion": {"roughness": ROUGH, "k_n": KN}, "lubrication_floor": 1e-3})
    assert c.repulsion.roughness == ROUGH and c.repulsion.k_n == KN
    flat = c.flat()
    assert flat["roughness"] == ROUGH and flat["k_n"] == KN and flat["lubrication_floor"] == 1e-3
    for bad in (
        {"repulsion": {"roughness": -1e-3}},
        {"repulsion": {"k_n": -1.0}},
        {"lubrication_floor": 0.0},
    ):
        with pytest.raises(ConfigError):
            validate(bad)


BASE = dict(
    N=16,
    phi=0.4,
    squirmer={"B2": 0.2},
    shear_rate=3.0,
    model="fsd",
    integrator="adaptive",
    t_end=0.2,
    output={"frame_every": 4, "series_every": 1, "checkpoint_every": 100},
    seed=3,
)


def _series(path, names=("stress_inter", "stress_hydro", "min_gap")):
    with open_trajectory(path) as ds:
        return {k: ds[k].values.copy() for k in names if k in ds}


def test_options_reach_the_run(tmp_path):
    """Defaults given explicitly change nothing, to the bit; the authors' law and
    another floor change the stresses of a dense sheared run."""
    ref = _series(run(BASE, tmp_path / "ref.nc"))
    same = _series(
        run(
            BASE | {"repulsion": {"roughness": 0.0, "k_n": 0.0}, "lubrication_floor": 1e-3},
            tmp_path / "same.nc",
        )
    )
    for k in ref:
        assert np.array_equal(ref[k], same[k]), k
    rough = _series(
        run(BASE | {"repulsion": {"roughness": ROUGH, "k_n": KN}}, tmp_path / "rough.nc")
    )
    assert not np.allclose(rough["stress_inter"], ref["stress_inter"])
    floor = _series(run(BASE | {"lubrication_floor": 0.05}, tmp_path / "floor.nc"))
    assert not np.allclose(floor["stress_hydro"], ref["stress_hydro"])
