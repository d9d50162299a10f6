"""Stability map and speed-accuracy data of the time integrators (issue 6).

For each case (φ, B2, γ̇), model level, integrator and step (or adaptive
tolerance) one run is made from the same seeded packing.  The outcome is
``stable``, ``overlap``, ``nan`` or ``solver`` (GMRES failure); a run that
stops reports its cause, so no overlap beyond ``max_overlap`` passes
silently, and ``min_gap`` records the smallest gap of every stable run.
For stable runs the steady means of η_r (γ̇ > 0), Φ_int and ⟨p_x p_y⟩ (block
averages, ``fsd.analysis``) are compared with the Euler run at the smallest
step (the reference); the error bar of a difference adds the two standard
errors in quadrature.  Cost: hydrodynamic solves and wall time per unit of
simulated time.

Writes ``<out>.csv`` (one row per cell) and ``<out>.md`` (a summary).  The
full map of the issue is, e.g.::

    python bench/stability_map.py --N 128 --t-end 40 --levels none,farfield,fsd

A reduced map (what fits a shared two-core machine in minutes)::

    python bench/stability_map.py --N 64 --t-end 2 --levels none
"""

from __future__ import annotations

import argparse
import csv
import math
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import fsd.runs.driver as driver
from fsd.analysis.orientation import orientation_observables
from fsd.analysis.rheology import stress_observables
from fsd.analysis.steady import block_average
from fsd.runs.driver import RunError, run
from fsd.runs.trajectory import open_trajectory
from fsd.tensors import from_pairs

#: (label, B2, shear rate) of the issue's cases
CASES = {
    "puller_g0": (0.2, 0.0),
    "puller_g1": (0.2, 1.0),
    "puller_g3": (0.2, 3.0),
    "pusher_g0": (-0.2, 0.0),
    "pusher_g1": (-0.2, 1.0),
    "pusher_g3": (-0.2, 3.0),
    "passive_g1": (0.0, 1.0),
}
SAMPLE_EVERY = 0.05  # time between samples and frames (a multiple of every step of the map)
OBSERVABLES = ("eta_r", "Phi_int", "pxpy")
ETA = 1.0 / (6.0 * math.pi)


class _Counter:
    """Counts the hydrodynamic solves of the driver."""

    def __init__(self):
        self.n = 0
        self.real = driver.solve

    def __call__(self, *a, **kw):
        self.n += 1
        return self.real(*a, **kw)


def classify(cause: str) -> str:
    last = cause.split("last cause:")[-1]
    if "overlap" in last:
        return "overlap"
    if "non-finite" in last:
        return "nan"
    if "solve failed" in last:
        return "solver"
    if "error estimate" in last:
        return "dt_min"
    return "other"


def _with_ext(stem: Path, ext: str) -> Path:
    """``stem`` + ext; a stem may hold dots (``map_phi0.4``), a given .csv/.md is dropped."""
    if stem.suffix in (".csv", ".md"):
        stem = stem.with_suffix("")
    return stem.with_name(stem.name + ext)


def one_run(args, phi, B2, gd, model, integrator, dt, tol, workdir):
    every = max(1, int(round(SAMPLE_EVERY / dt)))
    cfg = dict(
        N=args.N,
        phi=phi,
        squirmer={"B2": B2},
        shear_rate=gd,
        model=model,
        integrator=integrator,
        dt=dt,
        t_end=args.t_end,
        output={"frame_every": every, "series_every": every, "checkpoint_every": 100 * every},
        seed=args.seed,
    )
    if integrator == "adaptive":
        cfg["adaptive"] = {"tolerance": tol[0], "gap_fraction": tol[1], "dt_max": args.dt_max}
    out = Path(workdir) / "run.nc"
    counter = _Counter()
    driver.solve = counter
    t0 = time.perf_counter()
    row = dict(outcome="stable", cause="", t_reached=args.t_end)
    try:
        run(cfg, out, force=True, progress=False, threads=args.threads)
    except RunError as err:
        row.update(outcome=classify(err.cause), cause=err.cause[:160], t_reached=err.time)
    finally:
        driver.solve = counter.real
    wall = time.perf_counter() - t0
    t_run = max(row["t_reached"], 1e-12)
    row.update(
        solves=counter.n,
        solves_per_time=counter.n / t_run,
        wall_per_time=wall / t_run,
    )
    if row["outcome"] == "stable":
        t_skip = args.skip * args.t_end
        with open_trajectory(out) as ds:
            st = stress_observables(ds, t_skip)
            ori = orientation_observables(ds, t_skip)
            row["min_gap"] = float(np.min(ds["min_gap"].values))
            row["retries"] = int(np.sum(ds["retries"].values))
            steps = int(ds["sample_step"].values[-1])
            row["mean_dt"] = args.t_end / steps
            for name, est in (
                ("eta_r", st.get("eta_r")),
                ("Phi_int", st["Phi_int"]),
                ("pxpy", ori["pxpy"]),
            ):
                row[name] = math.nan if est is None else est.value
                row[name + "_se"] = math.nan if est is None else est.stderr
            row["_series"] = _series(ds, t_skip, gd)
    shutil.rmtree(out.with_name(out.name + ".parts"), ignore_errors=True)
    if out.exists():
        out.unlink()
    return row


