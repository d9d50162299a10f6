"""Speed–accuracy data of one hydrodynamic solve (issue 9): a report, not a timed test.

Shakers (B2 = 0.2, random orientations from ``fsd.runs.packing.random_packing``)
in shear (γ̇ = 1) at N particles and each volume fraction.  For every model
level (``none``, ``farfield``, ``fsd``), Ewald tolerance ε and GMRES tolerance
it reports the time per solve (operators built once, their build times in
separate columns, as in ``bench/bench_solve.py``) and the errors of

- U, Ω (velocities relative to the imposed flow) and the stresslets S:
  relative 2-norms over all particles, ‖X − X_ref‖ / ‖X_ref‖ (S as 3×3 tensors);
- η_r = 1 + n⟨S_xy⟩/(η γ̇), η = 1/(6π) (as in ``bench/validation_tables.py``):
  the absolute difference |η_r − η_r,ref|.

The column ``reference`` names the reference of each row:

- ``fsd``: the fsd solve at ε = 1e-7, GMRES 1e-10 (the rows of every level:
  for ``none`` and ``farfield`` this is the model error);
- ``farfield``: the farfield solve at the same tight settings (numerical error
  of the farfield rows alone);
- ``dense``: the independent check of the references, at a small N
  (``--check-N``): the tight PSE solve (fsd, and farfield) against the dense
  direct-Ewald solve of ``fsd.model.dense`` (rows with ``level`` fsd/farfield,
  ε = 1e-7, GMRES 1e-10).

``default_setting`` marks the setting of config/config.yaml and
config/paper.yaml (model fsd, tolerance 1e-3 for both Ewald and GMRES).

    python bench/bench_accuracy.py [--N 1024] [--phis 0.1,0.4] [--tols 1e-2,1e-3,1e-4,1e-5]
        [--gmres-tols 1e-2,1e-3,1e-4,1e-6] [--levels none,farfield,fsd] [--threads 2]
        [--check-N 64] [--out results/bench/accuracy.csv]

Writes ``results/bench/accuracy.csv`` (rewritten after every row) and prints a table.
"""

from __future__ import annotations

import argparse
import csv
import math
import time
from pathlib import Path

import numba
import numpy as np

from fsd.dynamics.kinematics import imposed_flow, squirmer_kinematics
from fsd.model.dense import dense_solve
from fsd.model.saddle import SaddlePointSolver, SolverError
from fsd.model.solve import solve
from fsd.operators.farfield import FarFieldMobility
from fsd.operators.nearfield import NearField
from fsd.runs.packing import random_packing
from fsd.tensors import pack, unpack

ETA = 1.0 / (6.0 * math.pi)
B2 = 0.2
SHEAR_RATE = 1.0
TIGHT_EWALD = 1e-7
TIGHT_GMRES = 1e-10
REFERENCE_MAXITER = 3000  # GMRES iterations allowed to the tight references
DEFAULT = ("fsd", 1e-3, 1e-3)  # model, Ewald ε, GMRES tolerance of config.yaml and paper.yaml

COLUMNS = [
    "N", "phi", "level", "ewald_tol", "gmres_tol", "reference", "outcome", "iterations",
    "build_far_s", "build_near_s", "build_precond_s", "build_s", "solve_s", "step_s",
    "err_U", "err_Omega", "err_S", "eta_r", "eta_r_ref", "err_eta_r", "default_setting",
    "threads", "seed",
]  # fmt: skip


class System:
    """One packing of shakers in shear and its right-hand side."""

    def __init__(self, N, phi, seed):
        self.N, self.phi, self.seed = N, phi, seed
        self.x, self.p, self.box = random_packing(N, phi, seed=seed)
        self.Us, self.Os, Es = squirmer_kinematics(self.p, 0.0, B2, 0.0)
        _, _, Einf = imposed_flow(self.x[:1], SHEAR_RATE)
        self.Et = pack(Einf[None] + Es)
        self.F = np.zeros((N, 6))

    def fields(self, V, S_packed):
        """(U, Ω, S) of the particles from the saddle-point unknowns."""
        return self.Us + V[:, :3], self.Os + V[:, 3:], unpack(S_packed)

    def eta_r(self, S):
        return 1.0 + float(np.sum(S[:, 0, 1])) / self.box.volume / (ETA * SHEAR_RATE)


def _rel(a, b):
    nb = float(np.linalg.norm(b))
    return float(np.linalg.norm(a - b)) / nb if nb > 0 else math.nan


