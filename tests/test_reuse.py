"""The preconditioner kept across solves (fsd.model.reuse): the answer still
meets the GMRES tolerance, the schedule rebuilds when it should, and a
rebuild from the checkpoint's numbers is bitwise the original."""

import numpy as np
import pytest

from fsd.box import Box
from fsd.dynamics.kinematics import squirmer_kinematics
from fsd.model.reuse import PreconditionerReuse, extrapolate, gain_along, trend_step
from fsd.model.saddle import SaddlePointSolver
from fsd.model.solve import rebuild_preconditioner, solve
from fsd.operators.farfield import FarFieldMobility
from fsd.operators.nearfield import NearField
from fsd.runs.packing import random_packing
from fsd.tensors import pack

TOL = 1e-4


@pytest.fixture(scope="module")
def moved():
    """A packing at φ = 0.35 and the same particles moved by ~0.02 a later."""
    x0, p, box = random_packing(24, 0.35, seed=5, min_gap=0.02)
    x1 = box.wrap(x0 + 0.02 * np.random.default_rng(1).standard_normal(x0.shape))
    box1 = Box(box.L, box.tilt + 0.01)
    return x0, box, x1, box1, p


def _system(x, box, p):
    far = FarFieldMobility(x, box, tol=TOL)
    near = NearField(x, box, pairs=far.pairs)
    _, _, Es = squirmer_kinematics(p, 0.0, 0.2, 0.0)
    Et = pack(Es)
    Et[:, 1] += 0.5  # plus a shear E_xy
    F = np.zeros((len(x), 6))
    F[0, 0], F[1, 0] = 1.0, -1.0
    return far, near, Et, F


def test_kept_preconditioner_meets_the_tolerance(moved):
    x0, box0, x1, box1, p = moved
    far0, near0, _, _ = _system(x0, box0, p)
    old = SaddlePointSolver(far0, near0).factors
    far, near, Et, F = _system(x1, box1, p)
    fresh = SaddlePointSolver(far, near)
    kept = SaddlePointSolver(far, near, factors=old)
    b = kept.rhs(Et, F)
    a = fresh.solve(Et, F, tol=TOL)
    k = kept.solve(Et, F, tol=TOL)
    # the true residual of this configuration's operator, not the Arnoldi estimate
    assert np.linalg.norm(b - kept.matvec(k.z)) <= 1.5 * TOL * np.linalg.norm(b)
    assert np.linalg.norm(b - fresh.matvec(a.z)) <= 1.5 * TOL * np.linalg.norm(b)
    # against a direct solve of the dense system (17N unknowns): the kept
    # preconditioner's answer is as close as the fresh one's (the error of a
    # solution to a residual of TOL is set by the operator, not by P)
    K = np.column_stack([kept.matvec(e) for e in np.eye(kept.size)])
    z = np.linalg.solve(K, b)
    err_kept = np.linalg.norm(k.z - z) / np.linalg.norm(z)
    err_fresh = np.linalg.norm(a.z - z) / np.linalg.norm(z)
    print(err_kept, err_fresh, k.iterations, a.iterations)
    assert err_kept <= 3 * max(err_fresh, TOL)
    assert k.iterations >= 1


def test_schedule_rebuilds_by_count_growth_and_size(moved):
    x0, box0, x1, box1, p = moved
    reuse = PreconditionerReuse(every=3)
    args = dict(orientations=p, B2=0.2, shear_rate=0.5, tol=TOL, reuse=reuse)
    for _ in range(3):
        solve(x0, box0, **args)
    assert reuse.builds == 1 and reuse.state.age == 3
    solve(x1, box1, **args)  # a fourth solve: rebuilt
    assert reuse.builds == 2 and reuse.state.age == 1
    assert np.array_equal(reuse.state.x, x1) and reuse.state.tilt == box1.tilt
    # after the first two solves, more than ref + 1 iterations: rebuilt
    reuse.every = 8
    keep = reuse.state.__dict__
    reuse.restore(reuse.state.__class__(**{**keep, "age": 2, "first": 4}))
    reuse.record(6)
    assert reuse.state.age == 3 and reuse.factors(len(x0)) is None
    reuse.restore(reuse.state.__class__(**{**reuse.state.__dict__, "last": 5}))
    assert reuse.factors(len(x0)) is not None
    assert reuse.factors(len(x0) + 1) is None  # another particle number
    with pytest.raises(ValueError, match="every"):
        PreconditionerReuse(every=0)


def test_rebuild_from_arrays_is_bitwise(moved):
    x0, box0, x1, box1, p = moved
    reuse = PreconditionerReuse()
    args = dict(orientations=p, B2=0.2, shear_rate=0.5, tol=TOL)
    solve(x0, box0, reuse=reuse, **args)
    saved = reuse.to_arrays()
    again = PreconditionerReuse()
    again.from_arrays(saved, lambda x, box: rebuild_preconditioner(x, box, tol=TOL))
    a, b = reuse.state.factors, again.state.factors
    assert np.array_equal(a.schur._val, b.schur._val)
    assert a.modes == b.modes and np.array_equal(a.Qinv, b.Qinv)
    assert again.state.age == reuse.state.age and again.state.first == reuse.state.first
    s1 = solve(x1, box1, reuse=reuse, **args)
    s2 = solve(x1, box1, reuse=again, **args)
    assert np.array_equal(s1.raw, s2.raw)
    empty = PreconditionerReuse()
    empty.from_arrays({}, None)  # a checkpoint written before the schedule existed
    assert empty.factors(len(x0)) is None


def test_extrapolated_warm_start():
    z0, z1 = np.array([1.0, 2.0]), np.array([2.0, 2.5])
    assert np.allclose(extrapolate(z1, z0, 0.5), [2.5, 2.75])
    assert extrapolate(z1, None, 1.0) is z1
    assert extrapolate(z1, np.zeros(3), 1.0) is z1


def test_three_state_trend_is_the_least_squares_line():
    rng = np.random.default_rng(2)
    a, b = rng.normal(size=5), rng.normal(size=5)
    line = lambda t: a + b * t  # noqa: E731
    # a line is reproduced at any later time, for uneven steps too
    for t1, t2, h in ((-1.0, -2.0, 1.0), (-0.02, -0.05, 0.01), (-0.3, -0.4, 0.7)):
        d = trend_step(line(0.0), line(t1), line(t2), t1, t2, h)
        assert np.allclose(line(0.0) + d, line(h), rtol=0, atol=1e-12)
    # even steps: the fit at the next time weights the states (4/3, 1/3, -2/3)
    z, z1, z2 = rng.normal(size=(3, 4))
    d = trend_step(z, z1, z2, -1.0, -2.0, 1.0)
    assert np.allclose(z + d, 4 / 3 * z + 1 / 3 * z1 - 2 / 3 * z2, rtol=0, atol=1e-14)
    # nothing to fit: a missing solution, other sizes, times out of order
    assert trend_step(z, None, z2, -1.0, -2.0, 1.0) is None
    assert trend_step(z, z1, np.zeros(3), -1.0, -2.0, 1.0) is None
    assert trend_step(z, z1, z2, -2.0, -1.0, 1.0) is None
    assert trend_step(z, z1, z2, -1.0, -2.0, 0.0) is None
    # the gain: the projection of the new solution's change on the step, in [0, 1]
    assert gain_along(z + 0.5 * d, z, d) == pytest.approx(0.5)
    assert gain_along(z - d, z, d) == 0.0 and gain_along(z + 3 * d, z, d) == 1.0
    assert gain_along(z, z, np.zeros(4)) == 1.0 and gain_along(None, z, d) == 1.0
