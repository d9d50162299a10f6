"""Peer benchmark: fsd against JFSD (``jfsd`` on PyPI, JAX on CPU), same machine, same run.

Benchmark script (a report, never a test).  It

1. builds a separate virtual environment for JFSD under ``results/bench/peers/venv``
   (unless it exists) and records what was installed and why;
2. generates one configuration per N (``fsd.runs.packing.random_packing``), passes the
   same positions to both codes, and times one step of each, alternating fsd, JFSD, ...;
3. compares the per-particle hydrodynamic stresslets and the bulk relative viscosity;
4. writes ``results/bench/peers.csv`` and ``results/bench/peers.md`` and prints them.

Run from the repository root::

    python bench/peers.py --sizes 1024 --repeats 2

JFSD conventions used below, read from its source (jfsd 0.2.2):

- units (README "lengths in units of a, momenta in units of γa"): a = 1 and the
  drag γ = 6πηa = 1, i.e. η = 1/(6π) as in fsd; the self resistance of its
  preconditioner is 1 (translation) and 4/3 (rotation) = 8πηa³ (``main.wrap_sd``);
- box: positions live in [-L/2, L/2) (``update_positions`` shifts by box @ (1/2,1/2,1/2));
- stresslet output: 5-vector [Sxx, Sxy, Sxz, Syz, Syy] per particle, the tensor being
  [[s0, s1, s2], [s1, s4, s3], [s2, s3, -s0-s4]] (``mobility.generalized_mobility_open``);
  it is the stresslet of step 0, i.e. of the configuration we pass in;
- shear: u∞ = γ̇ y x̂ (``main.update_positions``), as in fsd;
- resistance tables ``files/ResTable*.npy`` are read from the *current directory*; the
  wheel does not ship them, the sdist does (we extract them from the sdist).
"""

from __future__ import annotations

import argparse
import csv
import datetime as _dt
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "results" / "bench"
PEER = OUT / "peers"
VENV = PEER / "venv"
RUN = PEER / "run"  # JFSD's working directory (it loads files/ResTable*.npy from there)
JFSD_VERSION = "0.2.2"
# jfsd 0.2.2 pins jax==0.4.17, whose jaxlib (0.4.14-0.4.17) has no wheel for this Python,
# so pip picks a newer jaxlib and `import jax` fails; jax/jaxlib 0.4.18 make it import.
JAX_FIX = ["jax==0.4.18", "jaxlib==0.4.18"]

# The JFSD side runs in its own interpreter.  Protocol: one JSON request per stdin line,
# one JSON answer per line on the original stdout (JFSD's prints go to stderr).
WORKER = textwrap.dedent(
    r"""
    import json, os, sys, time
    proto = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    import numpy as np
    import jax
    import jfsd.main
    for line in sys.stdin:
        req = json.loads(line)
        x = np.load(req["positions"]).astype(np.float32)
        n = x.shape[0]
        L = req["L"]
        zeros = np.zeros((n, 3), np.float32)
        t0 = time.perf_counter()
        _, stresslet, _, _ = jfsd.main.main(
            req["steps"], 1, req["dt"], L, L, L, n, 0.5, 0.0, 1.0, req["xi"], req["tol"],
            0.0, 0, 0.0, x, 1, 2, 3, 4, 1.0, 0.0, None, True, False, False, zeros, zeros,
            2, 0, 0, 0.0, 0.0,
        )
        t = time.perf_counter() - t0
        np.save(req["out"], np.asarray(stresslet[0], dtype=np.float64))
        proto.write(json.dumps({"time": t}) + "\n")
        proto.flush()
    """
)


def run(cmd, log):
    """Run a command, append its output to ``log``; return (returncode, output)."""
    p = subprocess.run(cmd, capture_output=True, text=True)
    text = f"$ {' '.join(map(str, cmd))}\n{p.stdout}{p.stderr}\n"
    with open(log, "a") as fh:
        fh.write(text)
    return p.returncode, p.stdout + p.stderr


