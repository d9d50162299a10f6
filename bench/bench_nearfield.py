"""Benchmark: assembly and apply time of the sparse lubrication operator (a report, not a test).

Usage: python bench/bench_nearfield.py [--repeat R] [--threads T] [--out results/bench/nearfield.csv]

It also writes ``nearfield_scalars.csv`` next to it: the leave-one-out
interpolation error of every resistance function (exact and lubrication-only)
and the measured jump of each lubrication function at the cutoff r_lub = 4.

Positions: ``fsd.runs.packing.random_packing`` at phi = 0.45 (cubic box).
Assembly = ``NearField(positions, box)`` (pair list, the pair blocks and the
diagonal blocks: the pair form), and ``update`` = the same rebuild reusing its
storage (the per-step path); the pair-list part is also timed alone.  Apply =
(V, E) ↦ (F, S) with scipy BSR products (of the matrices scattered from the
pair form, made once) and with the numba pair-form products; and
the product the saddle-point solve makes at every GMRES iteration, R_FU V,
with scipy (``apply_FU_scipy_s``) and with ``NearField.apply_FU``
(``apply_FU_s``: threaded from N = 1024 when numba has ``--threads`` > 1).  The
first call of each kind compiles (or loads) numba kernels and is not counted;
the median of ``--repeat`` runs is reported.
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import numba
import numpy as np

from fsd.operators import resistance as res
from fsd.operators.nearfield import NearField
from fsd.runs.packing import random_packing

POINTS = [(1024, 0.45), (8192, 0.45), (1024, 0.4), (4096, 0.4), (16384, 0.4)]


def _median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return float(np.median(times))


def main() -> None:
    root = Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs per measurement (median)")
    ap.add_argument("--threads", type=int, default=numba.get_num_threads(), help="numba threads")
    ap.add_argument("--out", type=Path, default=root / "results" / "bench" / "nearfield.csv")
    args = ap.parse_args()
    numba.set_num_threads(args.threads)

    rows = []
    for N, phi in POINTS:
        t = time.perf_counter()
        x, _, box = random_packing(N, phi, seed=1)
        t_pack = time.perf_counter() - t
        NearField(x[:64], box)  # warm-up: compile or load the kernels
        assemble = _median_time(lambda x=x, box=box: NearField(x, box), args.repeat)
        pairs = _median_time(lambda x=x, box=box: box.pairs(x, 4.0), args.repeat)
        nf = NearField(x, box)
        update = _median_time(lambda nf=nf, x=x: nf.update(x), args.repeat)
        rng = np.random.default_rng(0)
        V, E = rng.normal(size=6 * N), rng.normal(size=5 * N)
        nf.apply_matrix_free(V, E)
        bsr = _median_time(lambda nf=nf, V=V, E=E: nf.apply(V, E), 5 * args.repeat)
        free = _median_time(lambda nf=nf, V=V, E=E: nf.apply_matrix_free(V, E), 5 * args.repeat)
        nf.apply_FU(V)
        fu_scipy = _median_time(lambda nf=nf, V=V: nf.R_FU @ V, 10 * args.repeat)
        fu = _median_time(lambda nf=nf, V=V: nf.apply_FU(V), 10 * args.repeat)
        close = _median_time(lambda nf=nf: nf.close_R_FU(), args.repeat)
        nnz = sum(m.nnz for m in (nf.R_FU, nf.R_FE, nf.R_SU, nf.R_SE))
        rows.append(
            {
                "N": N,
                "phi": phi,
                "r_lub": nf.r_lub,
                "h_min": nf.h_min,
                "pair_images": len(nf.pairs),
                "pairs_per_particle": round(2 * len(nf.pairs) / N, 2),
                "nnz": nnz,
                "memory_MB": round(8 * nnz / 1e6, 1),
                "packing_s": round(t_pack, 3),
                "pairlist_s": round(pairs, 4),
                "assembly_s": round(assemble, 4),
                "update_s": round(update, 4),
                "close_R_FU_s": round(close, 4),
                "apply_bsr_s": round(bsr, 5),
                "apply_matrix_free_s": round(free, 5),
                "apply_FU_scipy_s": round(fu_scipy, 6),
                "apply_FU_s": round(fu, 6),
                "numba_threads": numba.get_num_threads(),
            }
        )
        print(rows[-1], flush=True)

    args.out.parent.mkdir(parents=True, exist_ok=True)
    with args.out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    keys = list(rows[0])
    width = max(len(k) for k in keys)
    print(f"\nnear-field lubrication operator -> {args.out}")
    for k in keys:
        print(f"{k:<{width}}  " + "  ".join(f"{str(r[k]):>12}" for r in rows))
    scalar_report(args.out.with_name(args.out.stem + "_scalars.csv"))


def scalar_report(out: Path) -> None:
    """Leave-one-out errors and the cutoff jump, one row per function."""
    loo_e = res.leave_one_out_errors("exact")
    loo_l = res.leave_one_out_errors("lubrication")
    jump = res.cutoff_jump(res.R_LUB, res.H_MIN)
    rows = []
    for k in res.KEYS:
        rows.append(
            {
                "function": k,
                "loo_exact_max_abs": f"{loo_e[k]['max_abs']:.2e}",
                "loo_exact_max_rel": f"{loo_e[k]['max_rel']:.2e}",
                "loo_exact_s_at_max_rel": loo_e[k]["s_at_max_rel"],
                "loo_exact_abs_s_ge_2.2": f"{loo_e[k]['max_abs_smooth']:.2e}",
                "loo_lub_max_abs": f"{loo_l[k]['max_abs']:.2e}",
                "loo_lub_max_rel": f"{loo_l[k]['max_rel']:.2e}",
                "loo_lub_s_at_max_rel": loo_l[k]["s_at_max_rel"],
                "loo_lub_abs_s_ge_2.2": f"{loo_l[k]['max_abs_smooth']:.2e}",
                "jump_at_r_lub": f"{jump[k]:.3e}",
            }
        )
    with out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"\nresistance functions: leave-one-out error and jump at r_lub = {res.R_LUB} -> {out}")
    keys = list(rows[0])
    print("  ".join(f"{k:>12}" for k in keys))
    for r in rows:
        print("  ".join(f"{str(r[k]):>12}" for k in keys))


if __name__ == "__main__":
    main()
