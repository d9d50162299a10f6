"""How well a run resolves ⟨p_x p_y⟩ of shakers: spread across seeds, shear response.

For each (B2, γ̇, seed) one run with the default scene's settings (fsd, adaptive
heun at dt ≤ 0.025, balanced initial orientations).  Printed and written per
run: ⟨p_x p_y⟩ averaged over the second half of the run with a five-block
error, the same minus the rest run (γ̇ = 0) of the same seed and B2 (the two
start from the same state, so their difference is the shear response while
the trajectories stay correlated), and the orientation memory ⟨p(t)·p(0)⟩ at
the end.  The last lines compare the spread across seeds with sqrt(1/(15 N)),
the spread of N independent uniform directions.

    python bench/pxpy_noise.py                       # N = 128, phi = 0.2, t_end = 20
    python bench/pxpy_noise.py --t-end 200 --seeds 1  # orientation memory, long runs

Writes results/bench/pxpy_noise.csv.
"""

from __future__ import annotations

import argparse
import csv
import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

COLUMNS = [
    "N", "phi", "B2", "shear_rate", "seed", "t_end", "pxpy", "pxpy_err", "pxpy_minus_rest",
    "memory_end", "steps",
]  # fmt: skip


def run_config(N, phi, B2, gd, seed, t_end):
    return {
        "N": N,
        "phi": phi,
        "squirmer": {"B2": B2},
        "shear_rate": gd,
        "model": "fsd",
        "integrator": "adaptive",
        "dt": 0.025,
        "adaptive": {"dt_max": 0.025, "tolerance": 0.1, "gap_fraction": 1.0},
        "t_end": t_end,
        "output": {"frame_every": 4, "series_every": 4, "checkpoint_every": 4000},
        "initial": {"orientations": "balanced"},
        "seed": seed,
    }


def one(args):
    """Run one cell (or reuse its trajectory) and return (time, ⟨p_x p_y⟩(t), memory, steps)."""
    from fsd.runs.driver import run
    from fsd.runs.trajectory import open_trajectory

    cfg, out = args
    if not Path(out).exists():
        run(cfg, out, progress=False)
    with open_trajectory(out) as ds:
        p = ds.orientation.values
        t = ds.time.values
        steps = int(ds.step.values[-1])
    q = (p[:, :, 0] * p[:, :, 1]).mean(axis=1)
    memory = float(np.einsum("nk,nk->n", p[-1], p[0]).mean())
    return t, q, memory, steps


def main() -> None:
    root = Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, default=128)
    ap.add_argument("--phi", type=float, default=0.2)
    ap.add_argument("--B2", type=float, nargs="+", default=[0.2, -0.2])
    ap.add_argument("--shear-rates", type=float, nargs="+", default=[0.0, 0.001, 0.003, 0.01])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (one thread each)")
    ap.add_argument("--out", type=Path, default=root / "results" / "bench" / "pxpy_noise.csv")
    args = ap.parse_args()
    if 0.0 not in args.shear_rates:
        args.shear_rates = [0.0, *args.shear_rates]
    runs_dir = args.out.with_suffix("")
    runs_dir.mkdir(parents=True, exist_ok=True)
    cells = [(b2, gd, s) for b2 in args.B2 for gd in args.shear_rates for s in args.seeds]
    jobs = []
    for b2, gd, s in cells:
        name = f"N{args.N}_phi{args.phi:g}_B2{b2:g}_gd{gd:g}_s{s}_t{args.t_end:g}.nc"
        jobs.append((run_config(args.N, args.phi, b2, gd, s, args.t_end), runs_dir / name))
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        results = dict(zip(cells, pool.map(one, jobs)))
    rows = []
    print(" B2      gd  seed   <pxpy>(2nd half)     minus rest   <p(t).p(0)>  steps")
    for (b2, gd, s), (t, q, memory, steps) in results.items():
        half = t >= 0.5 * t[-1]
        blocks = [b.mean() for b in np.array_split(q[half], 5)]
        mean, err = float(q[half].mean()), float(np.std(blocks, ddof=1) / math.sqrt(5))
        _, q0, _, _ = results[(b2, 0.0, s)]
        n = min(len(q0), len(q))
        diff = float((q[:n] - q0[:n])[half[:n]].mean())
        values = [args.N, args.phi, b2, gd, s, args.t_end, mean, err, diff, memory, steps]
        rows.append(dict(zip(COLUMNS, values)))
        print(f"{b2:+.2f} {gd:7.4f} {s:5d}   {mean:+.4f} ± {err:.4f}   {diff:+.4f}"
              f"      {memory:.3f}     {steps}")  # fmt: skip
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    for b2 in args.B2:
        at_rest = [r["pxpy"] for r in rows if r["B2"] == b2 and r["shear_rate"] == 0.0]
        if len(at_rest) > 1:
            print(f"# B2 = {b2:+g} at rest: spread across seeds {np.std(at_rest, ddof=1):.4f}")
    print(f"# sqrt(1/(15 N)) = {math.sqrt(1 / (15 * args.N)):.4f}  (N independent directions)")
    print(f"# wrote {args.out}")


if __name__ == "__main__":
    main()
