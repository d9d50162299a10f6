"""Random, isotropic, non-overlapping initial packings of unit spheres.

Method: N centres uniform in the (possibly sheared) periodic cell, then the
soft harmonic overlap energy Σ ½ (D_t − r)² over pairs closer than
D_t = (2 + gap)(1 + ε) is minimised with FIRE (``fsd.kernels.overlap``) on a
Verlet neighbour list from ``Box.pairs``.  Below random close packing
(φ_J ≈ 0.64 for soft spheres, O'Hern et al., Phys. Rev. E 68, 011306 (2003))
a quench from a random start reaches zero overlap energy, giving a
disordered hard-sphere configuration; random sequential addition instead
jams near φ ≈ 0.38 (Widom 1966; Torquato et al., PRE 74, 061308 (2006)).
The quench stops once every pair is at least (2 + gap)(1 + ε/2) apart, which
is then re-checked exactly with ``Box.pairs``, so the smallest gap is about
ε(2 + gap)/2 above the requested one.  The result is not an equilibrium
hard-sphere fluid: at φ = 0.45 it has fewer close pairs than one (0.1
neighbours within a gap of 0.02 against 0.5 from the Carnahan–Starling
contact value g(2) = (1 − φ/2)/(1 − φ)³).

Orientations are normalised Gaussian vectors, uniform on the unit sphere
(Muller, Comm. ACM 2, 19 (1959)).  With ``orientations="balanced"`` they come
in sets of eight: one uniform random p, its turns by 90°, 180° and 270° about
the vorticity axis z, and the negatives of those four.  Each set has zero
mean, zero ⟨p_x p_y⟩, ⟨p_x p_z⟩, ⟨p_y p_z⟩ and ⟨p_x²⟩ = ⟨p_y²⟩, so the
suspension starts with exactly no polar order and no shear-plane nematic
order (only ⟨p_z²⟩ − 1/3 is left to chance).  A rigid rotation about z (the
imposed vorticity) keeps these moments zero, so any ⟨p_x p_y⟩ that appears
later comes from the interactions, not from the initial draw; with N = 128
random orientations the draw alone gives |⟨p_x p_y⟩| ~ 0.02, which a weak
shear turns only slowly.  The sets are a variance reduction (antithetic
variates, e.g. Glasserman, *Monte Carlo Methods in Financial Engineering*,
2003, §4.2): each member is still uniform on the sphere.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from ..box import Box
from ..kernels import overlap as _ov

PHI_MAX = 0.55
_INFLATE = 1e-2  # ε: relative inflation of the quench diameter
_SKIN = 0.5  # Verlet skin (radius units)
_MAX_MOVE = 0.1  # cap on a single FIRE displacement
_DT0 = 0.1  # FIRE time steps, unit mass and unit spring constant
_DT_MAX = 0.5
_RESTART_SWEEPS = 2_000  # restart a quench not converged after this many FIRE steps
ORIENTATIONS = ("random", "balanced")
BALANCED_SET = 8  # members of one balanced orientation set


def _sphere_volume_fraction(N: int, box: Box, radius: float = 1.0) -> float:
    return N * 4.0 * math.pi / 3.0 * radius**3 / box.volume


def _unit_vectors(rng: np.random.Generator, n: int) -> np.ndarray:
    p = rng.standard_normal((n, 3))
    norm = np.linalg.norm(p, axis=1)
    while np.any(norm == 0.0):  # probability zero; keeps the unit norm guaranteed
        bad = norm == 0.0
        p[bad] = rng.standard_normal((int(bad.sum()), 3))
        norm = np.linalg.norm(p, axis=1)
    return p / norm[:, None]


def balanced_orientations(seeds: np.ndarray) -> np.ndarray:
    """Sets of eight unit vectors from (n, 3) unit vectors: turns about z and negatives.

    Row 8k + m is set k's member m: m = 0..3 are ``seeds[k]`` turned by m·90°
    about z, m = 4..7 their negatives.
    """
    q = np.asarray(seeds, dtype=np.float64)
    px, py, pz = q[:, 0], q[:, 1], q[:, 2]
    turns = [
        np.stack([px, py, pz], axis=1),
        np.stack([-py, px, pz], axis=1),
        np.stack([-px, -py, pz], axis=1),
        np.stack([py, -px, pz], axis=1),
    ]
    four = np.stack(turns, axis=1)  # (n, 4, 3)
    return np.concatenate([four, -four], axis=1).reshape(-1, 3)


def _validate(N, phi, seed, min_gap, box, max_sweeps):
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)):
        raise ValueError(f"random_packing: N must be an integer, got {N!r}")
    if N < 1:
        raise ValueError(f"random_packing: N must be >= 1, got {N}")
    try:
        phi = float(phi)
        min_gap = float(min_gap)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"random_packing: phi and min_gap must be numbers ({exc})") from None
    if not (0.0 < phi <= PHI_MAX):
        raise ValueError(f"random_packing: phi must be in (0, {PHI_MAX}], got {phi}")
    if not math.isfinite(min_gap) or min_gap < 0.0:
        raise ValueError(f"random_packing: min_gap must be a finite number >= 0, got {min_gap}")
    phi_eff = phi * (1.0 + 0.5 * min_gap) ** 3
    if phi_eff > PHI_MAX:
        raise ValueError(
            f"random_packing: phi = {phi} with min_gap = {min_gap} is an effective volume "
            f"fraction phi*(1 + gap/2)^3 = {phi_eff:.4g} above {PHI_MAX}; lower phi or min_gap"
        )
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"random_packing: seed must be an integer, got {seed!r}")
    if isinstance(max_sweeps, bool) or not isinstance(max_sweeps, (int, np.integer)):
        raise ValueError(f"random_packing: max_sweeps must be an integer, got {max_sweeps!r}")
    if max_sweeps < 1:
        raise ValueError(f"random_packing: max_sweeps must be >= 1, got {max_sweeps}")
    if box is None:
        box = Box.cubic(int(N), phi)
    elif not isinstance(box, Box):
        raise ValueError(f"random_packing: box must be an fsd.Box or None, got {box!r}")
    else:
        box_phi = _sphere_volume_fraction(int(N), box)
        if abs(box_phi - phi) > 1e-9 * phi:
            raise ValueError(
                f"random_packing: the box holds N = {N} unit spheres at phi = {box_phi:.6g}, "
                f"not the requested phi = {phi}"
            )
    diam = 2.0 + min_gap
    if np.min(box.widths) <= diam * (1.0 + _INFLATE):
        raise ValueError(
            f"random_packing: box widths {box.widths.tolist()} are too small for spheres of "
            f"diameter 2 + min_gap = {diam} to miss their own periodic images"
        )
    return int(N), phi, min_gap, box


def random_packing(
    N: int,
    phi: float,
    *,
    seed: int,
    min_gap: float = 0.0,
    box: Box | None = None,
    max_sweeps: int = 20_000,
    orientations: str = "random",
    progress: bool = False,
) -> tuple[np.ndarray, np.ndarray, Box]:
    """positions (N,3) wrapped into the box, orientations (N,3) unit vectors, box.

    Every pair image ends at centre distance >= 2 + min_gap.  ``box`` defaults
    to ``Box.cubic(N, phi)``; a given box must hold N unit spheres at ``phi``.
    ``max_sweeps`` bounds the total FIRE steps (each moves every particle
    once; a quench typically needs 100–200); a quench still overlapping after
    2000 restarts from new random centres.  ``orientations`` is "random"
    (independent, uniform) or "balanced" (sets of eight, module docstring;
    N must be a multiple of 8).  RuntimeError if the packing is not
    overlap-free within the budget.  The same seed
    gives bitwise identical output.
    """
    N, phi, min_gap, box = _validate(N, phi, seed, min_gap, box, max_sweeps)
    if orientations not in ORIENTATIONS:
        raise ValueError(
            f"random_packing: orientations must be one of {ORIENTATIONS}, got {orientations!r}"
        )
    if orientations == "balanced" and N % BALANCED_SET:
        raise ValueError(
            f"random_packing: orientations='balanced' needs N divisible by {BALANCED_SET}, "
            f"got N = {N}"
        )
    rng = np.random.default_rng(seed)
    H = box.lattice
    x = box.wrap(rng.random((N, 3)) @ H.T)
    if orientations == "random":
        p = _unit_vectors(rng, N)
    else:
        p = balanced_orientations(_unit_vectors(rng, N // BALANCED_SET))

    diam = 2.0 + min_gap
    quench = diam * (1.0 + _INFLATE)
    stop = diam * (1.0 + 0.5 * _INFLATE)
    sweeps = 0
    attempts = 0
    rebuilds = 0
    t0 = time.perf_counter()
    last_report = t0
    while True:
        # one quench from uniform random centres; a stalled quench (a locally jammed state,
        # seen only for tiny periodic systems) restarts from fresh centres of the same stream
        if attempts > 0:
            x = box.wrap(rng.random((N, 3)) @ H.T)
        attempts += 1
        v = np.zeros_like(x)
        state = np.array([_DT0, _ov.ALPHA0, 0.0, _DT_MAX])
        budget = min(max_sweeps - sweeps, _RESTART_SWEEPS)
        used = 0
        status = 2
        while used < budget:
            x = box.wrap(x)
            pl = box.pairs(x, quench + _SKIN)
            shift = np.ascontiguousarray(pl.image.astype(np.float64) @ H.T)
            ptr, nbr, sh = _ov.csr_neighbours(N, pl.i, pl.j, shift)
            rebuilds += 1
            steps, status = _ov.fire_relax(
                x,
                v,
                x.copy(),
                ptr,
                nbr,
                sh,
                quench,
                stop,
                0.5 * _SKIN,
                _MAX_MOVE,
                state,
                budget - used,
            )
            used += int(steps)
            if progress and (status == 0 or time.perf_counter() - last_report > 1.0):
                last_report = time.perf_counter()
                print(
                    f"random_packing: N={N} phi={phi:.4g} attempt={attempts} "
                    f"sweeps={sweeps + used} rebuilds={rebuilds} "
                    f"min gap={_smallest_gap(x, box, quench + _SKIN):.4g} "
                    f"t={last_report - t0:.1f}s",
                    file=sys.stderr,
                )
            if status == 0:
                break
        sweeps += used
        x = box.wrap(x)
        close = box.pairs(x, diam)
        if len(close) == 0:
            return x, p, box
        if status == 0:
            raise RuntimeError(
                f"random_packing: internal error: quench converged but {len(close)} pair images "
                f"are closer than {diam} (smallest {close.r.min():.17g})"
            )
        if sweeps >= max_sweeps:
            raise RuntimeError(
                f"random_packing: N={N} phi={phi} min_gap={min_gap}: {len(close)} pair images "
                f"still closer than 2 + min_gap = {diam} after max_sweeps={max_sweeps} FIRE "
                f"steps in {attempts} attempt(s) (smallest distance {close.r.min():.6g}); "
                f"very small periodic systems may jam or have no packing at this phi"
            )


def min_gap(positions, box: Box, cutoff: float | None = None) -> float:
    """Smallest surface gap r − 2 over all pair images (including own images).

    With ``cutoff`` given, only pair images closer than it are searched and
    ``inf`` is returned if there are none.  With ``cutoff=None`` the search
    radius starts at 3 and doubles until a pair image is found.
    """
    x = np.atleast_2d(np.asarray(positions, dtype=np.float64))
    if cutoff is not None:
        pl = box.pairs(x, cutoff)
        return float(pl.r.min()) - 2.0 if len(pl) else math.inf
    c = 3.0
    while True:  # terminates: every particle has its own images at lattice distances
        pl = box.pairs(x, c)
        if len(pl):
            return float(pl.r.min()) - 2.0
        c *= 2.0


_smallest_gap = min_gap  # random_packing's min_gap argument shadows the name