def _series(ds, t_skip, gd):
    """The per-sample (η_r, Φ_int) and per-frame ⟨p_x p_y⟩ series of the steady window."""
    ts = ds["sample_time"].values
    keep = ts >= t_skip
    st = from_pairs(ds["stress_hydro"].values[keep] + ds["stress_inter"].values[keep])
    out = {"Phi_int": ds["Phi_int"].values[keep]}
    out["eta_r"] = 1.0 + st[:, 0, 1] / (ETA * gd) if gd > 0 else None
    tf = ds["time"].values
    p = ds["orientation"].values[tf >= t_skip]
    out["pxpy"] = np.mean(p[:, :, 0] * p[:, :, 1], axis=1)
    out["_times"] = (np.round(ts[keep] / SAMPLE_EVERY), np.round(tf[tf >= t_skip] / SAMPLE_EVERY))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--N", type=int, default=64)
    ap.add_argument("--t-end", type=float, default=2.0)
    ap.add_argument("--skip", type=float, default=0.25, help="fraction of t_end discarded")
    ap.add_argument("--phis", default="0.1,0.4")
    ap.add_argument("--cases", default=",".join(CASES), help=f"subset of {', '.join(CASES)}")
    ap.add_argument("--levels", default="none", help="model levels: none,farfield,fsd")
    ap.add_argument("--integrators", default="euler,heun,adaptive")
    ap.add_argument("--dts", default="0.001,0.002,0.005,0.01,0.025,0.05")
    ap.add_argument("--heun-dts", default=None, help="steps of heun (default: --dts)")
    ap.add_argument("--tolerances", default="1e-3,1e-2", help="adaptive.tolerance values")
    ap.add_argument("--dt-max", type=float, default=0.05, help="adaptive.dt_max")
    ap.add_argument(
        "--gap-fractions", default="0.25", help="adaptive.gap_fraction values (with each tol)"
    )
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument(
        "--threads",
        type=int,
        default=None,
        help="numba and FFTW threads of each run (default: those of fsd.runs.driver.run)",
    )
    ap.add_argument(
        "--out", default="results/bench/stability", help="output stem: <out>.csv and <out>.md"
    )
    ap.add_argument(
        "--merge", nargs="+", default=None, help="only merge these CSV files into --out"
    )
    args = ap.parse_args(argv)
    if args.merge:
        rows = []
        for path in args.merge:
            with open(path, newline="") as f:
                got = [_typed(r) for r in csv.DictReader(f)]
            # a later file supersedes, per case, the non-reference integrators it holds
            refs = {_case(r): r for r in reversed(got)}
            newer = {(*_case(r), r["integrator"]) for r in got if r is not refs[_case(r)]}
            rows = [r for r in rows if (*_case(r), r["integrator"]) not in newer]
            have = {_key(r) for r in rows}
            rows += [r for r in got if _key(r) not in have]
        for r in rows:  # recomputed; the reference of a case is its first row
            ref = next(q for q in rows if _case(q) == _case(r))
            r["within_2se"] = ref["outcome"] == "stable" and _within(r)
        _write(Path(args.out), rows, args, merged=args.merge)
        return 0

    phis = [float(v) for v in args.phis.split(",")]
    dts = sorted(float(v) for v in args.dts.split(","))
    heun_dts = dts if args.heun_dts is None else [float(v) for v in args.heun_dts.split(",")]
    tols = [float(v) for v in args.tolerances.split(",")]
    gfs = [float(v) for v in args.gap_fractions.split(",")]
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    rows = []
    work = tempfile.mkdtemp(prefix="stability_")
    try:
        for model in args.levels.split(","):
            for phi in phis:
                for case in args.cases.split(","):
                    B2, gd = CASES[case]
                    cells = []
                    for integ in args.integrators.split(","):
                        if integ == "adaptive":
                            cells += [(integ, dts[0], (tol, g)) for tol in tols for g in gfs]
                        else:
                            steps = heun_dts if integ == "heun" else dts
                            cells += [(integ, dt, (math.nan, math.nan)) for dt in steps]
                    ref = None
                    # the reference (Euler at the smallest step) first
                    cells.sort(key=lambda c: c[0] != "euler" or c[1] != dts[0])
                    for integ, dt, (tol, g) in cells:
                        r = one_run(args, phi, B2, gd, model, integ, dt, (tol, g), work)
                        r = dict(
                            case=case, phi=phi, B2=B2, shear_rate=gd, model=model,
                            integrator=integ, dt=dt, tolerance=tol, gap_fraction=g, N=args.N,
                            t_end=args.t_end, **r,
                        )  # fmt: skip
                        if ref is None:
                            ref = r
                        _compare(r, ref)
                        rows.append(r)
                        print(_line(r), flush=True)
                        _write(out, rows, args)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


