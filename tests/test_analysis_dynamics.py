"""MSDs with the affine advection removed, and the eq:msd fits, on synthetic Brownian walkers.

Reference: for dx = γ̇ y dt + √(2D) dW_x, dy = √(2D) dW_y (Taylor dispersion in
simple shear), ⟨Δy²⟩ = 2Dt, ⟨ΔxΔy⟩ = γ̇Dt² (after removing γ̇ y(t0) t), so
D_yy = D, D_xy = 0, C_yy = C_xy = 0; ⟨Δz²⟩ = 2Dt and, without shear, ⟨Δr²⟩ = 6Dt.
"""

import numpy as np
import pytest

from fsd.analysis import dynamics as dyn
from fsd.analysis.synthetic import brownian_shear_positions, trajectory_dataset

D, DT, NF, N = 0.1, 0.5, 600, 160
L = np.array([20.0, 20.0, 20.0])


def _dataset(rng, shear_rate):
    xu = brownian_shear_positions(rng, N, NF, DT, D, shear_rate, L, substeps=2)
    return xu, trajectory_dataset(
        box_L=L, frame_time=np.arange(NF) * DT, unwrapped_position=xu, shear_rate=shear_rate
    )


def test_msd_curves_match_direct_average(rng):
    gd = 0.5
    xu, ds = _dataset(rng, gd)
    c = dyn.msd_curves(ds, t0=0.0, groups=4)
    for lag in (1, 37, 250):
        dx = xu[lag:, :, 0] - xu[:-lag, :, 0] - xu[:-lag, :, 1] * gd * lag * DT
        dy = xu[lag:, :, 1] - xu[:-lag, :, 1]
        dz = xu[lag:, :, 2] - xu[:-lag, :, 2]
        assert c["xy"][lag] == pytest.approx(np.mean(dx * dy), rel=1e-9)
        assert c["yy"][lag] == pytest.approx(np.mean(dy * dy), rel=1e-9)
        assert c["xx"][lag] == pytest.approx(np.mean(dx * dx), rel=1e-7)  # cancellation
        assert c["zz"][lag] == pytest.approx(np.mean(dz * dz), rel=1e-9)
    assert c["lag"][1] == pytest.approx(DT)


def test_sheared_brownian_walk_recovers_D_and_taylor_term(rng):
    gd = 0.5
    _, ds = _dataset(rng, gd)
    assert dyn.unwrap_consistency(ds) < 1e-9
    c = dyn.msd_curves(ds, t0=0.0)
    res = dyn.fit_shear_diffusivities(c, gd, fit_range=(2.0, 30.0))
    # within 4 jackknife errors (8 groups) and within 10 % of the truth
    for key in ("D_yy", "D_zz"):
        assert abs(res[key].value - D) < 4 * res[key].stderr
        assert res[key].value == pytest.approx(D, rel=0.1)
    assert abs(res["D_xy"].value) < 4 * res["D_xy"].stderr
    assert res["D_xy"].stderr < 0.2 * D
    # second method: a free quadratic fit of ⟨ΔxΔy⟩ has leading coefficient γ̇ D
    sel = (c["lag"] >= 2.0) & (c["lag"] <= 30.0)
    a2 = np.polyfit(c["lag"][sel], c["xy"][sel], 2)[0]
    assert a2 == pytest.approx(gd * D, rel=0.15)


def test_without_removing_advection_the_fit_would_fail(rng):
    # negative control: the raw ⟨ΔxΔy⟩ carries γ̇⟨y(t0)Δy⟩ = 0 on average, but ⟨Δx²⟩ raw
    # grows with the spread of y; the non-affine x-curve must not
    gd = 0.5
    xu, ds = _dataset(rng, gd)
    c = dyn.msd_curves(ds, t0=0.0)
    lag = 40
    raw = np.mean((xu[lag:, :, 0] - xu[:-lag, :, 0]) ** 2)
    assert raw > 10 * c["xx"][lag]
    # the non-affine ⟨Δx²⟩ = 2Dt + (2/3)γ̇²Dt³ (Taylor dispersion), a second reference
    t = c["lag"][lag]
    assert c["xx"][lag] == pytest.approx(2 * D * t + 2 / 3 * gd**2 * D * t**3, rel=0.15)


def test_zero_shear_total_diffusivity(rng):
    _, ds = _dataset(rng, 0.0)
    res = dyn.diffusivities(ds, t0=0.0, fit_range=(2.0, 60.0))
    assert abs(res["D0"].value - D) < 4 * res["D0"].stderr
    assert res["D0"].value == pytest.approx(D, rel=0.08)
    assert abs(res["D_xy"].value) < 4 * res["D_xy"].stderr


def test_jackknife_errors_are_honest(rng):
    # over independent realisations the scatter of D_yy matches the mean reported error
    vals, errs = [], []
    for _ in range(8):
        xu = brownian_shear_positions(rng, 96, 300, DT, D, 0.3, L, substeps=1)
        ds = trajectory_dataset(
            box_L=L, frame_time=np.arange(300) * DT, unwrapped_position=xu, shear_rate=0.3
        )
        r = dyn.fit_shear_diffusivities(dyn.msd_curves(ds, t0=0.0), 0.3, fit_range=(2, 20))
        vals.append(r["D_yy"].value)
        errs.append(r["D_yy"].stderr)
    ratio = np.std(vals, ddof=1) / np.mean(errs)
    assert 0.4 < ratio < 2.2


def test_unequal_frames_are_rejected(rng):
    xu = brownian_shear_positions(rng, 10, 20, DT, D, 0.0, L)
    t = np.cumsum(rng.uniform(0.1, 1.0, 20))
    ds = trajectory_dataset(box_L=L, frame_time=t, unwrapped_position=xu)
    with pytest.raises(ValueError):
        dyn.msd_curves(ds, t0=0.0)


def test_unwrap_consistency_flags_wrong_advection(rng):
    # x advected with the wrapped y (jumps by L_y at crossings) is not a lab-frame trajectory
    gd = 1.0
    xu = brownian_shear_positions(rng, 50, 200, DT, 2.0, gd, L)
    ds_good = trajectory_dataset(
        box_L=L, frame_time=np.arange(200) * DT, unwrapped_position=xu, shear_rate=gd
    )
    assert dyn.unwrap_consistency(ds_good) < 1e-9
    bad = xu.copy()
    ny = np.floor(bad[:, :, 1] / L[1])
    # advection γ̇ y_w instead of γ̇ y: x misses γ̇ L_y ∫ n_y dt
    bad[:, :, 0] -= gd * L[1] * np.cumsum(ny, axis=0) * DT
    ds_bad = ds_good.copy()
    ds_bad["unwrapped_position"] = (ds_good["unwrapped_position"].dims, bad)
    assert dyn.unwrap_consistency(ds_bad) > 1.0
