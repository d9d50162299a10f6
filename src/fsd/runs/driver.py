"""One simulation from a validated configuration to a netCDF trajectory.

Durability: while a run is in progress, its output lives in a directory
``<out>.parts/`` beside the final file.  Every ``checkpoint_every`` steps the
frames and samples recorded since the last checkpoint are written as one
segment file, and then the checkpoint (state and random-generator state).
Both are written under temporary names and renamed, so a run killed at any
moment (even by SIGKILL) resumes from its last checkpoint and produces
bitwise the same arrays as an uninterrupted run.  When the run ends, the
segments are assembled into ``<out>`` (again under a temporary name, then
renamed) and the parts directory is removed.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import __version__
from ..box import Box
from ..dynamics.forces import repulsion
from ..dynamics.integrators import euler_maruyama, rotational_noise
from ..dynamics.kinematics import imposed_flow
from ..model.solve import SolverError, check_model, solve
from ..tensors import to_pairs
from . import trajectory
from .config import ConfigError, RunConfig, dump_config, load_config, validate

ETA = 1.0 / (6.0 * math.pi)
IMPLEMENTED_INTEGRATORS = ("euler",)


class RunError(RuntimeError):
    """A run stopped by a NaN, an overlap or a failed solve."""

    def __init__(self, step: int, time: float, cause: str, particles=(), checkpoint=None):
        self.step = step
        self.time = time
        self.cause = cause
        self.particles = tuple(int(p) for p in particles)
        self.checkpoint = checkpoint
        where = f"run stopped at step {step} (t = {time:.6g}): {cause}"
        if self.particles:
            shown = ", ".join(map(str, self.particles[:10]))
            more = f" and {len(self.particles) - 10} more" if len(self.particles) > 10 else ""
            where += f"; particles {shown}{more}"
        if checkpoint is not None:
            where += f". The last checkpoint is kept in {checkpoint}"
        super().__init__(where)


@dataclass
class State:
    step: int
    x: np.ndarray  # wrapped positions
    xu: np.ndarray  # unwrapped lab-frame positions
    p: np.ndarray  # orientations
    tilt: float
    rng: np.random.Generator


def git_revision() -> str:
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "-C", str(here), "describe", "--always", "--dirty", "--abbrev=12"],
            capture_output=True,
            text=True,
            timeout=5,
        )
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _atomic_savez(path: Path, **arrays) -> None:
    tmp = path.with_name("." + path.name + ".tmp")  # never matches segment_*.npz
    with open(tmp, "wb") as f:
        np.savez(f, **arrays)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class Simulation:
    """The step loop of one run; ``run()`` is the public entry point."""

    def __init__(self, cfg: RunConfig, box: Box, threads: int = 1):
        self.cfg = cfg
        self.L = box.L.copy()
        self.threads = int(threads)
        # the last saddle-point solution: the warm start of the next solve; it
        # is part of the checkpoint, so a resumed run repeats the same iterates
        self.guess = None
        s = cfg.squirmer
        self.d_r = s.rotational_diffusivity
        self.gap_cut = cfg.repulsion.gap_cutoff

    def box(self, state: State) -> Box:
        return Box(self.L, state.tilt)

    def evaluate(self, state: State):
        """Velocities, stresslets and scalars of one state."""
        cfg = self.cfg
        box = self.box(state)
        pf = repulsion(state.x, box, cfg.repulsion.F0, cfg.repulsion.kappa, self.gap_cut)
        t = state.step * cfg.dt
        if pf.min_gap < -cfg.max_overlap:
            raise RunError(
                state.step,
                t,
                f"overlap: surface gap {pf.min_gap:.4g} is below -max_overlap = "
                f"{-cfg.max_overlap:g}",
                pf.closest,
            )
        s = cfg.squirmer
        try:
            sol = solve(
                state.x,
                box,
                shear_rate=cfg.shear_rate,
                forces=pf.force,
                orientations=state.p,
                B1=s.B1,
                B2=s.B2,
                C1=s.C1,
                model=cfg.model,
                tol=cfg.tolerance,
                pair_stress=pf.virial,
                guess=self.guess,
                threads=self.threads,
            )
        except SolverError as err:
            raise RunError(
                state.step,
                t,
                f"hydrodynamic solve failed after {err.iterations} iterations "
                f"(residual {err.residual:.3g}): {err}",
            ) from err
        self.guess = sol.raw
        Uinf, Oinf, _ = imposed_flow(state.x, cfg.shear_rate)
        U = Uinf + sol.U
        Omega = Oinf[None, :] + sol.Omega
        bad = ~(np.isfinite(U).all(axis=1) & np.isfinite(Omega).all(axis=1))
        if bad.any():
            raise RunError(state.step, t, "non-finite velocity (NaN or inf)", np.nonzero(bad)[0])
        total = sol.stress.total
        gd = cfg.shear_rate
        V = box.volume
        phi_int = float(np.einsum("nij,nij->", sol.S + pf.virial, sol.E_s)) / V
        phi_ext = ETA * gd * gd + total[0, 1] * gd
        return {
            "U": U,
            "Omega": Omega,
            "S": sol.S,
            "virial": pf.virial,
            "stress_hydro": to_pairs(sol.stress.hydro),
            "stress_inter": to_pairs(sol.stress.inter),
            "Phi_int": phi_int,
            "Phi_ext": phi_ext,
            "gmres_iterations": sol.iterations,
            "min_gap": pf.min_gap,
        }

    def advance(self, state: State, ev) -> State:
        cfg = self.cfg
        dt = cfg.dt
        noise = rotational_noise(state.rng, state.x.shape[0], self.d_r, dt)
        x, xu, p = euler_maruyama(state.x, state.xu, state.p, ev["U"], ev["Omega"], noise, dt)
        new_box = Box(self.L, state.tilt + cfg.shear_rate * dt)  # δ advances at γ̇
        x = new_box.wrap(x)
        bad = ~np.isfinite(x).all(axis=1)
        if bad.any():
            raise RunError(
                state.step + 1, (state.step + 1) * dt, "non-finite position", np.nonzero(bad)[0]
            )
        return State(state.step + 1, x, xu, p, new_box.tilt, state.rng)


def _empty_buffer():
    return {k: [] for k in (*trajectory.FRAME_VARS, *trajectory.SERIES_VARS)}


def _buffer_arrays(buf, n):
    out = {}
    for name, (dims, _) in {**trajectory.FRAME_VARS, **trajectory.SERIES_VARS}.items():
        vals = buf[name]
        if vals:
            out[name] = np.asarray(vals)
        else:
            shape = (0,) + tuple({"particle": n, "spatial": 3, "pair": 6}[d] for d in dims[1:])
            out[name] = np.zeros(shape, dtype=np.int64 if name.endswith("step") else np.float64)
    return out


def default_output(config_path) -> Path:
    return Path("results") / "runs" / (Path(config_path).stem + ".nc")


def run(
    config, out=None, *, resume: bool = False, force: bool = False, threads=None, progress=None
):
    """Run one simulation; return the path of the complete trajectory.

    ``config`` is a RunConfig, a mapping or a YAML path.  Every check that can
    fail (configuration, model level, output location) runs before any file
    is written.  With ``resume=True`` an interrupted run continues from its
    last checkpoint; ``force=True`` discards earlier output.
    """
    if isinstance(config, (str, os.PathLike)):
        if out is None:
            out = default_output(config)
        cfg = load_config(config)
    else:
        cfg = validate(config)
    if out is None:
        raise ConfigError("run: give an output path (out=...)")
    out = Path(out)
    try:
        check_model(cfg.model)
    except (NotImplementedError, ValueError) as err:
        raise ConfigError(f"model: {err}") from None
    if cfg.integrator not in IMPLEMENTED_INTEGRATORS:
        raise ConfigError(
            f"integrator {cfg.integrator!r} is not available in this version "
            f"(available: {', '.join(IMPLEMENTED_INTEGRATORS)})"
        )
    parts = out.with_name(out.name + ".parts")
    if force:
        if parts.exists():
            shutil.rmtree(parts)
        if out.exists():
            out.unlink()
    elif out.exists() and not resume:
        raise FileExistsError(f"{out} exists; pass --force to overwrite it")
    elif parts.exists() and not resume:
        raise FileExistsError(
            f"an interrupted run is in {parts}; pass --resume to continue it or --force to discard it"
        )
    if resume and out.exists() and not parts.exists():
        return out  # already complete
    if threads is not None:
        import numba

        numba.set_num_threads(int(threads))
    return _Runner(cfg, out, parts, progress, 1 if threads is None else int(threads)).execute(
        resume
    )


class _Runner:
    def __init__(self, cfg: RunConfig, out: Path, parts: Path, progress, threads: int = 1):
        self.cfg = cfg
        self.threads = threads
        self.out = out
        self.parts = parts
        self.progress = sys.stderr.isatty() if progress is None else bool(progress)
        self.ckpt = parts / "checkpoint.npz"

    def _initial(self) -> tuple[State, Box]:
        from .packing import random_packing

        cfg = self.cfg
        x, p, box = random_packing(cfg.N, cfg.phi, seed=cfg.seed, min_gap=cfg.initial.min_gap)
        rng = np.random.default_rng([cfg.seed, 2])
        return State(0, box.wrap(x), x.copy(), p, box.tilt, rng), box

    def _save_checkpoint(self, state: State, n_segments: int, complete: bool = False) -> None:
        _atomic_savez(
            self.ckpt,
            step=np.int64(state.step),
            x=state.x,
            xu=state.xu,
            p=state.p,
            tilt=np.float64(state.tilt),
            L=np.asarray(self.sim.L),
            rng=np.array(json.dumps(state.rng.bit_generator.state)),
            guess=np.zeros(0) if self.sim.guess is None else self.sim.guess,
            n_segments=np.int64(n_segments),
            complete=np.bool_(complete),
            config=np.array(dump_config(self.cfg)),
        )

    def _load_checkpoint(self):
        with np.load(self.ckpt) as z:
            saved = str(z["config"])
            if saved != dump_config(self.cfg):
                raise ConfigError(
                    f"the configuration differs from the one the checkpoint in {self.parts} was "
                    "made with; rerun with the same configuration, or pass --force to start over"
                )
            rng = np.random.default_rng()
            rng.bit_generator.state = json.loads(str(z["rng"]))
            state = State(
                int(z["step"]), z["x"].copy(), z["xu"].copy(), z["p"].copy(), float(z["tilt"]), rng
            )
            box = Box(z["L"], state.tilt)
            guess = z["guess"].copy() if z["guess"].size else None
            return state, box, int(z["n_segments"]), bool(z["complete"]), guess

    def _segment(self, k: int) -> Path:
        return self.parts / f"segment_{k:06d}.npz"

    def execute(self, resume: bool) -> Path:
        complete = False
        if resume and self.ckpt.exists():
            state, box, n_seg, complete, guess = self._load_checkpoint()
            for stale in self.parts.glob(".*.tmp"):
                stale.unlink()  # a write that was interrupted
            for seg in self.parts.glob("segment_*.npz"):
                if int(seg.stem.split("_")[1]) >= n_seg:
                    seg.unlink()  # written after the checkpoint: redone below
            self.sim = Simulation(self.cfg, box, self.threads)
            self.sim.guess = guess
        else:
            state, box = self._initial()  # may raise before anything is written
            if self.parts.exists():
                shutil.rmtree(self.parts)
            self.out.parent.mkdir(parents=True, exist_ok=True)
            self.parts.mkdir()
            n_seg = 0
            self.sim = Simulation(self.cfg, box, self.threads)
            self._save_checkpoint(state, n_seg)
        if not complete:
            n_seg = self._loop(state, n_seg, self.cfg.n_steps)
        return self._assemble(n_seg)

    def _loop(self, state: State, n_seg: int, n_steps: int) -> int:
        from tqdm import tqdm

        cfg = self.cfg
        o = cfg.output
        buf = _empty_buffer()
        n = cfg.N
        bar = tqdm(total=n_steps, initial=state.step, disable=not self.progress, unit="step")
        try:
            while True:
                try:
                    ev = self.sim.evaluate(state)
                except RunError as err:
                    raise RunError(
                        err.step, err.time, err.cause, err.particles, self.ckpt
                    ) from None
                k = state.step
                t = k * cfg.dt
                if k % o.series_every == 0 or k == n_steps:
                    buf["sample_time"].append(t)
                    buf["sample_step"].append(k)
                    for name in ("stress_hydro", "stress_inter", "Phi_int", "Phi_ext"):
                        buf[name].append(ev[name])
                    buf["gmres_iterations"].append(ev["gmres_iterations"])
                    buf["dt"].append(cfg.dt)
                    buf["min_gap"].append(ev["min_gap"])
                if k % o.frame_every == 0 or k == n_steps:
                    buf["time"].append(t)
                    buf["step"].append(k)
                    buf["strain"].append(cfg.shear_rate * t)
                    buf["tilt"].append(state.tilt)
                    buf["position"].append(state.x)
                    buf["unwrapped_position"].append(state.xu)
                    buf["orientation"].append(state.p)
                    buf["stresslet_hydro"].append(to_pairs(ev["S"]))
                    buf["stresslet_inter"].append(to_pairs(ev["virial"]))
                if k == n_steps:
                    _atomic_savez(self._segment(n_seg), **_buffer_arrays(buf, n))
                    n_seg += 1
                    self._save_checkpoint(state, n_seg, complete=True)
                    return n_seg
                try:
                    state = self.sim.advance(state, ev)
                except RunError as err:
                    raise RunError(
                        err.step, err.time, err.cause, err.particles, self.ckpt
                    ) from None
                bar.update(1)
                if state.step % o.checkpoint_every == 0:
                    _atomic_savez(self._segment(n_seg), **_buffer_arrays(buf, n))
                    n_seg += 1
                    self._save_checkpoint(state, n_seg)
                    buf = _empty_buffer()
        finally:
            bar.close()

    def _assemble(self, n_seg: int) -> Path:
        cfg = self.cfg
        attrs = dict(cfg.flat())
        attrs.update(
            box_L=[float(v) for v in self.sim.L],
            fsd_version=__version__,
            git_revision=git_revision(),
            units=trajectory.UNITS,
            conventions=trajectory.CONVENTIONS,
            config=dump_config(cfg),
        )

        def chunks():
            for k in range(n_seg):
                with np.load(self._segment(k)) as z:
                    yield {name: z[name] for name in z.files}

        trajectory.write_trajectory(self.out, cfg.N, attrs, chunks())
        shutil.rmtree(self.parts)
        return self.out