def _compare(r, ref):
    r["speedup_solves"] = ref["solves_per_time"] / r["solves_per_time"]
    within = ref["outcome"] == "stable"
    for name in OBSERVABLES:
        if r["outcome"] != "stable" or ref["outcome"] != "stable":
            r["d_" + name] = r["d_" + name + "_err"] = math.nan
            continue
        d = r[name] - ref[name]
        e = math.hypot(r[name + "_se"], ref[name + "_se"]) if r is not ref else 0.0
        r["d_" + name], r["d_" + name + "_err"] = d, e
        # paired error: block average of the difference series on the common time grid
        a, b = r["_series"], ref["_series"]
        k = 1 if name == "pxpy" else 0
        r["d_" + name + "_paired"] = math.nan
        if a[name] is not None and np.array_equal(a["_times"][k], b["_times"][k]):
            r["d_" + name + "_paired"] = block_average(a[name] - b[name]).stderr
    r["within_2se"] = within and _within(r)


def _within(r):
    """All finite differences within 2 s.e. (or at rounding level when s.e. = 0,
    as for the constant series of shakers at rest without noise)."""
    if r["outcome"] != "stable":
        return False
    for name in OBSERVABLES:
        d, e = r.get("d_" + name, math.nan), r.get("d_" + name + "_err", math.nan)
        if math.isfinite(d) and abs(d) > 2.0 * e + 1e-9 * max(abs(r[name]), 1e-300):
            return False
    return True


COLUMNS = [
    "case", "phi", "B2", "shear_rate", "model", "integrator", "dt", "tolerance", "gap_fraction",
    "N", "t_end",
    "outcome", "t_reached", "min_gap", "retries", "mean_dt", "solves", "solves_per_time",
    "wall_per_time", "speedup_solves",
    "eta_r", "eta_r_se", "d_eta_r", "d_eta_r_err", "d_eta_r_paired",
    "Phi_int", "Phi_int_se", "d_Phi_int", "d_Phi_int_err", "d_Phi_int_paired",
    "pxpy", "pxpy_se", "d_pxpy", "d_pxpy_err", "d_pxpy_paired", "within_2se", "cause",
]  # fmt: skip


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _line(r):
    keys = ("model", "phi", "case", "integrator", "dt", "tolerance", "outcome", "solves_per_time")
    s = " ".join(f"{k}={_fmt(r.get(k, ''))}" for k in keys)
    if r["outcome"] == "stable":
        s += " " + " ".join(
            f"d_{n}={_fmt(r['d_' + n])}±{_fmt(r['d_' + n + '_err'])}" for n in OBSERVABLES
        )
    return s


def _case(r):
    return (r["model"], r["phi"], r["case"], r["N"])


def _key(r):
    if r["integrator"] != "adaptive":
        return (*_case(r), r["integrator"], r["dt"])
    return (*_case(r), r["integrator"], r["tolerance"], r.get("gap_fraction", 0.25))


def _typed(r):
    out = {}
    for k, v in r.items():
        if k in ("case", "model", "integrator", "outcome", "cause"):
            out[k] = v
        elif k == "within_2se":
            continue
        else:
            try:
                out[k] = float(v) if v != "" else math.nan
            except ValueError:
                out[k] = v
    return out


