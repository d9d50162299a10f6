"""Throughput of a run: simulated time and particle-time per CPU-second (issue 18).

For each case (scene, N, φ) the run configuration of the default workflow
scenes (``config/config.yaml``: fsd, adaptive Heun with dt_max = 0.025,
tolerance 0.1, gap fraction 1.0, balanced orientations) is run by
``fsd.run`` in a fresh process, once with the working tree and once with a
baseline revision checked out in a temporary ``git worktree`` (default: the
merge-base with ``main``), alternating A B A B.  Each process puts its own
``src`` first on ``PYTHONPATH``, runs one thread (NUMBA_NUM_THREADS = 1),
warms up (numba cache, FFTW plans), and then measures the CPU time
(``time.process_time``) of ``run`` to ``t_end = t1`` and to ``t_end = t2``
from the same initial state: the difference over t2 − t1 is the cost of a
unit of simulated time without the start-up (packing, the cold first solve).

Reported per case: CPU seconds per unit of simulated time of both revisions,
the simulated time and particle-time (N × time) per CPU-second, their ratio
(working tree over baseline), and, from one cProfile'd run per revision,
the split of the window's time into solve (GMRES: far-field, near-field and
preconditioner applies), operator builds (far field, near field,
preconditioner), pair search (``Box.pairs``, ``fsd.verlet.VerletList.pairs``) and
driver and output (the rest).
The floor of a step is the far-field applies of its GMRES iterations plus
one (the issue's definition), timed in the same process at the final
configuration; ``floor_ratio`` is the cost of a step over that floor.

Observables (``--observables``): η_r, Φ_int and ⟨p_x p_y⟩ of both revisions
over the same window of the same run (pullers, pushers, passive spheres at
φ = 0.4), each with its standard error from block averages; the difference
is reported in units of the two errors added in quadrature.

Writes ``<out>.csv`` (one row per case and revision) and ``<out>.md``::

    python bench/throughput.py                          # the issue's cases
    python bench/throughput.py --observables --t-end 20 # the physics check
    python bench/throughput.py --quick                  # a check that it runs
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
#: the baseline of issue 18 (main when it was filed)
DEFAULT_BASELINE = "4e46f1d"

#: scene -> squirmer parameters and shear rate (config/config.yaml's scenes)
SCENES = {
    "shakers": ({"B2": 0.2}, 0.01),
    "abps": ({"B1": 0.1, "tau_r": 45.0}, 0.01),
    "passive": ({}, 1.0),
}
#: the observables check: pullers, pushers and passive spheres, sheared
OBSERVABLE_CASES = {
    "pullers": ({"B2": 0.2}, 1.0),
    "pushers": ({"B2": -0.2}, 1.0),
    "passive": ({}, 1.0),
}

COLUMNS = [
    "case", "scene", "N", "phi", "revision", "t1", "t2", "repeats", "cpu_per_time",
    "cpu_per_time_min", "cpu_per_time_max", "time_per_cpu_s", "particle_time_per_cpu_s",
    "ratio", "steps_per_time", "applies_per_step", "apply_s",
    "floor_ratio", "share_solve", "share_builds", "share_pairs", "share_driver",
]  # fmt: skip


def run_config(N, phi, squirmer, shear_rate, t_end, seed=1):
    """The default scenes' run settings (config/config.yaml)."""
    return {
        "N": N,
        "phi": phi,
        "squirmer": dict(squirmer),
        "shear_rate": shear_rate,
        "model": "fsd",
        "integrator": "adaptive",
        "adaptive": {"dt_max": 0.025, "tolerance": 0.1, "gap_fraction": 1.0},
        "dt": 0.025,
        "t_end": t_end,
        "output": {"frame_every": 4, "series_every": 1, "checkpoint_every": 200},
        "initial": {"orientations": "balanced"},
        "seed": seed,
    }


# -- the worker: one process, one revision, one case ---------------------------


def _profile_split(prof_stats):
    """Cumulative seconds of the four stages from a pstats.Stats."""

    def cum(name, file_part):
        tot = 0.0
        for (fname, _line, func), (_cc, _nc, _tt, ct, _callers) in prof_stats.stats.items():
            if func == name and file_part in fname:
                tot += ct
        return tot

    def cum_from(name, file_part, caller, caller_file):
        tot = 0.0
        for (fname, _line, func), (*_, callers) in prof_stats.stats.items():
            if func == name and file_part in fname:
                for (cf, _cl, cfunc), vals in callers.items():
                    if cfunc == caller and caller_file in cf:
                        tot += vals[3]
        return tot

    # Box.pairs, and the Verlet list's pairs (fsd.verlet) with its own searches once
    pairs = cum("pairs", "box.py") + cum("pairs", "verlet.py")
    pairs -= cum_from("pairs", "box.py", "_build", "verlet.py")
    far = cum("__init__", "farfield.py") - cum_from("pairs", "box.py", "__init__", "farfield.py")
    builds = far + cum("update", "nearfield.py") + cum("__init__", "saddle.py")
    solve = cum("gmres", "gmres.py") + cum("_finish", "saddle.py") + cum("rhs", "saddle.py")
    return {"total": prof_stats.total_tt, "solve": solve, "builds": builds, "pairs": pairs}


