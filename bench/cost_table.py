"""Cost per unit of simulated time against N and phi: the table behind ``snakemake cost``.

Each point runs the same configuration twice, to ``--t1`` and to ``--t2``, in
one process (numba compiled once, by a warm-up run first), and takes the cost
per unit time as (wall(t2) - wall(t1)) / (t2 - t1): the packing, the first
operator build and the output assembly are the same in both and cancel.  The
settings are the default workflow's (config/config.yaml: fsd, adaptive heun at
dt_max = 0.025, tolerance 0.1, gap_fraction 1.0, balanced orientations).

Time is the process's CPU time (one numba/FFT thread): on a shared machine
the wall time of a run is longer by the load, its CPU time much less so.  The
wall times are written too, with the load average at the end of each point.  The row ``job_start`` is the
cost of starting one job (a fresh ``python -m fsd run`` of one step at N = 16:
interpreter, imports, numba's cached functions), which every run pays once.

The main grid is shakers (B2 = 0.2) at gamma-dot = 0.1; the extra rows show
how the shear rate and the other particle kinds compare at N = 128.

    python bench/cost_table.py --out src/fsd/data/cost/cost_table.csv
    python bench/cost_table.py --N 16 64 --phi 0.1 --out /dev/stdout   # quick
"""

from __future__ import annotations

import argparse
import csv
import datetime
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fsd.runs.driver import run

ADAPTIVE = {"dt_max": 0.025, "tolerance": 0.1, "gap_fraction": 1.0}

#: (kind, squirmer, shear rate) of the extra rows, at N = 128
EXTRAS = [
    ("shaker", {"B2": 0.2}, 0.0),
    ("shaker", {"B2": 0.2}, 1.0),
    ("shaker", {"B2": 0.2}, 3.0),
    ("abp", {"B1": 0.1, "tau_r": 45.0}, 0.1),
    ("passive", {}, 1.0),
]


def config(N, phi, squirmer, shear_rate, t_end, seed=1):
    return {
        "N": int(N),
        "phi": float(phi),
        "squirmer": dict(squirmer),
        "shear_rate": float(shear_rate),
        "model": "fsd",
        "integrator": "adaptive",
        "adaptive": dict(ADAPTIVE),
        "dt": 0.025,
        "t_end": float(t_end),
        "output": {"frame_every": 40, "series_every": 1, "checkpoint_every": 400},
        "initial": {"orientations": "balanced"},
        "seed": seed,
    }


def wall(cfg, threads: int) -> tuple[float, float]:
    """(wall seconds, CPU seconds of this process) of one run."""
    with tempfile.TemporaryDirectory() as tmp:
        t0, c0 = time.perf_counter(), time.process_time()
        run(cfg, Path(tmp) / "run.nc", threads=threads, progress=False)
        return time.perf_counter() - t0, time.process_time() - c0


def job_start(threads: int, repeats: int = 3) -> tuple[float, float]:
    """(wall, CPU) seconds of one ``python -m fsd run`` of a tiny run in a fresh process:
    interpreter start, imports and loading numba's cached functions (t_end = one step)."""
    import yaml

    walls, cpus = [], []
    with tempfile.TemporaryDirectory() as tmp:
        cfg = Path(tmp) / "tiny.yaml"
        cfg.write_text(yaml.safe_dump(config(16, 0.1, {"B2": 0.2}, 0.1, 0.025)))
        env = os.environ | {"NUMBA_NUM_THREADS": str(threads), "OMP_NUM_THREADS": str(threads)}
        for k in range(repeats):
            out = Path(tmp) / f"run{k}.nc"
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            cmd = [sys.executable, "-m", "fsd", "run", str(cfg), "--out", str(out)]
            subprocess.run(cmd + ["--threads", str(threads), "--no-progress"], check=True, env=env)
            walls.append(time.perf_counter() - t0)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus.append(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime)
    return float(sorted(walls)[len(walls) // 2]), float(sorted(cpus)[len(cpus) // 2])


def measure(N, phi, squirmer, gd, t1, t2, threads):
    # one step first: a point can be the first to use a code path (N = 16 at phi = 0.4,
    # whose box repeats images), whose loading from numba's cache would count in t1 only
    wall(config(N, phi, squirmer, gd, 0.025), threads)
    (w1, c1), (w2, c2) = (wall(config(N, phi, squirmer, gd, t), threads) for t in (t1, t2))
    return w1, w2, c1, c2, max(c2 - c1, 1e-9) / (t2 - t1)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, nargs="+", default=[16, 64, 128, 256, 512])
    ap.add_argument("--phi", type=float, nargs="+", default=[0.1, 0.4])
    ap.add_argument("--t1", type=float, default=1.0)
    ap.add_argument("--t2", type=float, default=4.0)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--no-extras", action="store_true", help="only the shaker grid")
    ap.add_argument("--no-grid", action="store_true", help="no shaker grid")
    ap.add_argument("--no-job-start", action="store_true", help="no job start row")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)

    wall(config(16, 0.1, {"B2": 0.2}, 0.1, 0.1), args.threads)  # compile
    points = (
        []
        if args.no_grid
        else [("shaker", N, phi, {"B2": 0.2}, 0.1) for N in args.N for phi in args.phi]
    )
    if not args.no_extras:
        points += [(k, 128, phi, sq, gd) for phi in args.phi for k, sq, gd in EXTRAS]
    today = datetime.date.today().isoformat()
    fields = ["kind", "N", "phi", "B1", "B2", "tau_r", "shear_rate", "threads"]
    fields += ["t1", "t2", "wall_t1_s", "wall_t2_s", "cpu_t1_s", "cpu_t2_s", "cpu_s_per_time"]
    fields += ["load", "date", "host_cpus"]
    out = sys.stdout if args.out == "/dev/stdout" else open(args.out, "w", newline="")
    w = csv.DictWriter(out, fieldnames=fields)
    w.writeheader()
    if not args.no_job_start:
        jw, jc = job_start(args.threads)
        row = {"kind": "job_start", "N": 16, "phi": 0.1, "B2": 0.2, "shear_rate": 0.1}
        row |= {"threads": args.threads, "t1": 0.025, "wall_t1_s": f"{jw:.3f}"}
        row |= {"cpu_t1_s": f"{jc:.3f}", "load": f"{os.getloadavg()[0]:.1f}"}
        w.writerow(row | {"date": today, "host_cpus": os.cpu_count()})
        out.flush()
        print(f"job start: {jw:.2f} s wall, {jc:.2f} s CPU", file=sys.stderr)
    for kind, N, phi, sq, gd in points:
        w1, w2, c1, c2, c = measure(N, phi, sq, gd, args.t1, args.t2, args.threads)
        w.writerow(
            {
                "kind": kind,
                "N": N,
                "phi": phi,
                "B1": sq.get("B1", 0.0),
                "B2": sq.get("B2", 0.0),
                "tau_r": sq.get("tau_r", ""),
                "shear_rate": gd,
                "threads": args.threads,
                "t1": args.t1,
                "t2": args.t2,
                "wall_t1_s": f"{w1:.6f}",
                "wall_t2_s": f"{w2:.6f}",
                "cpu_t1_s": f"{c1:.6f}",
                "cpu_t2_s": f"{c2:.6f}",
                "cpu_s_per_time": f"{c:.6g}",
                "load": f"{os.getloadavg()[0]:.1f}",
                "date": today,
                "host_cpus": os.cpu_count(),
            }
        )
        out.flush()
        print(f"{kind} N={N} phi={phi} gd={gd}: {c:.3g} CPU s per unit time", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