def errors(sol, ref, system):
    """Error columns of a solution (U, Ω, S) against a reference (U, Ω, S)."""
    eta, eta_ref = system.eta_r(sol[2]), system.eta_r(ref[2])
    return {
        "err_U": _rel(sol[0], ref[0]),
        "err_Omega": _rel(sol[1], ref[1]),
        "err_S": _rel(sol[2], ref[2]),
        "eta_r": eta,
        "eta_r_ref": eta_ref,
        "err_eta_r": abs(eta - eta_ref),
    }


def build(system, level, ewald_tol, threads, near=None):
    """Operators of one level, timed; the far field is built once untimed (FFTW plans, caches)."""
    FarFieldMobility(system.x, system.box, tol=ewald_tol, threads=threads)
    t0 = time.perf_counter()
    far = FarFieldMobility(system.x, system.box, tol=ewald_tol, threads=threads)
    t1 = time.perf_counter()
    build_near = 0.0
    if level == "fsd" and near is None:
        near = NearField(system.x, system.box)
        build_near = time.perf_counter() - t1
    elif level != "fsd":
        near = None
    t2 = time.perf_counter()
    solver = SaddlePointSolver(far, near)
    t3 = time.perf_counter()
    return solver, {"build_far_s": t1 - t0, "build_near_s": build_near, "build_precond_s": t3 - t2}


def timed_solve(solver, system, gmres_tol, repeats, maxiter=500):
    best = math.inf
    res = None
    for _ in range(max(1, repeats)):
        solver.timings.update(far=0.0, near=0.0, precond=0.0)
        t0 = time.perf_counter()
        res = solver.solve(system.Et, system.F, tol=gmres_tol, maxiter=maxiter)
        best = min(best, time.perf_counter() - t0)
    return res, best


def reference(system, level, threads):
    solver, _ = build(system, level, TIGHT_EWALD, threads)
    res = solver.solve(system.Et, system.F, tol=TIGHT_GMRES, maxiter=REFERENCE_MAXITER)
    return system.fields(res.V, res.S)


def base_row(system, level, ewald_tol, gmres_tol, threads):
    return {
        "N": system.N,
        "phi": system.phi,
        "level": level,
        "ewald_tol": ewald_tol,
        "gmres_tol": gmres_tol,
        "outcome": "ok",
        "iterations": 0,
        "threads": threads,
        "seed": system.seed,
        "default_setting": (level, ewald_tol, gmres_tol) == DEFAULT,
    }


def level_rows(system, level, args, refs, near=None):
    """Rows of one model level: one per (ε, GMRES tolerance) and reference."""
    targets = ["fsd"] if level in ("none", "fsd") else ["farfield", "fsd"]
    if level == "none":
        best = math.inf
        for _ in range(max(1, args.repeats)):
            t0 = time.perf_counter()
            sol = solve(
                system.x, system.box, shear_rate=SHEAR_RATE, orientations=system.p, B2=B2,
                model="none",
            )  # fmt: skip
            best = min(best, time.perf_counter() - t0)
        fields = (sol.U, sol.Omega, sol.S)
        row = base_row(system, level, math.nan, math.nan, args.threads)
        row.update(build_far_s=0.0, build_near_s=0.0, build_precond_s=0.0, solve_s=best)
        for target in targets:
            yield {**row, "reference": target, **errors(fields, refs[target], system)}
        return
    for ewald_tol in args.tols:
        solver, times = build(system, level, ewald_tol, args.threads, near=near)
        for gmres_tol in args.gmres_tols:
            row = base_row(system, level, ewald_tol, gmres_tol, args.threads)
            row.update(times)
            try:
                res, t = timed_solve(solver, system, gmres_tol, args.repeats)
            except SolverError as err:
                row.update(outcome="solver", iterations=err.iterations, solve_s=math.nan)
                for target in targets:
                    yield {**row, "reference": target}
                continue
            row.update(iterations=res.iterations, solve_s=t)
            fields = system.fields(res.V, res.S)
            for target in targets:
                yield {**row, "reference": target, **errors(fields, refs[target], system)}