def worker(args) -> dict:
    """Measure one case in this process (the revision is whatever PYTHONPATH holds)."""
    import cProfile
    import pstats
    import time

    import numpy as np

    from fsd.operators.farfield import FarFieldMobility
    from fsd.runs.driver import run
    from fsd.runs.trajectory import open_trajectory

    cfg = json.loads(args.config)
    work = Path(tempfile.mkdtemp(prefix="throughput_"))
    applies = [0]
    matvec = FarFieldMobility.matvec

    def counted(self, y):
        applies[0] += 1
        return matvec(self, y)

    FarFieldMobility.matvec = counted
    try:
        run(dict(cfg, t_end=cfg["dt"]), work / "warm.nc", progress=False)  # compile, plans
        out = {}
        for key, t_end in (("a", args.t1), ("b", args.t2)):
            applies[0] = 0
            c0 = time.process_time()
            run(dict(cfg, t_end=t_end), work / f"{key}.nc", progress=False)
            out[key] = (time.process_time() - c0, applies[0])
        with open_trajectory(work / "b.nc") as ds:
            steps = np.asarray(ds["sample_step"])
            times = np.asarray(ds["sample_time"])
            x_end = np.asarray(ds["position"])[-1]
            tilt_end = float(np.asarray(ds["tilt"])[-1])
        with open_trajectory(work / "a.nc") as ds:
            steps_a = int(np.asarray(ds["sample_step"])[-1])
        window = args.t2 - args.t1
        n_steps = int(steps[-1]) - steps_a
        cpu = out["b"][0] - out["a"][0]
        n_applies = out["b"][1] - out["a"][1]
        # the floor: one far-field apply, timed at the final configuration
        from fsd.box import Box

        L = (cfg["N"] * 4.0 * math.pi / 3.0 / cfg["phi"]) ** (1.0 / 3.0)
        far = FarFieldMobility(x_end, Box((L, L, L), tilt_end), tol=1e-3)
        y = np.random.default_rng(0).standard_normal(11 * cfg["N"])
        matvec(far, y)
        k = max(3, int(0.2 / max(far.timings.get("total", 1e-3), 1e-4)))
        c0 = time.process_time()
        for _ in range(k):
            matvec(far, y)
        apply_s = (time.process_time() - c0) / k
        res = {
            "cpu_per_time": cpu / window,
            "steps_per_time": n_steps / window,
            "applies_per_step": n_applies / max(n_steps, 1),
            "apply_s": apply_s,
            "sample_times": len(times),
        }
        if args.profile:  # the split: runs to t1 and t2 under cProfile, differenced
            split = []
            for t_end in (args.t1, args.t2):
                prof = cProfile.Profile()
                prof.enable()
                run(dict(cfg, t_end=t_end), work / "p.nc", progress=False, force=True)
                prof.disable()
                split.append(_profile_split(pstats.Stats(prof)))
            d = {k: split[1][k] - split[0][k] for k in split[0]}
            for k in ("solve", "builds", "pairs"):
                res["share_" + k] = d[k] / d["total"]
            res["share_driver"] = max(0.0, d["total"] - d["solve"] - d["builds"] - d["pairs"])
            res["share_driver"] /= d["total"]
        if args.observables:
            res.update(_observables(work / "b.nc", args.skip))
        return res
    finally:
        FarFieldMobility.matvec = matvec
        shutil.rmtree(work, ignore_errors=True)


def _observables(path, skip):
    """Steady means and standard errors of η_r, Φ_int and ⟨p_x p_y⟩ after
    t = skip · t_end (``fsd.analysis``: block averages)."""
    from fsd.analysis.orientation import orientation_observables
    from fsd.analysis.rheology import stress_observables
    from fsd.runs.trajectory import open_trajectory

    out = {}
    with open_trajectory(path) as ds:
        t0 = skip * float(ds["sample_time"].values[-1])
        est = {**stress_observables(ds, t0), **orientation_observables(ds, t0)}
    for name in ("eta_r", "Phi_int", "pxpy"):
        if name in est:
            out[name], out[name + "_se"] = float(est[name].value), float(est[name].stderr)
    return out


# -- the parent: baseline worktree, alternation, report --------------------------


