"""Expected cost of a workflow configuration, from a small measured table.

The table (``fsd/data/cost/cost_table.csv``, measured by ``bench/cost_table.py``;
provenance in ``fsd/data/cost/README.md``) gives the CPU seconds per unit of
simulated time of one run on one thread, for shakers (B2 = 0.2, γ̇ = 0.1) on a
grid of N and φ, with the default integrator setting (``fsd``, adaptive Heun
at dt_max = 0.025, tolerance 0.1, gap_fraction 1.0), and a few rows at N = 128
for other shear rates and particle kinds.  The estimate of one run is::

    job start + set-up(N, φ) + c(N, φ) · f_γ̇(γ̇, φ) · f_kind(φ) · (solves/80) · t_end

- c and the set-up (the packing and first operator build: the CPU time of
  the short run minus c·t1) are interpolated linearly in (log N, φ) on log c,
  and extrapolated beyond the largest measured N with the power law of the
  last two N (clamped in φ);
- f_γ̇: the shear-rate factor measured at N = 128 (cost at γ̇ over cost at
  γ̇ = 0.1, linear in γ̇ between the measured rates, constant beyond them);
- f_kind: ABPs and passive spheres against shakers at N = 128;
- solves/80: solves per unit time of the scene's integrator against the
  table's (adaptive at dt_max = 0.025, about 2/dt_max = 80): euler 1/dt,
  heun 2/dt, adaptive 2/dt_max;
- job start: one process start (Python, numba's cached functions), measured.

Threads: the CPU cost is that of one thread.  The wall time of a job with T
threads is taken as the one-thread time (no speed-up): at these sizes
(N ≤ 1024) the measured gain of a second thread is small (bench/README.md),
so this errs on the safe side for the run times requested from SLURM.
Model levels other than ``fsd`` are estimated at the ``fsd`` cost (an upper
bound; they were not measured).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np
import pandas as pd

__all__ = [
    "load_cost_table",
    "cost_per_time",
    "RunCost",
    "run_cost",
    "config_cost",
    "cost_report",
    "print_cost_report",
    "runtime_minutes",
    "RUNTIME_SAFETY",
]

#: The table's solves per unit time (adaptive Heun at dt_max = 0.025).
TABLE_SOLVES = 2.0 / 0.025
#: Requested wall time = RUNTIME_SAFETY × estimate + 10 minutes (`resources.runtime` not
#: given): on the shared 2-core machine of the table the wall time of a run was 1.5-4× its
#: CPU time (load 4-9), and a job past its runtime is stopped (it resumes from its checkpoint).
RUNTIME_SAFETY = 3.0


def load_cost_table(path=None) -> pd.DataFrame:
    """The measured cost table (default: the package copy)."""
    if path is None:
        return _package_table()
    return pd.read_csv(path)


@lru_cache(maxsize=1)
def _package_table() -> pd.DataFrame:
    with (resources.files("fsd") / "data" / "cost" / "cost_table.csv").open() as fh:
        return pd.read_csv(fh)


def _setup(df: pd.DataFrame) -> np.ndarray:
    return np.maximum(df["cpu_t1_s"] - df["t1"] * df["cpu_s_per_time"], 0.0).to_numpy(float)


def _grid(table: pd.DataFrame) -> pd.DataFrame:
    g = table[(table["kind"] == "shaker") & np.isclose(table["shear_rate"], 0.1)]
    return g.assign(setup=_setup(g)).groupby(["N", "phi"], as_index=False).mean(numeric_only=True)


#: steepest power of N an extrapolation beyond the table may take (no part of a step
#: grows faster than N^2; a steeper end segment is noise of the measurement)
MAX_EXPONENT = 2.0


def _interp_logn(ns, vals, n):
    """log(value) linear in log N; beyond the ends, the power law of the end segment
    (at most N^MAX_EXPONENT).  Values that are not positive (a difference of two CPU
    times lost in the noise, e.g. the set-up of a point) are left out: their log
    would make any slope."""
    ns, vals = np.asarray(ns, float), np.asarray(vals, float)
    keep = vals > 0
    if not keep.any():
        return 0.0
    ns, vals = ns[keep], vals[keep]
    ln, lv = np.log(ns), np.log(vals)
    x = math.log(n)
    if len(ns) == 1:
        return float(vals[0])
    if x <= ln[0]:
        return float(np.exp(lv[0]))  # below the smallest N: no cheaper than measured
    if x >= ln[-1]:
        slope = min((lv[-1] - lv[-2]) / (ln[-1] - ln[-2]), MAX_EXPONENT)
        return float(np.exp(lv[-1] + slope * (x - ln[-1])))
    return float(np.exp(np.interp(x, ln, lv)))


def _interp_grid(grid: pd.DataFrame, column: str, N: int, phi: float) -> float:
    phis = np.sort(grid["phi"].unique())
    per_phi = []
    for p in phis:
        g = grid[grid["phi"] == p].sort_values("N")
        per_phi.append(_interp_logn(g["N"].to_numpy(float), g[column].to_numpy(float), N))
    if len(phis) == 1:
        return per_phi[0]
    p = min(max(phi, phis[0]), phis[-1])
    return float(np.exp(np.interp(p, phis, np.log(np.maximum(per_phi, 1e-12)))))


def _factor_at(table, phi, rows, ref_rows):
    """Ratio rows/ref_rows of cost per time at N = 128, interpolated in φ (1 if unmeasured)."""
    pairs = []
    for p in sorted(set(rows["phi"]) & set(ref_rows["phi"])):
        a = rows[rows["phi"] == p]["cpu_s_per_time"].mean()
        b = ref_rows[ref_rows["phi"] == p]["cpu_s_per_time"].mean()
        if b > 0:
            pairs.append((p, a / b))
    if not pairs:
        return 1.0
    ps, fs = zip(*pairs)
    return float(np.interp(min(max(phi, ps[0]), ps[-1]), ps, fs))


def _extras(table):
    return table[table["N"] == 128]


def shear_factor(table, shear_rate: float, phi: float) -> float:
    """Cost at γ̇ over cost at γ̇ = 0.1 (shakers, N = 128), linear in γ̇ between measured rates."""
    x = _extras(table)
    sh = x[x["kind"] == "shaker"]
    ref = sh[np.isclose(sh["shear_rate"], 0.1)]
    rates = sorted(sh["shear_rate"].unique())
    facs = [_factor_at(table, phi, sh[np.isclose(sh["shear_rate"], r)], ref) for r in rates]
    if not rates:
        return 1.0
    return float(np.interp(shear_rate, rates, facs))


def kind_factor(table, kind: str, phi: float) -> float:
    """Cost of ABPs or passive spheres over shakers at the same γ̇ (N = 128)."""
    if kind == "shaker":
        return 1.0
    x = _extras(table)
    rows = x[x["kind"] == kind]
    if rows.empty:
        return 1.0
    gd = float(rows["shear_rate"].iloc[0])
    ref = x[(x["kind"] == "shaker") & np.isclose(x["shear_rate"], gd)]
    return _factor_at(table, phi, rows[np.isclose(rows["shear_rate"], gd)], ref)


def cost_per_time(
    N: int, phi: float, *, kind: str = "shaker", shear_rate: float = 0.1, table=None
) -> float:
    """CPU seconds per unit of simulated time of one run (one thread, the table's integrator)."""
    table = load_cost_table() if table is None else table
    c = _interp_grid(_grid(table), "cpu_s_per_time", N, phi)
    return c * shear_factor(table, shear_rate, phi) * kind_factor(table, kind, phi)


def _job_start(table) -> float:
    js = table[table["kind"] == "job_start"]
    return float(js["cpu_t1_s"].mean()) if len(js) else 0.0


def _solves_per_time(rc: dict) -> float:
    integ = rc.get("integrator", "euler")
    if integ == "euler":
        return 1.0 / rc["dt"]
    if integ == "heun":
        return 2.0 / rc["dt"]
    return 2.0 / rc.get("adaptive", {}).get("dt_max", 0.025)


@dataclass(frozen=True)
class RunCost:
    """Expected cost of one run: CPU seconds (one thread) and wall seconds of its job."""

    cpu_s: float
    wall_s: float


def run_cost(run, rc: dict, threads: int = 1, table=None) -> RunCost:
    """Expected cost of one run (``run``: :class:`fsd.workflow_config.Run`, ``rc``: its config)."""
    table = load_cost_table() if table is None else table
    grid = _grid(table)
    per = cost_per_time(run.N, run.phi, kind=run.kind, shear_rate=run.shear_rate, table=table)
    per *= _solves_per_time(rc) / TABLE_SOLVES
    cpu = _job_start(table) + _interp_grid(grid, "setup", run.N, run.phi) + per * rc["t_end"]
    return RunCost(cpu_s=cpu, wall_s=cpu)  # threads: no speed-up assumed (module docstring)


def runtime_minutes(run, rc: dict, threads: int = 1, table=None) -> int:
    """Wall time to request for one run's job: RUNTIME_SAFETY × estimate + 10 minutes."""
    wall = run_cost(run, rc, threads, table).wall_s
    return int(math.ceil(RUNTIME_SAFETY * wall / 60.0 + 10.0))


def config_cost(cfg, table=None, archived=(), measured=None) -> pd.DataFrame:
    """One row per scene: runs, N, t_end range, CPU hours, longest job, requested run time;
    ``archived_runs`` and ``archived_cpu_h`` of those, the runs named in ``archived``
    (``scene/point``: the run archive holds them, fsd.runs.archive); with ``measured``
    (name -> CPU seconds the archived runs took), ``measured_cpu_h`` and
    ``measured_estimate_h``, the estimate of those same runs."""
    from .workflow_config import expand_runs

    table = load_cost_table() if table is None else table
    archived, measured = set(archived), dict(measured or {})
    rows: dict[str, dict] = {}
    for name, (run, rc) in expand_runs(cfg).items():
        scene = getattr(cfg.scenes, run.scene)
        c = run_cost(run, rc, scene.threads, table)
        asked = scene.resources.runtime
        asked = runtime_minutes(run, rc, scene.threads, table) if asked is None else asked
        r = rows.setdefault(
            run.scene,
            {
                "scene": run.scene,
                "runs": 0,
                "N": set(),
                "t_end_min": math.inf,
                "t_end_max": 0.0,
                "cpu_h": 0.0,
                "core_h": 0.0,
                "longest_job_h": 0.0,
                "runtime_min": math.inf,
                "runtime_max": 0,
                "short": 0,
                "threads": scene.threads,
                "archived_runs": 0,
                "archived_cpu_h": 0.0,
                "measured_cpu_h": 0.0,
                "measured_estimate_h": 0.0,
            },
        )
        if name in measured:
            r["measured_cpu_h"] += measured[name] / 3600.0
            r["measured_estimate_h"] += c.cpu_s / 3600.0
        if name in archived:
            r["archived_runs"] += 1
            r["archived_cpu_h"] += c.cpu_s / 3600.0
        r["runs"] += 1
        r["N"].add(run.N)
        r["t_end_min"] = min(r["t_end_min"], rc["t_end"])
        r["t_end_max"] = max(r["t_end_max"], rc["t_end"])
        r["cpu_h"] += c.cpu_s / 3600.0
        r["core_h"] += c.wall_s * scene.threads / 3600.0
        r["longest_job_h"] = max(r["longest_job_h"], c.wall_s / 3600.0)
        r["runtime_min"] = min(r["runtime_min"], asked)
        r["runtime_max"] = max(r["runtime_max"], asked)
        r["short"] += int(asked * 60.0 < c.wall_s)
    out = pd.DataFrame(rows.values())
    if len(out):
        out["N"] = out["N"].map(lambda s: ",".join(str(n) for n in sorted(s)))
    return out


def cost_report(
    cfg, cores: int = 2, table=None, archived=(), measured=None, resimulated=(), stale=()
) -> str:
    """The text ``snakemake cost`` prints: per scene and in total, and the time on ``cores``;
    with ``archived`` (run names the run archive holds), what is left to run, with
    ``measured`` (their CPU seconds), how the estimate compares with what they took.
    ``resimulated``: archived runs that are simulated all the same (a figure reads
    their trajectories, which the archive does not keep); they count as left to run.
    ``stale``: runs archived as configured but under another model revision
    (fsd.model.revision): how many they are and what running them again costs."""
    again = set(resimulated) & set(archived)
    archived = [n for n in archived if n not in again]
    measured = {k: v for k, v in (measured or {}).items() if k not in again}
    df = config_cost(cfg, table, archived, measured)
    lines = [
        "expected cost (fsd/data/cost/cost_table.csv; one thread per run, CPU time)",
        f"{'scene':<13}{'runs':>6} {'N':<16}{'t_end':>13}{'CPU h':>10}"
        f"{'longest job h':>15}  runtime asked (min)",
    ]
    for _, r in df.iterrows():
        t = f"{r['t_end_min']:g}" + (
            f"-{r['t_end_max']:g}" if r["t_end_max"] != r["t_end_min"] else ""
        )
        short = f"  ({r['short']} jobs asked for less than the estimate)" if r["short"] else ""
        asked = f"{r['runtime_min']:.0f}" + (
            f"-{r['runtime_max']:.0f}" if r["runtime_max"] != r["runtime_min"] else ""
        )
        lines.append(
            f"{r['scene']:<13}{r['runs']:>6} {r['N']:<16}{t:>13}{r['cpu_h']:>10.2f}"
            f"{r['longest_job_h']:>15.2f}  {asked}{short}"
        )
    total = float(df["cpu_h"].sum()) if len(df) else 0.0
    longest = float(df["longest_job_h"].max()) if len(df) else 0.0
    lines.append(f"total: {total:.2f} CPU hours")
    if len(df) and df["archived_runs"].sum():
        done = float(df["archived_cpu_h"].sum())
        per_scene = ", ".join(
            f"{r['scene']} {r['archived_runs']}/{r['runs']}"
            for _, r in df.iterrows()
            if r["archived_runs"]
        )
        lines.append(
            f"in the run archive: {int(df['archived_runs'].sum())} runs ({per_scene}), "
            f"{done:.2f} CPU hours; left to run: {total - done:.2f} CPU hours"
        )
        total -= done
    if again:
        lines.append(
            f"simulated although in the run archive: {len(again)} runs "
            f"({', '.join(sorted(again))}): a figure reads their trajectories, which the "
            "archive does not keep (counted as left to run)"
        )
    if stale:
        from .model.revision import MODEL_REVISION

        st = config_cost(cfg, table, archived=stale)
        lines.append(
            f"stale in the run archive (made under another model revision than "
            f"{MODEL_REVISION}, run again): {len(stale)} runs, "
            f"{float(st['archived_cpu_h'].sum()):.2f} CPU hours of the left to run "
            "(archive_stale=keep restores them instead)"
        )
    if len(df) and df["measured_estimate_h"].sum():
        m, e = float(df["measured_cpu_h"].sum()), float(df["measured_estimate_h"].sum())
        lines.append(
            f"the archived runs with a recorded CPU time took {m:.2f} CPU hours where the "
            f"table estimates {e:.2f} (measured / estimated = {m / e:.2f})"
        )
    if len(df) and (df["threads"] > 1).any():
        lines.append(
            f"core hours reserved (threads x wall time, no gain from threads assumed): "
            f"{float(df['core_h'].sum()):.1f}"
        )
    lines.append(
        f"on {cores} cores (one run per core): at least {max(total / cores, longest):.2f} h "
        "of wall time on an otherwise idle machine (simulations only; the reductions and "
        "figures add about a quarter: 0.4 h of the 1.9 h default run of 2026-12-15)"
    )
    return "\n".join(lines)


def print_cost_report(
    cfg, cores: int = 2, log=None, archived=(), measured=None, resimulated=(), stale=()
) -> str:
    """Print :func:`cost_report` (and write it to ``log``); the ``snakemake cost`` rule.

    Framed by rules of ``=``, so that it stands out of Snakemake's own lines."""
    text = cost_report(
        cfg,
        cores=cores,
        archived=archived,
        measured=measured,
        resimulated=resimulated,
        stale=stale,
    )
    bar = "=" * 78
    print(f"\n{bar}\nEXPECTED COST OF THIS CONFIGURATION\n{bar}\n{text}\n{bar}\n", flush=True)
    if log is not None:
        with open(log, "w") as fh:
            fh.write(text + "\n")
    return text