def ensure_venv() -> dict:
    """Create/complete the JFSD venv; return installation facts (or the error)."""
    PEER.mkdir(parents=True, exist_ok=True)
    log = PEER / "install.log"
    py = VENV / "bin" / "python"
    info = {"venv": str(VENV.relative_to(ROOT)), "notes": []}
    if not py.exists():
        log.write_text("")
        rc, out = run([sys.executable, "-m", "venv", str(VENV)], log)
        if rc:
            return {**info, "error": f"venv creation failed: {out[-2000:]}"}
        pip = [str(py), "-m", "pip", "install", "--disable-pip-version-check"]
        rc, out = run(pip + [f"jfsd=={JFSD_VERSION}"], log)
        if rc:
            return {**info, "error": f"pip install jfsd failed: {out[-2000:]}"}
        rc, out = run([str(py), "-c", "import jax"], log)
        info["notes"].append(
            "pip install jfsd==0.2.2 -> `import jax` "
            + ("works" if rc == 0 else f"FAILS: {out.strip().splitlines()[-1]}")
        )
        if rc:
            rc, out = run(pip + JAX_FIX, log)
            if rc:
                return {**info, "error": f"pip install {' '.join(JAX_FIX)} failed: {out[-2000:]}"}
            info["notes"].append(
                "then pip install jax==0.4.18 jaxlib==0.4.18 (jfsd pins jax==0.4.17, whose "
                "jaxlib 0.4.14-0.4.17 has no wheel for this Python; pip warns of the conflict)"
            )
        (PEER / "install.json").write_text(json.dumps(info["notes"]))
    else:
        facts = PEER / "install.json"
        if facts.exists():
            info["notes"] += json.loads(facts.read_text())
        info["notes"].append("(venv built by an earlier run and reused; see install.log)")
    tables = RUN / "files"
    if not (tables / "ResTableVals.npy").exists():
        sd = PEER / "sdist"
        rc, out = run(
            [
                str(py),
                "-m",
                "pip",
                "download",
                f"jfsd=={JFSD_VERSION}",
                "--no-binary",
                ":all:",
                "--no-deps",
                "-d",
                str(sd),
            ],
            log,
        )
        if rc:
            return {**info, "error": f"sdist download failed (tables needed): {out[-2000:]}"}
        tables.mkdir(parents=True, exist_ok=True)
        with tarfile.open(sd / f"jfsd-{JFSD_VERSION}.tar.gz") as tf:
            for name in ("ResTableDist.npy", "ResTableVals.npy"):
                member = tf.getmember(f"jfsd-{JFSD_VERSION}/files/{name}")
                (tables / name).write_bytes(tf.extractfile(member).read())
    info["notes"].append(
        "the jfsd wheel lacks files/ResTable{Dist,Vals}.npy, which main.py loads from the "
        "working directory; they are extracted from the jfsd 0.2.2 sdist (pip download "
        "--no-binary) into results/bench/peers/run/files"
    )
    rc, out = run([str(py), "-m", "pip", "freeze"], log)
    keep = ("jfsd", "jax", "jaxlib", "numpy", "scipy", "jraph")
    info["versions"] = {
        ln.split("==")[0]: ln.split("==")[1]
        for ln in out.splitlines()
        if "==" in ln and ln.split("==")[0].lower() in keep
    }
    rc, out = run([str(py), "-c", "import jfsd.main"], log)
    if rc:
        return {**info, "error": f"import jfsd.main failed: {out.strip()[-2000:]}"}
    return info


class Jfsd:
    """A persistent JFSD interpreter (keeps JAX's compiled functions between calls)."""

    def __init__(self):
        script = PEER / "worker.py"
        script.write_text(WORKER)
        self.err = open(PEER / "jfsd_stderr.log", "w")
        env = dict(os.environ, JAX_PLATFORMS="cpu")
        self.p = subprocess.Popen(
            [str(VENV / "bin" / "python"), str(script)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self.err,
            text=True,
            cwd=RUN,
            env=env,
        )

    def call(self, positions_file, L, steps, out, tol, xi=0.5, dt=1e-3):
        req = dict(
            positions=str(positions_file), L=L, steps=steps, out=str(out), tol=tol, xi=xi, dt=dt
        )
        self.p.stdin.write(json.dumps(req) + "\n")
        self.p.stdin.flush()
        line = self.p.stdout.readline()
        if not line:
            self.err.flush()
            tail = (PEER / "jfsd_stderr.log").read_text()[-3000:]
            raise RuntimeError(f"JFSD worker died:\n{tail}")
        return json.loads(line)["time"]

    def close(self):
        self.p.stdin.close()
        self.p.wait(timeout=60)
        self.err.close()


def jfsd_tensor(s5):
    """JFSD 5-vectors [Sxx, Sxy, Sxz, Syz, Syy] -> (N,3,3) tensors."""
    s0, s1, s2, s3, s4 = s5.T
    return np.stack(
        [np.stack([s0, s1, s2], -1), np.stack([s1, s4, s3], -1), np.stack([s2, s3, -s0 - s4], -1)],
        -2,
    )


def machine():
    cpu = platform.processor()
    try:
        for ln in open("/proc/cpuinfo"):
            if ln.startswith("model name"):
                cpu = ln.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} logical cores, {platform.system()} {platform.release()}"


