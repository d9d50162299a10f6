"""The run-file consistency checks detect the inconsistencies they are meant to."""

import math

import numpy as np

from fsd.analysis.checks import check_run
from fsd.analysis.rheology import squirmer_strain
from fsd.analysis.synthetic import brownian_shear_positions, trajectory_dataset
from fsd.tensors import from_pairs, to_pairs


def _consistent(rng, B2=0.2, gd=0.3):
    nf, N, L = 10, 30, 9.0
    p = rng.standard_normal((nf, N, 3))
    p /= np.linalg.norm(p, axis=-1, keepdims=True)
    sh = to_pairs(10 / 9 * squirmer_strain(p, B2) + 0.01 * rng.standard_normal((nf, N, 3, 3)))
    si = 0.01 * rng.standard_normal((nf, N, 6))
    V = L**3
    eta = 1 / (6 * math.pi)
    es = squirmer_strain(p, B2)

    phi_int = np.einsum("fpij,fpij->f", from_pairs(sh + si), es) / V
    xu = brownian_shear_positions(rng, N, nf, 0.5, 0.1, gd, (L, L, L))
    return trajectory_dataset(
        box_L=L,
        frame_time=np.arange(nf) * 0.5,
        unwrapped_position=xu,
        orientation=p,
        stresslet_hydro=sh,
        stresslet_inter=si,
        stress_hydro=sh.sum(axis=1) / V,
        stress_inter=si.sum(axis=1) / V,
        Phi_int=phi_int,
        Phi_ext=eta * gd**2 + (sh.sum(axis=1) + si.sum(axis=1))[:, 1] / V * gd,
        shear_rate=gd,
        B2=B2,
    )


def test_consistent_file_passes(rng):
    res = check_run(_consistent(rng))
    assert all(v < 1e-10 for v in res.values()), res


def test_each_inconsistency_is_detected(rng):
    ds = _consistent(rng)
    bad = ds.copy(deep=True)
    bad["stress_inter"][:] *= -1  # wrong sign of −n⟨xF⟩
    r = check_run(bad)
    assert r["stress_inter"] > 1e-6 and r["stress_hydro"] < 1e-10
    bad = ds.copy(deep=True)
    bad["Phi_int"][:] *= 2
    assert check_run(bad)["Phi_int"] > 1e-6
    bad = ds.copy(deep=True)
    bad["Phi_ext"][:] += 1e-3
    assert check_run(bad)["Phi_ext"] > 1e-4
