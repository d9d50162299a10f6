"""Benchmark of the FSD solve (issues 5 and 9): a report, not a timed test.

For shakers (B2 = 0.2) in shear (gamma-dot = 1) at several N and phi it reports
the time per solve (operators built once, as in a time step), the time per
step (building the far field, the near field and the preconditioner, plus the
solve: ``step_s``; the fastest of ``--repeats`` cold-start builds and solves,
since a run repeats them and a shared machine adds only delays), the time of
a step of a run (``warm_step_s``: the particles moved by an Euler step of
Δt = 1e-3, then build and solve warm-started from the previous solution, as
``fsd.run`` does; its iterations ``warm_iterations``), the GMRES
iterations with the preconditioner, with its block part alone (no long-wave
modes: ``iterations_block``) and without any (``iterations_plain``; both for
N <= 2048), the number of long-wave columns (``modes``), the share of the far
field, the near field and the preconditioner in the solve, and the peak memory.

Each point runs in a fresh Python process (after a small warm-up solve that
loads the numba kernels), which reports its peak resident set size
(``resource.getrusage(RUSAGE_SELF).ru_maxrss``: it sees numba and FFTW memory,
which tracemalloc does not): ``peak_rss_mb``, with ``base_rss_mb`` the peak
before the measured point.  Once a point takes longer than ``--max-seconds``
(or its memory, extrapolated linearly in N, would exceed ``--max-mb``), the
larger N of that volume fraction are skipped.

The exponents of ``solve_s``, ``step_s`` and ``warm_step_s`` in N, fitted by least squares on
log-log axes from N = ``--fit-from`` (1024) to the largest N measured, are
printed and written to ``solve_fit.csv`` next to the output.

    python bench/bench_solve.py [--N 128 1024 8192] [--phi 0.1 0.4] [--threads 2]
        [--max-seconds 600] [--fit-from 1024]

Writes results/bench/solve.csv (rewritten after every point), solve_fit.csv and prints a table.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numba
import numpy as np

from fsd import Box
from fsd.dynamics.kinematics import imposed_flow, squirmer_kinematics
from fsd.model.saddle import SaddlePointSolver, SolverError
from fsd.operators.farfield import FarFieldMobility
from fsd.operators.nearfield import NearField
from fsd.runs.packing import random_packing
from fsd.tensors import pack


def one_point(N, phi, tol, threads, seed=1, plain=True, repeats=1):
    """Build the operators and solve (cold start) ``repeats`` times; the fastest step."""
    x, p, box = random_packing(N, phi, seed=seed)
    Einf = np.zeros((3, 3))
    Einf[0, 1] = Einf[1, 0] = 0.5
    _, _, Es = squirmer_kinematics(p, 0.0, 0.2, 0.0)
    Et = pack(Einf[None] + Es)
    F = np.zeros((N, 6))
    FarFieldMobility(x, box, tol=tol, threads=threads)  # compile / fill caches
    row = None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        far = FarFieldMobility(x, box, tol=tol, threads=threads)
        t1 = time.perf_counter()
        near = NearField(x, box, pairs=far.pairs)  # as fsd.solve: the far field's pairs
        t2 = time.perf_counter()
        solver = SaddlePointSolver(far, near)
        t3 = time.perf_counter()
        res = solver.solve(Et, F, tol=tol)
        t4 = time.perf_counter()
        if row is not None and t4 - t0 >= row["step_s"]:
            continue
        row = {
            "N": N,
            "phi": phi,
            "tol": tol,
            "threads": threads,
            "repeats": max(1, repeats),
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
            "modes": solver.modes,
            "iterations_block": "",
        }
    # a step of a run: Euler-move the particles by Δt = 1e-3 (the paper's step) with
    # the solved velocities, advance the tilt, then build and solve warm-started
    # from the previous solution (what fsd.run does at every step)
    dt = 1e-3
    Uinf, _, _ = imposed_flow(x, 1.0)
    box1 = Box(box.L, box.tilt + dt)
    x1 = box1.wrap(x + dt * (Uinf + res.V[:, :3]))
    best = math.inf
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        far1 = FarFieldMobility(x1, box1, tol=tol, threads=threads)
        solver1 = SaddlePointSolver(far1, NearField(x1, box1, pairs=far1.pairs))
        res1 = solver1.solve(Et, F, tol=tol, x0=res.z)
        best = min(best, time.perf_counter() - t0)
    row.update(warm_step_s=best, warm_iterations=res1.iterations)
    if plain:
        row["iterations_block"] = (
            SaddlePointSolver(far, near, long_wave=False).solve(Et, F, tol=tol).iterations
        )
        try:
            row["iterations_plain"] = (
                SaddlePointSolver(far, near, precondition=False).solve(Et, F, tol=tol).iterations
            )
        except SolverError as err:
            row["iterations_plain"] = f">{err.iterations}"
    return row


COLUMNS = [
    "N", "phi", "tol", "threads", "build_far_s", "build_near_s", "build_precond_s", "solve_s",
    "step_s", "iterations", "far_share", "near_share", "precond_share", "iterations_plain",
    "repeats", "modes", "iterations_block", "peak_rss_mb", "base_rss_mb", "point_s",
    "warm_step_s", "warm_iterations",
]  # fmt: skip


def _maxrss_mb() -> float:
    """Peak resident set size of this process (ru_maxrss: kB on Linux, bytes on macOS)."""
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return rss / 2**20 if sys.platform == "darwin" else rss / 1024


def child(args) -> None:
    """One point in this (fresh) process; prints the row as a JSON line."""
    numba.set_num_threads(args.threads)
    one_point(32, args.phi[0], args.tol, args.threads, plain=False)  # load the kernels
    base = _maxrss_mb()
    row = one_point(
        args.N[0], args.phi[0], args.tol, args.threads, plain=not args.no_plain,
        repeats=args.repeats,
    )  # fmt: skip
    row.update(peak_rss_mb=_maxrss_mb(), base_rss_mb=base)
    print("ROW " + json.dumps(row), flush=True)


def run_point(N, phi, args):
    """Run one point in a subprocess; (row or None, wall seconds, error text)."""
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", "--N", str(N)]
    cmd += ["--phi", repr(phi), "--tol", repr(args.tol), "--threads", str(args.threads)]
    cmd += ["--repeats", str(args.repeats)]
    if args.no_plain or N > 2048:
        cmd.append("--no-plain")
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    rows = [ln[4:] for ln in p.stdout.splitlines() if ln.startswith("ROW ")]
    if p.returncode != 0 or not rows:
        return None, wall, f"exit {p.returncode}: {(p.stderr or p.stdout).strip()[-600:]}"
    row = json.loads(rows[-1])
    row["point_s"] = wall
    return row, wall, ""


def fit_exponents(rows, n_min):
    """Exponents of solve_s and step_s against N, per phi (``figures.fit_exponent``)."""
    # imported here, not at the top: the per-N subprocesses must not load matplotlib
    # (it would count in their peak memory)
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from figures import fit_exponent

    out = []
    for phi in dict.fromkeys(r["phi"] for r in rows):
        sel = [r for r in rows if r["phi"] == phi]
        N = [r["N"] for r in sel]
        for q in ("solve_s", "step_s", "warm_step_s"):
            k, c, lo, hi = fit_exponent(N, [r[q] for r in sel], n_min)
            fit = {"phi": phi, "quantity": q, "N_min": "", "N_max": "", "points": 0}
            fit.update(exponent=k, prefactor=c)
            if math.isfinite(k):
                fit.update(N_min=int(lo), N_max=int(hi), points=sum(lo <= n <= hi for n in N))
            out.append(fit)
    return out


def _write(path, rows, fields):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


def _memory_mb() -> float:
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**20
    except (ValueError, OSError, AttributeError):
        return math.inf


def main() -> None:
    root = Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--N", type=int, nargs="+", default=[128, 256, 512, 1024, 2048, 4096, 8192, 16384]
    )
    ap.add_argument("--phi", type=float, nargs="+", default=[0.1, 0.2, 0.3, 0.4])
    ap.add_argument("--tol", type=float, default=1e-3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument(
        "--repeats", type=int, default=3,
        help="build and solve this many times per point and keep the fastest step",
    )  # fmt: skip
    ap.add_argument("--no-plain", action="store_true", help="skip the unpreconditioned solve")
    ap.add_argument(
        "--max-seconds", type=float, default=600.0,
        help="skip larger N (per phi) once one point took longer than this",
    )  # fmt: skip
    ap.add_argument(
        "--max-mb", type=float, default=0.9 * _memory_mb(),
        help="skip N whose peak memory, extrapolated linearly in N, would exceed this",
    )  # fmt: skip
    ap.add_argument("--fit-from", type=int, default=1024, help="smallest N of the exponent fit")
    ap.add_argument("--out", type=Path, default=root / "results" / "bench" / "solve.csv")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args)
        return
    rows = []
    stopped: dict[float, str] = {}
    last: dict[float, dict] = {}
    head = (
        f"{'N':>6} {'phi':>5} {'step s':>8} {'solve s':>8} {'it':>4} {'it_b':>5} {'it0':>5}"
        f" far near prec {'warm s':>7} {'it_w':>4}"
        f" {'peak MB':>8}"
    )
    print(head)
    for N in sorted(args.N):
        for phi in args.phi:
            if phi in stopped:
                print(f"{N:6d} {phi:5.2f} skipped: {stopped[phi]}", flush=True)
                continue
            prev = last.get(phi)
            if prev is not None and prev["peak_rss_mb"] * N / prev["N"] > args.max_mb:
                stopped[phi] = f"memory estimate > {args.max_mb:.0f} MB"
                print(f"{N:6d} {phi:5.2f} skipped: {stopped[phi]}", flush=True)
                continue
            r, wall, err = run_point(N, phi, args)
            if r is None:
                stopped[phi] = f"N = {N} failed"
                print(f"{N:6d} {phi:5.2f} FAILED ({wall:.0f} s) {err}", flush=True)
                continue
            rows.append(r)
            last[phi] = r
            print(
                f"{N:6d} {phi:5.2f} {r['step_s']:8.3f} {r['solve_s']:8.3f} {r['iterations']:4d} "
                f"{str(r['iterations_block']):>5} {str(r['iterations_plain']):>5} "
                f"{r['far_share']:.2f} {r['near_share']:.2f} {r['precond_share']:.2f} "
                f"{r['warm_step_s']:7.3f} {r['warm_iterations']:4d} {r['peak_rss_mb']:8.0f}",
                flush=True,
            )
            if wall > args.max_seconds:
                stopped[phi] = f"N = {N} took {wall:.0f} s > --max-seconds {args.max_seconds:g}"
            _write(args.out, rows, COLUMNS)
    if not rows:
        raise SystemExit("no point succeeded")
    _write(args.out, rows, COLUMNS)
    fits = fit_exponents(rows, args.fit_from)
    fit_out = args.out.with_name("solve_fit.csv")
    _write(fit_out, fits, list(fits[0]))
    print(f"# exponents t ~ N^k by least squares on log-log axes, N >= {args.fit_from}:")
    for f in fits:
        k = "n/a (fewer than 2 sizes)" if f["points"] < 2 else f"{f['exponent']:.3f}"
        print(f"#   phi = {f['phi']:g} {f['quantity']:>7}: N = {f['N_min']}..{f['N_max']} k = {k}")
    print(f"wrote {args.out} and {fit_out}")


if __name__ == "__main__":
    main()