def fsd_run(n, phi, tol, steps, gap, threads, workdir):
    """Wall time of ``fsd.run`` over ``steps`` Euler steps (Δt = 1e-3, as JFSD's) of
    passive spheres in shear from random_packing(n, φ, seed=1, min_gap=gap), and the
    GMRES iterations of its solves.  A run warm-starts each solve from the last one."""
    import xarray as xr

    from fsd.runs.driver import run

    cfg = dict(
        N=n,
        phi=phi,
        squirmer={"B1": 0.0, "B2": 0.0},
        shear_rate=1.0,
        model="fsd",
        integrator="euler",
        dt=1e-3,
        t_end=steps * 1e-3,
        tolerance=tol,
        seed=1,
        initial={"min_gap": gap},
        output={"frame_every": steps, "series_every": 1, "checkpoint_every": 10**6},
    )
    out = Path(workdir) / "run.nc"
    t0 = time.perf_counter()
    run(cfg, out, force=True, progress=False, threads=threads)
    t = time.perf_counter() - t0
    with xr.open_dataset(out) as ds:
        its = ds["gmres_iterations"].values.astype(int)
        x0 = ds["position"].values[0]
    return t, its, x0


def bench_size(n, phi, tol, repeats, jsteps, jfsd, gap, threads=1):
    from fsd.model.solve import solve
    from fsd.runs.packing import random_packing

    x, _, box = random_packing(n, phi, seed=1, min_gap=gap)
    L = float(box.L[0])
    eta = 1.0 / (6.0 * np.pi)
    xj = box.wrap(x) - 0.5 * L  # JFSD's box is [-L/2, L/2)
    pos = PEER / f"positions_{n}.npy"
    np.save(pos, xj)
    sfile = PEER / f"stresslet_jfsd_{n}.npy"

    def fsd_step():
        t0 = time.perf_counter()
        sol = solve(x, box, shear_rate=1.0, model="fsd", tol=tol, threads=threads)
        return time.perf_counter() - t0, sol

    _, sol = fsd_step()  # warm-up (numba, FFTW plans)
    jfsd.call(pos, L, 1, sfile, tol)  # warm-up (JAX compile)
    work = tempfile.mkdtemp(prefix="peers_run_")
    _, _, x_run = fsd_run(n, phi, tol, 1, gap, threads, work)  # warm-up of the driver
    same_start = bool(np.allclose(box.wrap(x_run), box.wrap(x), rtol=0, atol=1e-12))
    tf, tj, tr = [], [], []
    for _ in range(repeats):
        # the cold step is averaged over as many consecutive solves as JFSD's step
        # is (its (t[1 + k] − t[1]) / k); one call right after a JFSD process
        # varied by ±20 % between repeats
        cold = []
        for _ in range(jsteps):
            t, sol = fsd_step()
            cold.append(t)
        tf.append(statistics.fmean(cold))
        t1 = jfsd.call(pos, L, 1, sfile, tol)
        tk = jfsd.call(pos, L, 1 + jsteps, PEER / "scratch.npy", tol)
        tj.append((tk - t1) / jsteps)
        tj1 = t1
        # a step of an fsd run, measured the way JFSD's is
        r1, _, _ = fsd_run(n, phi, tol, 1, gap, threads, work)
        rk, its, _ = fsd_run(n, phi, tol, 1 + jsteps, gap, threads, work)
        tr.append((rk - r1) / jsteps)
    shutil.rmtree(work, ignore_errors=True)
    Sj = jfsd_tensor(np.load(sfile))
    Sf = sol.S
    rel = float(np.linalg.norm(Sj - Sf) / np.linalg.norm(Sf))
    # fsd's own error at tol: against an untimed fsd solve at tol 1e-5 (same model)
    Sref = solve(x, box, shear_rate=1.0, model="fsd", tol=1e-5).S
    nref = np.linalg.norm(Sref)
    rel_ref_jfsd = float(np.linalg.norm(Sj - Sref) / nref)
    rel_ref_fsd = float(np.linalg.norm(Sf - Sref) / nref)
    V = box.volume
    etaf = 1.0 + Sf[:, 0, 1].sum() / (V * eta)
    etaj = 1.0 + Sj[:, 0, 1].sum() / (V * eta)
    mf, mj, mr = statistics.median(tf), statistics.median(tj), statistics.median(tr)
    return dict(
        N=n,
        phi=phi,
        tol=tol,
        L=L,
        fsd_median_s=mf,
        jfsd_median_s=mj,
        ratio=mj / mf,
        ratios=";".join(f"{b / a:.2f}" for a, b in zip(tf, tj)),
        fsd_run_step_s=mr,
        ratio_run=mj / mr,
        ratios_run=";".join(f"{b / a:.2f}" for a, b in zip(tr, tj)),
        run_iterations=";".join(str(v) for v in its),
        run_same_start=same_start,
        fsd_times=tf,
        jfsd_times=tj,
        jfsd_one_step_call_s=tj1,
        fsd_iterations=sol.iterations,
        stresslet_rel_diff=rel,
        jfsd_vs_fsdref=rel_ref_jfsd,
        fsd_vs_fsdref=rel_ref_fsd,
        eta_r_fsd=float(etaf),
        eta_r_jfsd=float(etaj),
        Sxy_mean_fsd=float(Sf[:, 0, 1].mean()),
        Sxy_mean_jfsd=float(Sj[:, 0, 1].mean()),
    )


