"""Benchmark: wall time of fsd.runs.packing.random_packing (a report, not a timed test).

Usage: python bench/bench_packing.py [--repeat R] [--out results/bench/packing.csv]

The first call compiles (or loads) the numba kernels; it is timed separately as
``warmup_s`` and not counted.  Target (issue 2): N = 8192 at phi = 0.45 in under
a minute on 2 cores.
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import numba
import numpy as np

from fsd.runs.packing import min_gap, random_packing

POINTS = [  # (N, phi, min_gap)
    (8192, 0.45, 0.0),
    (1024, 0.1, 0.0),
    (1024, 0.3, 0.0),
    (1024, 0.5, 0.0),
    (8192, 0.5, 0.0),
    (8192, 0.55, 0.0),
    (8192, 0.4, 0.1),
]


def main() -> None:
    root = Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="seeds per point (median reported)")
    ap.add_argument("--out", type=Path, default=root / "results" / "bench" / "packing.csv")
    args = ap.parse_args()

    t = time.perf_counter()
    random_packing(64, 0.3, seed=0)
    warmup = time.perf_counter() - t

    rows = []
    for N, phi, gap in POINTS:
        times, gaps = [], []
        for seed in range(1, args.repeat + 1):
            t = time.perf_counter()
            x, _, box = random_packing(N, phi, seed=seed, min_gap=gap)
            times.append(time.perf_counter() - t)
            gaps.append(min_gap(x, box))
        rows.append(
            dict(
                N=N,
                phi=phi,
                min_gap_requested=gap,
                min_gap_reached=min(gaps),
                time_median_s=float(np.median(times)),
                time_max_s=max(times),
                repeats=args.repeat,
                numba_threads=numba.get_num_threads(),
                warmup_s=warmup,
            )
        )

    args.out.parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    print(f"random_packing, numba threads = {numba.get_num_threads()}, warm-up {warmup:.2f} s")
    print(f"{'N':>6} {'phi':>5} {'gap':>5} {'min gap':>9} {'median s':>9} {'max s':>7}")
    for r in rows:
        print(
            f"{r['N']:>6} {r['phi']:>5.2f} {r['min_gap_requested']:>5.2f} "
            f"{r['min_gap_reached']:>9.4f} {r['time_median_s']:>9.3f} {r['time_max_s']:>7.3f}"
        )
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
