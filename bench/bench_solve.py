"""Benchmark of the FSD solve (issue 5): a report, not a timed test.

For shakers (B2 = 0.2) in shear (gamma-dot = 1) at several N and phi it reports
the time per solve (operators built once, as in a time step), the GMRES
iterations with and without the preconditioner, and the share of the far
field, the near field and the preconditioner in the solve.

    python bench/bench_solve.py [--N 128 1024 8192] [--phi 0.1 0.4] [--threads 2]

Writes results/bench/solve.csv and prints a table.
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import numba
import numpy as np

from fsd.dynamics.kinematics import squirmer_kinematics
from fsd.model.saddle import SaddlePointSolver, SolverError
from fsd.operators.farfield import FarFieldMobility
from fsd.operators.nearfield import NearField
from fsd.runs.packing import random_packing
from fsd.tensors import pack


def one_point(N, phi, tol, threads, seed=1, plain=True):
    x, p, box = random_packing(N, phi, seed=seed)
    Einf = np.zeros((3, 3))
    Einf[0, 1] = Einf[1, 0] = 0.5
    _, _, Es = squirmer_kinematics(p, 0.0, 0.2, 0.0)
    Et = pack(Einf[None] + Es)
    F = np.zeros((N, 6))
    FarFieldMobility(x, box, tol=tol, threads=threads)  # compile / fill caches
    t0 = time.perf_counter()
    far = FarFieldMobility(x, box, tol=tol, threads=threads)
    t1 = time.perf_counter()
    near = NearField(x, box)
    t2 = time.perf_counter()
    solver = SaddlePointSolver(far, near)
    t3 = time.perf_counter()
    res = solver.solve(Et, F, tol=tol)
    t4 = time.perf_counter()
    row = {
        "N": N,
        "phi": phi,
        "tol": tol,
        "threads": threads,
        "build_far_s": t1 - t0,
        "build_near_s": t2 - t1,
        "build_precond_s": t3 - t2,
        "solve_s": t4 - t3,
        "step_s": t4 - t0,
        "iterations": res.iterations,
        "far_share": solver.timings["far"] / (t4 - t3),
        "near_share": solver.timings["near"] / (t4 - t3),
        "precond_share": solver.timings["precond"] / (t4 - t3),
        "iterations_plain": "",
    }
    if plain:
        try:
            row["iterations_plain"] = (
                SaddlePointSolver(far, near, precondition=False).solve(Et, F, tol=tol).iterations
            )
        except SolverError as err:
            row["iterations_plain"] = f">{err.iterations}"
    return row


def main() -> None:
    root = Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, nargs="+", default=[128, 256, 512, 1024, 2048, 4096, 8192])
    ap.add_argument("--phi", type=float, nargs="+", default=[0.1, 0.2, 0.3, 0.4])
    ap.add_argument("--tol", type=float, default=1e-3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--no-plain", action="store_true", help="skip the unpreconditioned solve")
    ap.add_argument("--out", type=Path, default=root / "results" / "bench" / "solve.csv")
    args = ap.parse_args()
    numba.set_num_threads(args.threads)
    rows = []
    head = f"{'N':>6} {'phi':>5} {'step s':>8} {'solve s':>8} {'it':>4} {'it0':>5} far near prec"
    print(head)
    for N in args.N:
        for phi in args.phi:
            r = one_point(N, phi, args.tol, args.threads, plain=not args.no_plain and N <= 2048)
            rows.append(r)
            print(
                f"{N:6d} {phi:5.2f} {r['step_s']:8.3f} {r['solve_s']:8.3f} {r['iterations']:4d} "
                f"{str(r['iterations_plain']):>5} {r['far_share']:.2f} {r['near_share']:.2f} "
                f"{r['precond_share']:.2f}",
                flush=True,
            )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
