"""How often the steady-state drift test flags a stationary series, and how often it finds a drift.

``fsd.analysis.steady.window_drift`` splits a window into four pieces and
compares their means with the error that the linearly detrended whole
window gives a piece of their length.  This measures, on AR(1) series of L
correlation times with a linear drift of ``drift`` standard deviations over
the window, the fraction flagged: at drift 0 the false alarm rate (nominally
α = 1e-3), above it the power::

    python bench/steady_calibration.py              # 100 series per cell
    python bench/steady_calibration.py --series 400
"""

from __future__ import annotations

import argparse

import numpy as np

from fsd.analysis.steady import window_drift


def ar1(rng, n: int, tau: float) -> np.ndarray:
    """A unit-variance AR(1) series of n samples with correlation time tau (samples)."""
    a = np.exp(-1.0 / tau)
    noise = rng.normal(size=n) * np.sqrt(1.0 - a * a)
    x = np.empty(n)
    x[0] = rng.normal()
    for i in range(1, n):
        x[i] = a * x[i - 1] + noise[i]
    return x


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--series", type=int, default=100, help="series per cell")
    ap.add_argument("--samples", type=int, default=2000, help="samples per series")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    n = args.samples
    print(f"{args.series} AR(1) series of {n} samples per cell; fraction flagged")
    print("| L (correlation times) | drift (sd) | flagged by fsd window_drift |")
    print("| --- | --- | --- |")
    for length in (5, 10, 20, 50, 100):
        for drift in (0.0, 1.0, 2.0, 4.0):
            ramp = drift * np.linspace(-0.5, 0.5, n)
            flagged = sum(window_drift(ar1(rng, n, n / length) + ramp) for _ in range(args.series))
            print(f"| {length} | {drift:g} | {flagged / args.series:.2f} |")


if __name__ == "__main__":
    main()
