"""Steady-state detection and standard errors on synthetic series with known answers."""

import numpy as np
import pytest
from scipy.signal import lfilter

from fsd.analysis.steady import (
    block_average,
    integrated_autocorrelation_time,
    mser_truncation,
    steady_start,
)


def _ar1(rng, rho, n, reps=1):
    """Stationary AR(1) x_t = ρ x_{t−1} + ε_t, unit innovations (burn-in discarded)."""
    burn = int(20 / (1 - rho))
    e = rng.standard_normal((reps, n + burn))
    return lfilter([1.0], [1.0, -rho], e, axis=1)[:, burn:]


def _var_mean_ar1(rho, n):
    """Exact variance of the mean of n samples of a stationary AR(1) with unit innovations.

    var(x̄) = σ_x²/n [(1+ρ)/(1−ρ) − 2ρ(1−ρⁿ)/(n(1−ρ)²)], σ_x² = 1/(1−ρ²)
    (sum of the autocovariances σ_x² ρ^|i−j| over the n² index pairs).
    """
    s2 = 1.0 / (1.0 - rho**2)
    return s2 / n * ((1 + rho) / (1 - rho) - 2 * rho * (1 - rho**n) / (n * (1 - rho) ** 2))


@pytest.mark.parametrize("rho", [0.0, 0.8, 0.95])
def test_block_average_recovers_ar1_variance_of_mean(rng, rho):
    n, reps = 16384, 120
    x = _ar1(rng, rho, n, reps)
    exact = _var_mean_ar1(rho, n)
    est = np.array([block_average(row).stderr ** 2 for row in x])
    # the average estimated variance of the mean matches the exact one
    assert abs(est.mean() / exact - 1) < 0.15
    # and the estimate is honest for the realised scatter of the means
    assert abs(np.var(x.mean(axis=1)) / exact - 1) < 0.35
    # effective number of samples: n / (2 τ_int) with τ_int = (1+ρ)/(2(1−ρ))
    neff = np.mean([block_average(row).n_eff for row in x[:20]])
    assert neff == pytest.approx(n * (1 - rho) / (1 + rho), rel=0.2)


def test_autocorrelation_time_matches_ar1_and_blocking(rng):
    rho = 0.9
    x = _ar1(rng, rho, 20000, 40)
    tau = np.array([integrated_autocorrelation_time(r) for r in x])
    assert tau.mean() == pytest.approx((1 + rho) / (2 * (1 - rho)), rel=0.05)
    # second method: 2 τ var / n agrees with the blocking error on average
    se_tau = np.array([2 * t * r.var() / r.size for t, r in zip(tau, x)])
    se_blk = np.array([block_average(r).stderr ** 2 for r in x])
    assert se_blk.mean() / se_tau.mean() == pytest.approx(1.0, rel=0.15)


def test_block_average_constant_and_white():
    b = block_average(np.full(1000, 3.0))
    assert b.mean == 3.0 and b.stderr == 0.0
    w = np.random.default_rng(7).standard_normal(4096)
    bw = block_average(w)
    assert bw.stderr == pytest.approx(1 / np.sqrt(4096), rel=0.1)


def test_mser_finds_step_transient(rng):
    # offset of 3σ for the first 1000 samples, then stationary white noise
    x = rng.standard_normal(6000)
    x[:1000] += 3.0
    d, settled = mser_truncation(x)
    assert settled
    assert 990 <= d <= 1100


def test_mser_exponential_transient_removes_bias(rng):
    n, tau = 8000, 300.0
    t = np.arange(n)
    x = 4.0 * np.exp(-t / tau) + _ar1(rng, 0.5, n)[0]
    d, settled = mser_truncation(x)
    assert settled
    assert d > tau  # the cut is past the first e-fold of the transient
    # the bias the transient leaves in the kept mean (exact) is below two standard errors
    bias_kept = np.mean(4.0 * np.exp(-t[d:] / tau))
    kept = block_average(x[d:])
    assert bias_kept < 2 * kept.stderr
    # while the untruncated mean is biased by many standard errors
    bias_raw = np.mean(4.0 * np.exp(-t / tau))
    assert bias_raw > 5 * block_average(x).stderr


def test_mser_reports_unsettled_drift(rng):
    x = np.linspace(0, 10, 5000) + 0.1 * rng.standard_normal(5000)
    d, settled = mser_truncation(x)
    assert not settled


def test_steady_start_takes_latest_series(rng):
    t = np.arange(4000) * 0.01
    a = rng.standard_normal(4000)
    b = rng.standard_normal(4000)
    a[:500] += 5
    b[:1500] += 5
    s = steady_start(t, a, b)
    assert 1490 <= s.start <= 1600
    assert s.t0 == pytest.approx(t[s.start])
    assert s.settled


def test_window_shorter_than_a_few_correlation_times_is_not_settled(rng):
    """A fast stationary series is settled, with tau_int the AR(1) value
    (1 + rho)/(2(1 - rho)) times the sample spacing; a slow oscillation (period
    twice the run, which MSER alone cannot tell from a steady state) is not."""
    dt = 0.025
    t = np.arange(8000) * dt
    s = steady_start(t, _ar1(rng, 0.8, t.size)[0])
    assert s.settled and s.transient_over
    assert s.tau_int == pytest.approx(0.5 * 1.8 / 0.2 * dt, rel=0.3)
    assert s.window == pytest.approx(t[-1] - s.t0)
    slow = np.sin(2 * np.pi * t / (2 * t[-1]) + 1.0) + 0.1 * rng.standard_normal(t.size)
    s = steady_start(t, slow)
    assert not s.settled
    # a slow AR(1) (tau_int ~ 100 samples) over 1000 correlation times is settled
    t_long = np.arange(100_000) * dt
    s = steady_start(t_long, _ar1(rng, 0.99, t_long.size)[0])
    assert s.settled, (s.window, s.tau_int)
    assert s.tau_int == pytest.approx(0.5 * 1.99 / 0.01 * dt, rel=0.3)


def test_window_drift_is_near_its_level_on_short_stationary_windows(rng):
    """Stationary AR(1) windows of 10 and 20 correlation times are rarely flagged
    (measured 7 % and 2 %; steady rule 1, which took each piece's
    own τ_int and variance, flagged 52 % and 30 %), while linear drifts that a
    test near its level can see are found: 10 sd over 10 correlation times
    (each piece's mean then carries ≈ 0.9 sd) and 4 sd over 50."""
    from fsd.analysis.steady import window_drift

    def unit_ar1(length, reps):
        rho = np.exp(-length / 2000.0)  # 2000 samples of `length` correlation times
        return _ar1(rng, rho, 2000, reps=reps) * np.sqrt(1 - rho**2)

    ramp = np.linspace(-0.5, 0.5, 2000)
    short, medium, long_ = unit_ar1(10, 100), unit_ar1(20, 100), unit_ar1(50, 50)
    assert np.mean([window_drift(x) for x in short]) < 0.2
    assert np.mean([window_drift(x) for x in medium]) < 0.1
    assert np.mean([window_drift(x + 10.0 * ramp) for x in short]) > 0.9
    assert np.mean([window_drift(x + 4.0 * ramp) for x in long_]) > 0.9
    # exact cases: a constant window has no drift, a straight ramp has one
    assert not window_drift(np.full(400, 2.0))
    assert window_drift(np.linspace(0.0, 1.0, 400))