def _write(out: Path, rows, args, merged=None):
    with open(_with_ext(out, ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in COLUMNS})
    lines = [
        "# Stability map of the time integrators",
        "",
        f"Command: `python bench/stability_map.py {' '.join(sys.argv[1:])}`",
        "",
        (
            f"N = {args.N}, t_end = {args.t_end}, steady window t >= {args.skip * args.t_end:g}, "
            f"seed {args.seed}. "
            if merged is None
            else "Merged maps: N and t_end per row in the CSV; steady window t >= "
            f"{args.skip:g} t_end. "
        )
        + "Reference: Euler at the smallest step of each case. "
        "Differences are value - reference ± (quadrature sum of the block-average errors of "
        "the two means); 'paired' is the block-average error of the difference series on the "
        "common time grid (same seed and packing: it resolves a systematic step error "
        "that the quadrature error hides); "
        "'ok' means all three within 2 standard errors. Adaptive rows: dt = first step, "
        "mean_dt the mean accepted step.",
        "",
        "| model | phi | case | integrator | dt | tol | mean dt | outcome | min gap | solves/t | "
        "speedup | wall/t (s) | d eta_r | d Phi_int | d pxpy | ok |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:

        def d(n, r=r):
            if r["outcome"] != "stable" or not math.isfinite(r.get("d_" + n, math.nan)):
                return ""
            return (
                f"{r['d_' + n]:.3g} ± {r['d_' + n + '_err']:.2g} "
                f"(paired {r.get('d_' + n + '_paired', math.nan):.2g})"
            )

        tol = "" if math.isnan(r["tolerance"]) else f"{r['tolerance']:g}"
        outcome = r["outcome"]
        if outcome != "stable":
            outcome += f" (t={r['t_reached']:.3g})"
        lines.append(
            f"| {r['model']} | {r['phi']:g} | {r['case']} | {r['integrator']} | {r['dt']:g} | "
            f"{tol} | {_fmt(r.get('mean_dt', ''))} | {outcome} | {_fmt(r.get('min_gap', ''))} | "
            f"{r['solves_per_time']:.0f} | {r['speedup_solves']:.2f} | "
            f"{r['wall_per_time']:.3g} | {d('eta_r')} | {d('Phi_int')} | {d('pxpy')} | "
            f"{'ok' if r['within_2se'] else ''} |"
        )
    lines += ["", *_grid(rows)]
    _with_ext(out, ".md").write_text("\n".join(lines) + "\n")


def _cell(r):
    if r["integrator"] == "adaptive":
        g = r.get("gap_fraction", 0.25)
        return f"A tol={r['tolerance']:g}" + ("" if g == 0.25 else f" g={g:g}")
    return f"{r['integrator'][0].upper()} {r['dt']:g}"


def _grid(rows):
    """Outcome grid: S stable and within 2 s.e. of the reference, S* stable but not
    within, O overlap, N NaN, F solver failure, with solves per unit time."""
    cells = list(dict.fromkeys(_cell(r) for r in rows))
    keys = list(dict.fromkeys(_case(r) for r in rows))
    code = {"stable": "S", "overlap": "O", "nan": "N", "solver": "F"}
    out = [
        "## Outcome grid",
        "",
        "S: stable, all observables within 2 s.e. of the reference; S*: stable, not within; "
        "O: overlap beyond max_overlap; N: NaN; F: solver failure; D: adaptive step at "
        "dt_min. In brackets: solves per unit time. A case whose reference failed has no S.",
        "",
        "| model | N | phi | case | " + " | ".join(cells) + " |",
        "|---|---|---|---|" + "---|" * len(cells),
    ]
    for k in keys:
        got = {_cell(r): r for r in rows if _case(r) == k}
        vals = []
        for c in cells:
            r = got.get(c)
            if r is None:
                vals.append("")
                continue
            o = code.get(r["outcome"], "D" if r["outcome"] == "dt_min" else "?")
            if o == "S" and not r["within_2se"]:
                o = "S*"
            vals.append(f"{o} ({r['solves_per_time']:.0f})")
        out.append(f"| {k[0]} | {k[3]:g} | {k[1]:g} | {k[2]} | " + " | ".join(vals) + " |")
    return out


if __name__ == "__main__":
    sys.exit(main())