def check_rows(N, phi, args):
    """The tight PSE solves (fsd and farfield) against the dense direct-Ewald solve."""
    system = System(N, phi, args.seed)
    for level in ("fsd", "farfield"):
        if level == "farfield" and level not in args.levels:
            continue  # the fsd reference is the reference of every level: always checked
        solver, times = build(system, level, TIGHT_EWALD, args.threads)
        res, t = timed_solve(solver, system, TIGHT_GMRES, 1, maxiter=REFERENCE_MAXITER)
        t0 = time.perf_counter()
        V, S = dense_solve(system.x, system.box, system.Et, system.F, lubrication=level == "fsd")
        t_dense = time.perf_counter() - t0
        row = base_row(system, level, TIGHT_EWALD, TIGHT_GMRES, args.threads)
        row.update(times, iterations=res.iterations, solve_s=t, reference="dense")
        row.update(errors(system.fields(res.V, res.S), system.fields(V, S), system))
        print(f"# dense reference solve N = {N}, phi = {phi:g}, {level}: {t_dense:.2f} s")
        yield row


def finish(row):
    out = {k: row.get(k, math.nan) for k in COLUMNS}
    if math.isfinite(out["solve_s"]):
        out["build_s"] = out["build_far_s"] + out["build_near_s"] + out["build_precond_s"]
        out["step_s"] = out["build_s"] + out["solve_s"]
    return out


def _f(v, spec):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def line(r):
    return (
        f"{r['N']:5d} {r['phi']:4.2f} {r['level']:>8} {_f(r['ewald_tol'], '7.0e'):>7} "
        f"{_f(r['gmres_tol'], '7.0e'):>7} {r['reference']:>8} {r['outcome']:>6} "
        f"{r['iterations']:4d} {_f(r['build_s'], '8.4f'):>8} {_f(r['solve_s'], '8.4f'):>8} "
        f"{_f(r['err_U'], '9.2e'):>9} {_f(r['err_Omega'], '9.2e'):>9} "
        f"{_f(r['err_S'], '9.2e'):>9} {_f(r['err_eta_r'], '9.2e'):>9}"
        + ("  <- default/paper" if r["default_setting"] and r["reference"] == "fsd" else "")
    )


HEADER = (
    f"{'N':>5} {'phi':>4} {'level':>8} {'ewald':>7} {'gmres':>7} {'ref':>8} {'out':>6} "
    f"{'it':>4} {'build s':>8} {'solve s':>8} {'err U':>9} {'err Om':>9} {'err S':>9} "
    f"{'err eta':>9}"
)


def write(path: Path, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)


def _floats(text):
    return [float(v) for v in text.split(",") if v.strip()]


def main(argv=None):
    root = Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, default=1024)
    ap.add_argument("--phis", type=_floats, default=[0.1, 0.4])
    ap.add_argument("--tols", type=_floats, default=[1e-2, 1e-3, 1e-4, 1e-5], help="Ewald ε")
    ap.add_argument("--gmres-tols", type=_floats, default=[1e-2, 1e-3, 1e-4, 1e-6])
    ap.add_argument("--levels", type=lambda s: s.split(","), default=["none", "farfield", "fsd"])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=1, help="solves per setting (best time)")
    ap.add_argument("--check-N", type=int, default=64, help="N of the dense check (0: none)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=root / "results" / "bench" / "accuracy.csv")
    args = ap.parse_args(argv)
    bad = set(args.levels) - {"none", "farfield", "fsd"}
    if bad:
        ap.error(f"unknown model levels {sorted(bad)}")
    numba.set_num_threads(args.threads)
    # load the numba kernels before anything is timed
    warm = System(16, 0.2, 1)
    solve(warm.x, warm.box, shear_rate=1.0, orientations=warm.p, B2=B2, model="fsd")
    print(f"# threads = {args.threads}, tight reference: Ewald {TIGHT_EWALD:g}, GMRES "
          f"{TIGHT_GMRES:g}; err_eta_r is absolute, the others relative 2-norms")  # fmt: skip
    print(HEADER)
    rows = []
    for phi in args.phis:
        system = System(args.N, phi, args.seed)
        refs = {"fsd": reference(system, "fsd", args.threads)}
        if "farfield" in args.levels:
            refs["farfield"] = reference(system, "farfield", args.threads)
        for level in args.levels:
            for r in level_rows(system, level, args, refs):
                r = finish(r)
                rows.append(r)
                print(line(r), flush=True)
                write(args.out, rows)
        if args.check_N > 0:
            for r in check_rows(args.check_N, phi, args):
                r = finish(r)
                rows.append(r)
                print(line(r), flush=True)
                write(args.out, rows)
    write(args.out, rows)
    print(f"# wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
