"""Two contact laws side by side: which observables move beyond their errors.

Reads the per-run tables of two results directories made from the same runs
under two laws (``config/contact_law_authors.yaml`` and
``config/contact_law_smooth.yaml``; ``docs/contact_law.md``):

- for each point (scene, φ, B2, γ̇) and observable, the mean over seeds and
  its standard error from the spread across seeds (std/√n, n ≥ 2), for each
  law, their difference and z = Δ/√(SE_a² + SE_b²); ``moves`` when |z| > 2;
- for each run with a trajectory, the adaptive integrator's steps: the mean
  and smallest Δt, the retried steps, the smallest surface gap, and the CPU
  seconds of the simulate job (Snakemake's benchmark file).

    python bench/contact_law.py A_RESULTS B_RESULTS [--labels authors,smooth]
        [--out results/bench/contact_law.csv]

Writes the observables table (``--out``) and the steps table beside it
(``..._steps.csv``), and prints both.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pandas as pd

QUANTITIES = ("eta_r", "Phi_int", "N1", "N2", "Pi", "pxpy", "nematic", "polar")
KEYS = ["scene", "phi", "B2", "shear_rate"]


def run_scalars(results: Path) -> pd.DataFrame:
    """Every run's steady means, one row per run and quantity."""
    frames = []
    for f in sorted((results / "tables" / "runs").glob("*/*/scalars.csv")):
        d = pd.read_csv(f)
        d["scene"] = f.parent.parent.name
        d["run"] = f.parent.name
        frames.append(d)
    if not frames:
        raise SystemExit(f"no run tables under {results}/tables/runs")
    out = pd.concat(frames, ignore_index=True)
    return out[out["quantity"].isin(QUANTITIES)]


def ensemble(d: pd.DataFrame) -> pd.DataFrame:
    """Mean over seeds and its standard error from their spread."""
    g = d.groupby([*KEYS, "quantity"])["value"]
    out = g.agg(["mean", "std", "count"]).reset_index()
    out["se"] = out["std"] / np.sqrt(out["count"])
    out.loc[out["count"] < 2, "se"] = math.nan
    return out.drop(columns="std")


def compare(a: pd.DataFrame, b: pd.DataFrame, labels) -> pd.DataFrame:
    m = ensemble(a).merge(ensemble(b), on=[*KEYS, "quantity"], suffixes=labels)
    la, lb = labels
    m["diff"] = m[f"mean{la}"] - m[f"mean{lb}"]
    m["z"] = m["diff"] / np.hypot(m[f"se{la}"], m[f"se{lb}"])
    m["moves"] = m["z"].abs() > 2
    return m


def steps(results: Path) -> pd.DataFrame:
    """The adaptive steps of each run with a trajectory."""
    from fsd.runs.trajectory import open_trajectory

    rows = []
    for f in sorted((results / "runs").glob("*/*.nc")):
        with open_trajectory(f) as ds:
            dt = ds["dt"].values
            row = {
                "scene": f.parent.name,
                "run": f.stem,
                "status": ds.attrs.get("status", ""),
                "t_end": float(ds["sample_time"].values[-1]),
                "dt_mean": float(np.mean(dt)),
                "dt_min": float(np.min(dt)),
                "retries": int(np.sum(ds["retries"].values)),
                "min_gap": float(np.min(ds["min_gap"].values)),
            }
        bench = results / "benchmarks" / "simulate" / f.parent.name / f"{f.stem}.tsv"
        if bench.exists():
            b = pd.read_csv(bench, sep="\t")
            row["cpu_s"] = float(b["cpu_time"].iloc[0]) if "cpu_time" in b else math.nan
        rows.append(row)
    return pd.DataFrame(rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path, help="results directory of the first law")
    ap.add_argument("b", type=Path, help="results directory of the second law")
    ap.add_argument("--labels", default="authors,smooth")
    ap.add_argument("--out", type=Path, default=Path("results/bench/contact_law.csv"))
    args = ap.parse_args(argv)
    labels = tuple("_" + s for s in args.labels.split(","))
    table = compare(run_scalars(args.a), run_scalars(args.b), labels)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out, index=False)
    st = pd.concat(
        [steps(args.a).assign(law=labels[0][1:]), steps(args.b).assign(law=labels[1][1:])]
    )
    st.to_csv(args.out.with_name(args.out.stem + "_steps.csv"), index=False)
    with pd.option_context("display.width", 200, "display.max_rows", 500):
        print(table.round(5).to_string(index=False))
        print()
        print(st.round(5).to_string(index=False))


if __name__ == "__main__":
    main()