def sign_anchor(jfsd, tol):
    """Two far-apart spheres in simple shear: the stresslet a rigid sphere exerts on the
    fluid is +(20/3)πηa³ E∞ = (10/9)(γ̇/2) for S_xy (Batchelor 1970; common.md anchor).
    Returns (JFSD mean S_xy, fsd mean S_xy, isolated-sphere value)."""
    from fsd import Box
    from fsd.model.solve import solve

    L = 24.0
    xj = np.array([[-6.0, -6.0, -6.0], [6.0, 6.0, 6.0]])
    pos = PEER / "positions_anchor.npy"
    np.save(pos, xj)
    out = PEER / "stresslet_jfsd_anchor.npy"
    jfsd.call(pos, L, 1, out, tol)
    sj = jfsd_tensor(np.load(out))[:, 0, 1].mean()
    box = Box((L, L, L), 0.0)
    sf = solve(box.wrap(xj + 0.5 * L), box, shear_rate=1.0, model="fsd", tol=tol).S[:, 0, 1].mean()
    return float(sj), float(sf), 10.0 / 9.0 * 0.5


DIFFERENCES = """\
- Precision: fsd float64 throughout; JFSD float32 (`jax_enable_x64` False; its Ewald
  table is computed in long double and truncated to float32).
- Tolerance meaning: fsd uses `tol` for both the PSE/Ewald truncation and the GMRES
  relative residual. JFSD uses `error_tolerance` for the Ewald real-space cutoff
  sqrt(-ln ε)/ξ and grid/support sizing, but its GMRES tolerance is hard-wired to 1e-5
  (jax.scipy gmres, restart 25) and the inner CG of its preconditioner to 1e-3.
- Ewald splitting: JFSD ξ = 0.5 (its config default, passed here); fsd chooses ξ itself.
- Far field: both are the FTS (force, torque, stresslet) grand mobility with spectral Ewald
  (Fiore & Swan 2019 style); no other far-field level is used.
- Lubrication cutoff: fsd r_lub = 4 (pairs with s < 4); JFSD nl_lub cutoff 3.99.
  Minimum gap: fsd saturates lubrication at h_min = 1e-3; JFSD tabulates from
  h = 1e-4 (ResTable_min).
- Resistance tables: fsd's own two-sphere tables (src/fsd/data/two_sphere_resistance);
  JFSD's ResTableDist/ResTableVals.npy (from the sdist), log-spaced, dr = 0.004305.
- Preconditioner: fsd right-preconditions with the isolated-sphere mobility plus the
  long-wave modes of the periodic Stokeslet, and an incomplete Cholesky of
  R_lub,FU(s < 2.1) + Σ D⁻¹ Σᵀ (``fsd.model.saddle``); JFSD solves the same kind of
  sparse R_FU(s < 2.1) + diag(1, 4/3) system with an inner CG (tol 1e-3) at every apply.
- Interparticle forces: none in the fsd cold step. JFSD always adds a stiff hard-sphere repulsion for
  centre distances < 2.002 (k = 2500.84/Δt); the packing uses a minimum gap so that it is
  exactly zero here, and interaction_strength = 0, friction_coefficient = 0.
- Threads: JFSD/XLA uses all cores (its default); fsd `solve` uses ``--threads`` (default:
  all cores) for FFTW and its numba kernels, one BLAS thread.
- A JFSD step rebuilds its neighbour lists and preconditioner matrix, solves from zero
  (its `main` passes no initial guess to `solve_linear_system`) and moves the particles.
  An fsd run step does the same work (repulsion, operators, one solve, stresslets, the
  move) but starts GMRES from the previous step's solution; the cold step is operator
  construction + one solve from zero, the cost of the first step of a run.
- Interparticle forces in the run step: fsd's default pair repulsion F0 exp(−κh)
  (F0 = 10, κ = 100, off beyond h = 0.1) acts, as in every fsd run; at the packing's gaps
  (≥ 0.01) it is at most 3.7. The cold step has no forces.
"""


