"""The particle stress of frozen sheared configurations: the run's solve against a dense one.

For frames of passive (or any) trajectories, this re-solves each frozen
configuration twice and compares the shear-stress contributions to
η_r = 1 + (Σ^H_xy + Σ^inter_xy)/(η γ̇):

- ``fsd``: ``fsd.solve`` as a run calls it (PSE far field, pairwise
  lubrication, GMRES; the run's tolerance, contact law and lubrication floor);
- ``dense``: the direct-Ewald grand mobility inverted densely plus the same
  lubrication (``fsd.model.dense``), an independent far field and no iterative
  solve.

The interparticle part is the same pair sum in both (``fsd.dynamics.forces``).
A stress error in the far field, the saddle-point solve or the stresslet
assembly shows as a difference of the hydrodynamic parts beyond the
tolerance.  N ≤ 256 (the dense matrix is 11N × 11N).

    python bench/frozen_stress.py RUN.nc [RUN.nc ...] [--frames 3] [--out results/bench/frozen_stress.csv]
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import numpy as np
import yaml

from fsd.box import Box
from fsd.dynamics.forces import repulsion
from fsd.dynamics.kinematics import imposed_flow
from fsd.model.dense import dense_solve
from fsd.model.solve import solve
from fsd.runs.config import validate
from fsd.runs.trajectory import open_trajectory
from fsd.tensors import pack, unpack

ETA = 1.0 / (6.0 * math.pi)


def frozen_rows(path, frames: int):
    with open_trajectory(path) as ds:
        attrs = dict(ds.attrs)
        cfg = validate(yaml.safe_load(attrs["config"]))
        L = np.broadcast_to(np.asarray(attrs["box_L"], dtype=np.float64), (3,))
        n_frames = ds.sizes["frame"]
        picks = sorted({int(k) for k in np.linspace(n_frames // 2, n_frames - 1, frames)})
        for k in picks:
            x = ds["position"].values[k].astype(np.float64)
            tilt = float(ds["tilt"].values[k])
            yield path, k, float(ds["time"].values[k]), x, Box(L, tilt), cfg


def compare(x, box, cfg):
    rep = cfg.repulsion
    gd = cfg.shear_rate
    pf = repulsion(x, box, rep.F0, rep.kappa, rep.gap_cutoff, roughness=rep.roughness, k_n=rep.k_n)
    lub = {"h_min": cfg.lubrication_floor}
    sol = solve(
        x, box, shear_rate=gd, forces=pf.force, model="fsd", tol=cfg.tolerance,
        pair_stress=pf.virial, lubrication=lub,
    )  # fmt: skip
    n = x.shape[0]
    _, _, Einf = imposed_flow(x[:1], gd)
    Et = np.broadcast_to(pack(Einf), (n, 5))
    F = np.concatenate([pf.force, np.zeros((n, 3))], axis=1)
    _, S = dense_solve(x, box, Et, F, **lub)
    V = box.volume
    hydro_fsd = float(sol.stress.hydro[0, 1])
    hydro_dense = float(unpack(S)[:, 0, 1].sum() / V)
    inter = float(sol.stress.inter[0, 1])
    scale = ETA * gd
    return {
        "min_gap": pf.min_gap,
        "eta_r_fsd": 1.0 + (hydro_fsd + inter) / scale,
        "eta_r_dense": 1.0 + (hydro_dense + inter) / scale,
        "inter_part": inter / scale,
        "hydro_diff": (hydro_fsd - hydro_dense) / scale,
        "gmres_iterations": sol.iterations,
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--frames", type=int, default=3, help="frames per run, from the second half")
    ap.add_argument("--out", type=Path, default=Path("results/bench/frozen_stress.csv"))
    args = ap.parse_args(argv)
    missing = [str(p) for p in args.runs if not p.is_file()]
    if missing:
        ap.error(f"no such trajectory: {', '.join(missing)}")
    rows = []
    for path, k, t, x, box, cfg in (r for p in args.runs for r in frozen_rows(p, args.frames)):
        row = {"run": path.stem, "frame": k, "time": t, "phi": cfg.phi, **compare(x, box, cfg)}
        rows.append(row)
        print(
            f"{row['run']} t = {t:7.2f}  min gap {row['min_gap']:.2e}  eta_r fsd "
            f"{row['eta_r_fsd']:.4f}  dense {row['eta_r_dense']:.4f}  "
            f"(inter {row['inter_part']:+.4f}; hydro diff {row['hydro_diff']:+.2e})",
            flush=True,
        )
        args.out.parent.mkdir(parents=True, exist_ok=True)
        with open(args.out, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
