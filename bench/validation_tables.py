"""Validation tables of the FSD solve against literature values (issue 5).

1. Simple cubic arrays sedimenting under a force: drag K = F/(6 pi eta a U)
   against Zick & Homsy (J. Fluid Mech. 115, 13, 1982).
2. Random hard-sphere configurations in shear: the instantaneous relative
   viscosity against the fit to accurate multipole data for the
   high-frequency viscosity, eta_inf/eta = 1 + 2.5 phi (1+S)/(1 - phi(1+S)),
   S = phi(1 + 0.95 phi - 2.15 phi^2).

    python bench/validation_tables.py [--N 200] [--configs 3]

Writes results/bench/validation_zick_homsy.csv and validation_eta_inf.csv.
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import numpy as np

import fsd
from fsd.model.solve import solve
from fsd.runs.packing import random_packing

ETA = 1 / (6 * math.pi)
ZICK_HOMSY = [(0.027, 2.008), (0.064, 2.810), (0.125, 4.292)]


def zick_homsy_rows(tol=1e-7):
    rows = []
    for phi, K_ref in ZICK_HOMSY:
        L = (4 * math.pi / 3 / phi) ** (1 / 3)
        box = fsd.Box(L)
        x = np.array([[0.3 * L, 0.4 * L, 0.5 * L]])
        row = {"phi": phi, "K_zick_homsy": K_ref}
        for model in ("farfield", "fsd"):
            sol = solve(x, box, forces=np.array([[1.0, 0, 0]]), model=model, tol=tol)
            row[f"K_{model}"] = 1 / sol.U[0, 0]
        row["rel_err_fsd"] = row["K_fsd"] / K_ref - 1
        rows.append(row)
    return rows


def eta_inf_rows(N, configs, tol=1e-4):
    rows = []
    for phi in (0.1, 0.2, 0.3, 0.4, 0.45):
        S_ = phi * (1 + 0.95 * phi - 2.15 * phi**2)
        ref = 1 + 2.5 * phi * (1 + S_) / (1 - phi * (1 + S_))
        vals, far = [], []
        for seed in range(1, configs + 1):
            x, _, box = random_packing(N, phi, seed=seed)
            vals.append(
                1 + solve(x, box, shear_rate=1.0, model="fsd", tol=tol).stress.hydro[0, 1] / ETA
            )
            far.append(
                1
                + solve(x, box, shear_rate=1.0, model="farfield", tol=tol).stress.hydro[0, 1] / ETA
            )
        m, e = float(np.mean(vals)), float(np.std(vals, ddof=1) / math.sqrt(configs))
        rows.append(
            {
                "phi": phi,
                "eta_inf_fit": ref,
                "eta_r_fsd": m,
                "stderr": e,
                "eta_r_farfield": float(np.mean(far)),
                "rel_err_fsd": m / ref - 1,
                "N": N,
                "configs": configs,
            }
        )
    return rows


def write(rows, path):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def show(rows):
    keys = list(rows[0])
    print(" ".join(f"{k:>14}" for k in keys))
    for r in rows:
        print(" ".join(f"{r[k]:14.4g}" if isinstance(r[k], float) else f"{r[k]:>14}" for k in keys))


def main():
    root = Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, default=200)
    ap.add_argument("--configs", type=int, default=3)
    ap.add_argument("--out", type=Path, default=root / "results" / "bench")
    args = ap.parse_args()
    zh = zick_homsy_rows()
    show(zh)
    write(zh, args.out / "validation_zick_homsy.csv")
    eta = eta_inf_rows(args.N, args.configs)
    show(eta)
    write(eta, args.out / "validation_eta_inf.csv")


if __name__ == "__main__":
    main()