def write_report(rows, info, args):
    OUT.mkdir(parents=True, exist_ok=True)
    keys = [
        "N",
        "phi",
        "tol",
        "L",
        "fsd_median_s",
        "jfsd_median_s",
        "ratio",
        "ratios",
        "fsd_run_step_s",
        "ratio_run",
        "ratios_run",
        "run_iterations",
        "run_same_start",
        "fsd_iterations",
        "stresslet_rel_diff",
        "jfsd_vs_fsdref",
        "fsd_vs_fsdref",
        "eta_r_fsd",
        "eta_r_jfsd",
        "Sxy_mean_fsd",
        "Sxy_mean_jfsd",
    ]
    with open(OUT / "peers.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            if "error" not in r:
                w.writerow(r)
    import fsd

    now = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    md = [
        "# Peers: fsd against JFSD on the same machine, in the same run",
        "",
        f"- Date: {now}",
        f"- Machine: {machine()} (shared with other jobs; timings alternate the codes)",
        f"- fsd {getattr(fsd, '__version__', '?')}, numpy {np.__version__}, "
        f"Python {platform.python_version()}, NUMBA_NUM_THREADS="
        f"{os.environ.get('NUMBA_NUM_THREADS', 'default')}",
        f"- JFSD venv: `{info.get('venv')}`; versions: {info.get('versions', {})}",
    ]
    md += [f"- Install: {n}" for n in info.get("notes", [])]
    md += [
        f"- Command: `python bench/peers.py {' '.join(sys.argv[1:])}`",
        f"- Problem: passive spheres, simple shear γ̇ = 1, φ = {args.phi}, ε = {args.tol}, "
        f"T = 0, random_packing(N, φ, seed=1, min_gap={args.gap}); JFSD step = "
        f"(t[1+{args.jfsd_steps} steps] − t[1 step]) / {args.jfsd_steps}; fsd cold step = "
        f"operators + one solve from zero, the mean of {args.jfsd_steps} consecutive ones; "
        "fsd run step = the same difference of two "
        "`fsd.run` calls (Euler, Δt = 1e-3, as JFSD's; each solve warm-started from the "
        "previous one). One warm-up each, medians over repeats.",
        "",
    ]
    if "error" in info:
        md += ["## JFSD could not be installed or run", "", "```", info["error"], "```", ""]
    md += [
        "| N | JFSD step [s] | fsd run step [s] | ratio (run step) | per-repeat |"
        " GMRES its in the run | fsd cold step [s] | ratio (cold step) | per-repeat |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "error" in r:
            md.append(f"| {r['N']} | error: {r['error']} | | | | | | | |")
            continue
        md.append(
            f"| {r['N']} | {r['jfsd_median_s']:.3f} | {r['fsd_run_step_s']:.3f} | "
            f"**{r['ratio_run']:.1f}** | {r['ratios_run']} | {r['run_iterations']} | "
            f"{r['fsd_median_s']:.3f} | **{r['ratio']:.1f}** | {r['ratios']} |"
        )
    md += [
        "",
        "| N | ‖S_J − S_f‖/‖S_f‖ | JFSD vs fsd(1e-5) | fsd vs fsd(1e-5) | η_r fsd | η_r JFSD |"
        " run starts from the same packing |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "error" not in r:
            md.append(
                f"| {r['N']} | {r['stresslet_rel_diff']:.2e} | {r['jfsd_vs_fsdref']:.2e} | "
                f"{r['fsd_vs_fsdref']:.2e} | {r['eta_r_fsd']:.4f} | {r['eta_r_jfsd']:.4f} | "
                f"{'yes' if r['run_same_start'] else 'NO'} |"
            )
    ok = [r for r in rows if "error" not in r]
    md += ["", "## Target", ""]
    for r in ok:
        for key, what in (("ratio_run", "a step of a run"), ("ratio", "a cold step")):
            met = "met" if r[key] >= 20 else f"NOT met (reached {r[key]:.1f}x)"
            md.append(f"- N = {r['N']}: fsd ≥ 20× faster than JFSD, {what}: {met}.")
        agree = "yes" if r["jfsd_vs_fsdref"] <= 2 * args.tol else "NO"
        md.append(
            f"- N = {r['N']}: stresslets agree to within ~ε (≤ 2ε against the fsd tol-1e-5 "
            f"solve): {agree}; JFSD {r['jfsd_vs_fsdref']:.2e}, fsd at ε "
            f"{r['fsd_vs_fsdref']:.2e}."
        )
    md += [
        "",
        "## Stresslet conversion",
        "",
        "JFSD's units equal fsd's (a = 1, 6πηa = 1), so no scaling; its 5-vector is unpacked",
        "as [[Sxx,Sxy,Sxz],[Sxy,Syy,Syz],[Sxz,Syz,−Sxx−Syy]] and compared as is with fsd's",
        "S^H (stresslet exerted on the fluid, positive for a rigid sphere in strain). η_r =",
        "1 + ΣS_xy/(V η γ̇) from each code's own stresslets.",
        "",
        "Sign anchor (two spheres 20.8 apart in a 24³ box, simple shear γ̇ = 1): the",
        "isolated-sphere stresslet on the fluid is S_xy = (10/9)(1/2) = 0.5556.",
        (
            "JFSD gives mean S_xy = {:.4f}, fsd {:.4f} (reference {:.4f}).".format(*info["anchor"])
            if "anchor" in info
            else f"Anchor run failed: {info.get('anchor_error', 'not run')}"
        ),
        "",
        "## What differs between the two computations",
        "",
        DIFFERENCES,
    ]
    text = "\n".join(md) + "\n"
    (OUT / "peers.md").write_text(text)
    print((OUT / "peers.csv").read_text())
    print(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1024", help="comma-separated N (e.g. 256,1024,4096)")
    ap.add_argument("--phi", type=float, default=0.3)
    ap.add_argument("--tol", type=float, default=1e-3)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--jfsd-steps", type=int, default=5, help="extra JFSD steps per timing")
    ap.add_argument(
        "--threads", type=int, default=os.cpu_count() or 1,
        help="fsd threads (FFTW and numba); JFSD's XLA uses every core",
    )  # fmt: skip
    ap.add_argument(
        "--gap",
        type=float,
        default=0.01,
        help="min surface gap: keeps JFSD's r<2.002 hard-sphere force at zero",
    )
    args = ap.parse_args()
    info = ensure_venv()
    rows = []
    if "error" not in info:
        jfsd = Jfsd()
        try:
            try:
                info["anchor"] = sign_anchor(jfsd, args.tol)
            except Exception as exc:
                info["anchor_error"] = f"{type(exc).__name__}: {exc}"[-1500:]
                if jfsd.p.poll() is not None:
                    jfsd = Jfsd()
            for n in [int(s) for s in args.sizes.split(",")]:
                try:
                    rows.append(
                        bench_size(
                            n,
                            args.phi,
                            args.tol,
                            args.repeats,
                            args.jfsd_steps,
                            jfsd,
                            args.gap,
                            threads=args.threads,
                        )  # fmt: skip
                    )
                except Exception as exc:  # report, do not hide
                    rows.append({"N": n, "error": f"{type(exc).__name__}: {exc}"[-1500:]})
                    if jfsd.p.poll() is not None:
                        jfsd = Jfsd()
        finally:
            jfsd.close()
    write_report(rows, info, args)


if __name__ == "__main__":
    main()
