"""FFT planner flags of the far field: FFTW_MEASURE against FFTW_ESTIMATE (issue 32).

``fsd.operators.farfield`` plans its FFTs with ``FFTW_ESTIMATE``, so that the
plan, and with it every bit of a run, is a function of the grid shape alone.
``FFTW_MEASURE`` times candidate algorithms when it plans and may pick another
one in another process, which broke bitwise resumes across processes.  This
script measures, in one process and alternating the two flags (so that a
changing machine load falls on both alike):

- the time of one far-field apply (``FarFieldMobility.matvec``, N particles at
  φ, shakers' packing) with plans made under each flag, the median and the
  minimum of ``--repeats`` alternations of ``--applies`` applies each (CPU time);
- the time to make the two plans of the grid (forward, backward);
- how many distinct results ``--replans`` fresh plans of each flag give for
  one input (FFTW's wisdom forgotten before each): 1 means deterministic.

Writes ``<out>.csv`` (one row per flag) and prints it::

    python bench/fft_planner.py --N 128 --phi 0.4
"""

from __future__ import annotations

import argparse
import csv
import statistics
import time
from pathlib import Path

FLAGS = ("FFTW_MEASURE", "FFTW_ESTIMATE")


def measure(N: int, phi: float, repeats: int, applies: int, replans: int, seed: int = 1):
    import numpy as np
    import pyfftw

    import fsd.operators.farfield as ff
    from fsd.runs.packing import random_packing

    x, _, box = random_packing(N, phi, seed=seed)
    y = np.random.default_rng(0).standard_normal(11 * N)
    kept = ff.FFTW_FLAGS
    apply_s = {f: [] for f in FLAGS}
    plan_s = {f: [] for f in FLAGS}
    results = {f: set() for f in FLAGS}
    grid = None
    try:
        for k in range(max(repeats, replans)):
            for flag in FLAGS:
                ff._PLANS.clear()
                pyfftw.forget_wisdom()
                ff.FFTW_FLAGS = (flag, "FFTW_DESTROY_INPUT")
                t0 = time.process_time()
                far = ff.FarFieldMobility(x, box, tol=1e-3)
                plan_s[flag].append(time.process_time() - t0)
                grid = next(iter(ff._PLANS))[0]
                if k < replans:
                    results[flag].add(far.matvec(y).tobytes())
                if k < repeats:
                    far.matvec(y)
                    t0 = time.process_time()
                    for _ in range(applies):
                        far.matvec(y)
                    apply_s[flag].append((time.process_time() - t0) / applies)
    finally:
        ff.FFTW_FLAGS = kept
        ff._PLANS.clear()
    rows = []
    for flag in FLAGS:
        rows.append(
            {
                "flag": flag,
                "N": N,
                "phi": phi,
                "grid": "x".join(map(str, grid)),
                "repeats": repeats,
                "apply_ms_median": 1e3 * statistics.median(apply_s[flag]),
                "apply_ms_min": 1e3 * min(apply_s[flag]),
                # the set-up of FarFieldMobility with the two plans made anew
                "setup_ms_median": 1e3 * statistics.median(plan_s[flag]),
                "replans": replans,
                "distinct_results": len(results[flag]),
            }
        )
    base = rows[0]["apply_ms_median"]
    for r in rows:
        r["apply_ratio"] = r["apply_ms_median"] / base
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--N", type=int, default=128)
    ap.add_argument("--phi", type=float, default=0.4)
    ap.add_argument("--repeats", type=int, default=8, help="alternations of the two flags")
    ap.add_argument("--applies", type=int, default=300, help="applies timed per alternation")
    ap.add_argument("--replans", type=int, default=12, help="fresh plans per flag (bits)")
    ap.add_argument("--out", default="results/bench/fft_planner", help="output stem")
    args = ap.parse_args(argv)
    rows = measure(args.N, args.phi, args.repeats, args.applies, args.replans)
    out = Path(args.out).with_suffix(".csv")
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(
            f"{r['flag']:<14} N = {r['N']} (grid {r['grid']}): apply {r['apply_ms_median']:.3f} ms "
            f"(min {r['apply_ms_min']:.3f}; x{r['apply_ratio']:.3f}), set-up "
            f"{r['setup_ms_median']:.1f} ms, {r['distinct_results']} distinct result(s) in "
            f"{r['replans']} plans"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
