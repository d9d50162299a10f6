"""Benchmark of the PSE far-field mobility (a report, not a test).

For N = 128 … 8192 particles at volume fractions 0.1 and 0.4 (plus the target
series N = 1024 … 8192 at φ = 0.3, ε = 1e-3) and tolerances ε = 1e-2 … 1e-6, time one mobility
apply with its breakdown (spreading, FFT, wave-space multiply, interpolation,
real space), each also as a ratio to one forward + inverse real FFT of the same
grid measured in the same run, and, where N is small, the relative error
against the direct Ewald sum.  Positions are uniform random (overlaps are
allowed: the regularised RPY handles them).  Writes ``results/bench/farfield.csv``
(the error–cost pairs are the data of the speed–accuracy chart) and prints a
table.  Times are the minimum over repeats.

    python bench/bench_farfield.py [--nmax 8192] [--repeats 5] [--threads 1] [--phis 0.1,0.4]
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import time
from pathlib import Path

import numpy as np
import pyfftw

from fsd import Box
from fsd.operators.ewald_direct import DirectEwald
from fsd.operators.farfield import FarFieldMobility

PARTS = ("spread", "fft", "multiply", "interpolate", "real", "total")


def fft_floor(shape, threads, repeats):
    """Best time of one forward + inverse r2c/c2r FFT of a single grid."""
    a = pyfftw.empty_aligned(tuple(shape), dtype="float64")
    c = pyfftw.empty_aligned((shape[0], shape[1], shape[2] // 2 + 1), dtype="complex128")
    f = pyfftw.FFTW(a, c, axes=(0, 1, 2), threads=threads, flags=("FFTW_MEASURE",))
    b = pyfftw.FFTW(
        c, a, axes=(0, 1, 2), direction="FFTW_BACKWARD", threads=threads, flags=("FFTW_MEASURE",)
    )
    a[...] = np.random.default_rng(0).standard_normal(a.shape)
    best = math.inf
    for _ in range(max(3, repeats)):
        t = time.perf_counter()
        f.execute()
        b.execute()
        best = min(best, time.perf_counter() - t)
    return best


def one_case(n, phi, tol, *, threads, repeats, direct_nmax, rng):
    box = Box.cubic(n, phi)
    x = rng.uniform(0.0, box.L[0], (n, 3))
    t0 = time.perf_counter()
    op = FarFieldMobility(x, box, tol=tol, threads=threads)
    build = time.perf_counter() - t0
    y = rng.standard_normal(11 * n)
    out = op.matvec(y)  # warm-up
    best = {k: math.inf for k in PARTS}
    for _ in range(repeats):
        op.matvec(y)
        for k in PARTS:
            best[k] = min(best[k], op.timings[k])
    floor = fft_floor(op.params.grid, threads, repeats)
    err = float("nan")
    if n <= direct_nmax:
        ref = DirectEwald(x, box).matrix @ y
        err = float(np.linalg.norm(out - ref) / np.linalg.norm(ref))
    p = op.params
    row = {
        "N": n,
        "phi": phi,
        "tol": tol,
        "xi": p.xi,
        "r_cut": round(p.r_cut, 4),
        "grid": "x".join(map(str, p.grid)),
        "P": p.P,
        "pairs": len(op.pairs),
        "build_s": round(build, 4),
        "fft_floor_ms": floor * 1e3,
        "error": err,
    }
    for k in PARTS:
        row[f"{k}_ms"] = best[k] * 1e3
        row[f"{k}_per_fft"] = best[k] / floor
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nmax", type=int, default=8192)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--direct-nmax", type=int, default=128)
    ap.add_argument("--tols", type=str, default="1e-2,1e-3,1e-4,1e-5,1e-6")
    ap.add_argument("--phis", type=str, default="0.1,0.4")
    ap.add_argument("--out", type=str, default="results/bench/farfield.csv")
    args = ap.parse_args(argv)
    tols = [float(t) for t in args.tols.split(",")]
    rng = np.random.default_rng(2024)
    # the target series first: φ = 0.3, ε = 1e-3, N = 1024 … nmax (growth ≤ 10×)
    cases = []
    n = 1024
    while n <= args.nmax:
        cases.append((n, 0.3, 1e-3))
        n *= 2
    for phi in [float(p) for p in args.phis.split(",") if p]:
        n = 128
        while n <= args.nmax:
            for tol in tols:
                cases.append((n, phi, tol))
            n *= 2
    rows = []
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    hdr = (
        f"{'N':>5} {'phi':>4} {'tol':>6} {'xi':>6} {'grid':>11} {'P':>3} {'pairs':>8} "
        f"{'total':>8} {'spread':>7} {'fft':>7} {'mult':>6} {'interp':>7} {'real':>7} "
        f"{'fft1':>6} {'tot/fft1':>8} {'error':>9}"
    )
    print(f"# threads={args.threads} NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS')}")
    print(hdr)
    for n, phi, tol in cases:
        row = one_case(
            n, phi, tol, threads=args.threads, repeats=args.repeats,
            direct_nmax=args.direct_nmax, rng=rng,
        )  # fmt: skip
        rows.append(row)
        print(
            f"{n:5d} {phi:4.2f} {tol:6.0e} {row['xi']:6.3f} {row['grid']:>11} {row['P']:3d} "
            f"{row['pairs']:8d} {row['total_ms']:8.2f} {row['spread_ms']:7.2f} "
            f"{row['fft_ms']:7.2f} {row['multiply_ms']:6.2f} {row['interpolate_ms']:7.2f} "
            f"{row['real_ms']:7.2f} {row['fft_floor_ms']:6.2f} {row['total_per_fft']:8.1f} "
            f"{row['error']:9.2e}",
            flush=True,
        )
        with out.open("w", newline="") as fh:  # rewrite after every case (partial runs)
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    # error–cost pairs (the speed–accuracy chart): rows with a direct Ewald reference
    pareto = out.with_name(out.stem + "_pareto.csv")
    with pareto.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["N", "phi", "tol", "total_ms", "total_per_fft", "error"])
        for r in rows:
            if np.isfinite(r["error"]):
                w.writerow(
                    [r["N"], r["phi"], r["tol"], r["total_ms"], r["total_per_fft"], r["error"]]
                )
    print(f"# wrote {out} and {pareto}")


if __name__ == "__main__":
    main()
