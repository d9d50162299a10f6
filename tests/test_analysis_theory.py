"""Krieger–Dougherty fits, Einstein, Takatori–Brady and Péclet numbers."""

import math

import numpy as np
import pytest

from fsd.analysis import theory as th
from fsd.analysis.estimate import Estimate


def test_einstein_slope_and_kd_dilute_limit():
    # d η_r / dφ at φ = 0 is 2.5 for Einstein and α for KD (eq:kd: −αφ_m · (−1/φ_m))
    h = 1e-6
    assert (th.einstein(h) - th.einstein(0.0)) / h == pytest.approx(2.5)
    for alpha in (2.5, 3.3, 4.5):
        slope = (th.krieger_dougherty(h, 0.66, alpha) - 1.0) / h
        assert slope == pytest.approx(alpha, rel=1e-4)


def test_kd_known_value_and_divergence():
    # (1 − 0.33/0.66)^(−2.5·0.66) = 2^1.65
    assert th.krieger_dougherty(0.33, 0.66, 2.5) == pytest.approx(2**1.65)
    assert np.isnan(th.krieger_dougherty(0.7, 0.66, 2.5))


def test_kd_fit_recovers_phi_m_then_alpha(rng):
    phi = np.array([0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45])
    # passive: φ_m = 0.66, α = 2.5, 2 % noise
    eta = th.krieger_dougherty(phi, 0.66, 2.5)
    sig = 0.02 * eta
    pm, chi2 = th.fit_phi_m(phi, eta + sig * rng.standard_normal(phi.size), sig)
    assert abs(pm.value - 0.66) < 4 * pm.stderr
    assert pm.stderr < 0.02
    assert chi2 < 30  # 8 degrees of freedom
    # active at fixed φ_m: α = 3.3
    eta_a = th.krieger_dougherty(phi[:4], 0.66, 3.3)
    sa = 0.02 * eta_a
    al, _ = th.fit_alpha(phi[:4], eta_a + sa * rng.standard_normal(4), sa, phi_m=0.66)
    assert abs(al.value - 3.3) < 4 * al.stderr
    assert al.stderr < 0.3


def test_kd_fit_errors_are_honest(rng):
    phi = np.array([0.1, 0.2, 0.3, 0.4])
    eta = th.krieger_dougherty(phi, 0.66, 2.5)
    sig = 0.03 * eta
    est = [th.fit_phi_m(phi, eta + sig * rng.standard_normal(4), sig)[0] for _ in range(200)]
    vals = np.array([e.value for e in est])
    errs = np.array([e.stderr for e in est])
    assert np.std(vals) / np.mean(errs) == pytest.approx(1.0, rel=0.2)


def test_rafai_curves_use_published_parameters():
    c = th.rafai_curves(np.array([0.0, 0.1]))
    assert c["dead"][0] == 1.0 and c["live"][0] == 1.0
    assert c["dead"][1] == pytest.approx((1 - 0.1 / 0.62) ** (-2.5 * 0.62))
    assert c["live"][1] == pytest.approx((1 - 0.1 / 0.62) ** (-4.5 * 0.62))
    assert c["live_lo"][1] < c["live"][1] < c["live_hi"][1]
    assert c["live_hi"][1] == pytest.approx((1 - 0.1 / 0.62) ** (-4.7 * 0.62))


def test_takatori_limits():
    phi, ell = 0.1, 1.5
    eta_inf = th.krieger_dougherty(phi, 0.66, 2.5)
    # Pe′ → ∞: the swim correction vanishes (∝ Pe′^-2)
    assert th.takatori_brady(1e8, phi, ell) == pytest.approx(eta_inf, abs=1e-12)
    # Pe′ = 4: numerator 1 − (Pe′/4)² = 0
    assert th.takatori_brady(4.0, phi, ell) == pytest.approx(eta_inf)
    # Pe′ → 0: η_r,∞ − 0.75 φ ℓ²
    assert th.takatori_brady(0.0, phi, ell) == pytest.approx(eta_inf - 0.75 * phi * ell**2)
    # shear thickening below Pe′ = 4 (the paper's remark on fig:visc-phi10 b)
    assert th.takatori_brady(2.0, phi, ell) < th.takatori_brady(3.9, phi, ell) < eta_inf
    # explicit Einstein background as in the original Takatori & Brady form
    assert th.takatori_brady(1e8, phi, ell, eta_inf=1 + 2.5 * phi) == pytest.approx(1.25)


def test_peclet_numbers_for_abps():
    # table tab:ABPs: B1 = 0.1 → U_s = 1/15, τ_r = 45 → ℓ_p = 3
    B1, tau_r, gd = 0.1, 45.0, 0.02
    us = 2 * B1 / 3
    d0 = th.abp_swim_diffusivity(B1, tau_r)
    assert d0 == pytest.approx(us**2 * tau_r / 3)
    pe = th.peclet(gd, d0)
    ell = us * tau_r
    assert ell == pytest.approx(3.0)
    # Pe′ = 2γ̇τ_r = (2/3) ℓ_p² Pe (paper, after eq:Takatori)
    assert th.peclet_prime(gd, tau_r) == pytest.approx(2 / 3 * ell**2 * pe)
    e = th.peclet(gd, Estimate(0.5, 0.05))
    assert e.value == pytest.approx(0.04) and e.stderr == pytest.approx(0.004)


def test_swim_stress_viscosity():
    # η_r,∞ − nζD_xy/(ηγ̇) with n = φ/(4π/3), ζ = 1, η = 1/(6π)
    phi, dxy, gd = 0.1, -0.002, 0.5
    n = phi / (4 * math.pi / 3)
    expect = 1.3 - n * dxy * 6 * math.pi / gd
    assert th.swim_stress_viscosity(phi, dxy, gd, eta_inf=1.3) == pytest.approx(expect)
    assert expect > 1.3