def baseline_worktree(rev: str, where: Path) -> Path:
    """A detached git worktree of ``rev`` under ``where``; returns its path."""
    path = where / "baseline"
    subprocess.run(
        ["git", "-C", str(REPO), "worktree", "add", "--detach", str(path), rev],
        check=True,
        capture_output=True,
        text=True,
    )
    return path


def merge_base() -> str:
    out = subprocess.run(
        ["git", "-C", str(REPO), "merge-base", "HEAD", "main"], capture_output=True, text=True
    )
    return out.stdout.strip() or DEFAULT_BASELINE


def measure(src: Path, cfg: dict, args, profile: bool, observables: bool) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src), NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1")
    env["OPENBLAS_NUM_THREADS"] = "1"
    cmd = [
        sys.executable, str(Path(__file__).resolve()), "--worker", "--config", json.dumps(cfg),
        "--t1", str(args.t1), "--t2", str(args.t2), "--skip", str(args.skip),
    ]  # fmt: skip
    if profile:
        cmd.append("--profile")
    if observables:
        cmd.append("--observables")
    res = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=tempfile.gettempdir())
    if res.returncode != 0:
        raise RuntimeError(f"worker failed ({src}):\n{res.stdout[-2000:]}\n{res.stderr[-3000:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def cases(args):
    if args.observables:
        return [
            (name, sq, gd, n, 0.4)
            for name, (sq, gd) in OBSERVABLE_CASES.items()
            if name in args.cases
            for n in args.N
        ]
    return [
        (scene, *SCENES[scene], n, phi)
        for scene in args.scenes
        for n in args.N
        for phi in args.phis
    ]


def _with_ext(stem: Path, ext: str) -> Path:
    return stem.with_name(stem.name + ext)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--baseline", default=None, help="revision (default: merge-base with main)")
    ap.add_argument(
        "--baseline-src",
        default=None,
        help="a source tree to use as the baseline instead of a worktree of --baseline",
    )
    ap.add_argument(
        "--keep-worktree",
        default=None,
        help="directory where the baseline worktree is kept for the next call (its numba "
        "cache then survives; the first compile takes minutes); default: a temporary one",
    )
    ap.add_argument("--N", type=int, nargs="+", default=[128, 1024])
    ap.add_argument("--phis", type=float, nargs="+", default=[0.1, 0.4])
    ap.add_argument("--scenes", nargs="+", default=list(SCENES), choices=list(SCENES))
    ap.add_argument("--t1", type=float, default=None, help="first t_end (default by N)")
    ap.add_argument("--t2", type=float, default=None, help="second t_end (default by N)")
    ap.add_argument("--repeats", type=int, default=2, help="A B pairs per case")
    ap.add_argument("--no-profile", action="store_true", help="skip the cProfile split")
    ap.add_argument("--observables", action="store_true", help="the physics check instead")
    ap.add_argument("--t-end", type=float, default=20.0, help="--observables: run length")
    ap.add_argument("--skip", type=float, default=0.25, help="--observables: fraction discarded")
    ap.add_argument("--seed", type=int, default=1, help="seed of the runs (packing, noise)")
    ap.add_argument(
        "--cases",
        nargs="+",
        default=list(OBSERVABLE_CASES),
        choices=list(OBSERVABLE_CASES),
        help="--observables: which cases",
    )
    ap.add_argument("--quick", action="store_true", help="tiny sizes: a check that it runs")
    ap.add_argument("--out", default="results/bench/throughput", help="output stem")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--config", help=argparse.SUPPRESS)
    ap.add_argument("--profile", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        print(json.dumps(worker(args)))
        return 0
    if args.quick:
        args.N, args.phis, args.scenes, args.repeats = [16], [0.1], ["shakers"], 1
        args.t1, args.t2, args.t_end = 0.05, 0.2, 0.2
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    rows = []
    tmp = Path(tempfile.mkdtemp(prefix="throughput_base_"))
    made = None
    try:
        if args.baseline_src:
            rev = str(args.baseline_src)
            base_src = Path(args.baseline_src).resolve()
        else:
            rev = args.baseline or merge_base()
            rev = subprocess.run(
                ["git", "-C", str(REPO), "rev-parse", "--short=12", rev],
                check=True, capture_output=True, text=True,
            ).stdout.strip()  # fmt: skip
            where = Path(args.keep_worktree) / rev if args.keep_worktree else tmp
            if not (where / "baseline" / "src").is_dir():
                where.mkdir(parents=True, exist_ok=True)
                baseline_worktree(rev, where)
                if not args.keep_worktree:
                    made = where / "baseline"
            base_src = where / "baseline" / "src"
        srcs = {"baseline": base_src, "working": REPO / "src"}
        for name, squirmer, gd, n, phi in cases(args):
            if args.observables:
                t1, t2 = min(1.0, args.t_end / 10), args.t_end
            else:
                t1 = args.t1 if args.t1 is not None else (0.25 if n <= 256 else 0.1)
                t2 = args.t2 if args.t2 is not None else (1.25 if n <= 256 else 0.35)
            a = argparse.Namespace(**{**vars(args), "t1": t1, "t2": t2})
            cfg = run_config(n, phi, squirmer, gd, t2, seed=args.seed)
            got = {"baseline": [], "working": []}
            for k in range(args.repeats):  # A B A B
                for label in ("baseline", "working"):
                    first = k == 0
                    got[label].append(
                        measure(
                            srcs[label], cfg, a, first and not args.no_profile and not
                            args.observables, first and args.observables,
                        )
                    )  # fmt: skip
            med = {lab: statistics.median(r["cpu_per_time"] for r in got[lab]) for lab in got}
            for label in ("baseline", "working"):
                rs = got[label]
                c = med[label]
                row = {
                    "case": name, "scene": name, "N": n, "phi": phi, "revision":
                    rev if label == "baseline" else "working tree", "t1": t1, "t2": t2,
                    "repeats": len(rs), "cpu_per_time": c,
                    "cpu_per_time_min": min(r["cpu_per_time"] for r in rs),
                    "cpu_per_time_max": max(r["cpu_per_time"] for r in rs),
                    "time_per_cpu_s": 1.0 / c, "particle_time_per_cpu_s": n / c,
                    "ratio": med["baseline"] / med["working"],
                    "steps_per_time": statistics.median(r["steps_per_time"] for r in rs),
                    "applies_per_step": statistics.median(r["applies_per_step"] for r in rs),
                    "apply_s": statistics.median(r["apply_s"] for r in rs),
                }  # fmt: skip
                step_s = c / row["steps_per_time"]
                row["floor_ratio"] = step_s / ((row["applies_per_step"] + 1) * row["apply_s"])
                for key in ("share_solve", "share_builds", "share_pairs", "share_driver"):
                    row[key] = rs[0].get(key)
                for key in ("eta_r", "Phi_int", "pxpy"):
                    if key in rs[0]:
                        row[key], row[key + "_se"] = rs[0][key], rs[0][key + "_se"]
                rows.append(row)
                print(json.dumps(row), flush=True)
    finally:
        if made is not None:
            subprocess.run(
                ["git", "-C", str(REPO), "worktree", "remove", "--force", str(made)],
                capture_output=True,
            )
        shutil.rmtree(tmp, ignore_errors=True)
    write(rows, out, args.observables)
    return 0


def write(rows, out: Path, observables: bool):
    cols = list(COLUMNS)
    if observables:
        cols += ["eta_r", "eta_r_se", "Phi_int", "Phi_int_se", "pxpy", "pxpy_se"]
    with open(_with_ext(out, ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    lines = []
    if observables:
        lines += [
            "| case | N | quantity | baseline | working tree | diff / 2 SE |",
            "| --- | --- | --- | --- | --- | --- |",
        ]
        for base, new in zip(rows[::2], rows[1::2]):
            for q in ("eta_r", "Phi_int", "pxpy"):
                if q not in base:
                    continue
                se = math.hypot(base[q + "_se"], new[q + "_se"])
                same = new[q] == base[q]
                z = abs(new[q] - base[q]) / (2 * se) if se > 0 else (0.0 if same else math.inf)
                lines.append(
                    f"| {base['case']} | {base['N']} | {q} | {base[q]:.4g} ± {base[q + '_se']:.2g}"
                    f" | {new[q]:.4g} ± {new[q + '_se']:.2g} | {z:.2f} |"
                )
    else:
        lines += [
            "| scene | N | φ | CPU s / time, baseline | working tree | ratio | "
            "steps / time | applies / step | floor ratio (base, new) | "
            "split solve / builds / pairs / driver (base → new) |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
        ]

        def split(r):
            ks = ("share_solve", "share_builds", "share_pairs", "share_driver")
            if r.get("share_solve") is None:
                return "–"
            return " / ".join(f"{100 * r[k]:.0f}" for k in ks)

        for base, new in zip(rows[::2], rows[1::2]):
            lines.append(
                f"| {base['scene']} | {base['N']} | {base['phi']} | {base['cpu_per_time']:.3g} | "
                f"{new['cpu_per_time']:.3g} | {new['ratio']:.2f} | {new['steps_per_time']:.0f} | "
                f"{base['applies_per_step']:.1f} → {new['applies_per_step']:.1f} | "
                f"{base['floor_ratio']:.2f}, {new['floor_ratio']:.2f} | "
                f"{split(base)} → {split(new)} |"
            )
    _with_ext(out, ".md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
