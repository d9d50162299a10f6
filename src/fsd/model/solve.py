"""The hydrodynamic model: one entry point for every model level.

``solve`` takes positions, orientations, the box and the imposed shear and
returns the particle velocities relative to the imposed flow, the
hydrodynamic stresslets and the bulk particle stress (physics.md §4, §7).

Model levels:

- ``"none"``: free draining.  Each sphere moves as if alone:
  U - U∞ = U_s + F/(6πηa), Ω - Ω∞ = Ω_s + L/(8πηa³), and its stresslet is the
  isolated-sphere value (20/3)πηa³ (E∞ + E_s) (paper eq:stresslet).
- ``"farfield"`` and ``"fsd"``: the far-field mobility and the full FSD
  saddle-point solve (not in this version).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dynamics.kinematics import imposed_flow, squirmer_kinematics

#: Model levels that this version can solve.
AVAILABLE_MODELS = ("none",)

ROTATIONAL_MOBILITY = 0.75  # 1/(8 pi eta a^3) in units a = 1, 6 pi eta a = 1
STRESSLET_COEFF = 10.0 / 9.0  # (20/3) pi eta a^3


class SolverError(RuntimeError):
    """A hydrodynamic solve that did not converge."""

    def __init__(self, message: str, iterations: int = 0, residual: float = float("nan")):
        super().__init__(message)
        self.iterations = iterations
        self.residual = residual


@dataclass(frozen=True)
class BulkStress:
    """Bulk particle stress Σ_p per unit volume (3x3), split by origin."""

    hydro: np.ndarray  # n <S^H>
    inter: np.ndarray  # -n <x F^ext>

    @property
    def total(self) -> np.ndarray:
        return self.hydro + self.inter


@dataclass(frozen=True)
class Solution:
    U: np.ndarray  # (N,3) velocity relative to U∞(x)
    Omega: np.ndarray  # (N,3) angular velocity relative to Ω∞
    S: np.ndarray  # (N,3,3) hydrodynamic stresslets S^H
    stress: BulkStress
    E_s: np.ndarray  # (N,3,3) squirmer strains used
    iterations: int
    model: str


def check_model(model: str) -> None:
    if model not in ("none", "farfield", "fsd"):
        raise ValueError(f"model must be one of none, farfield, fsd; got {model!r}")
    if model not in AVAILABLE_MODELS:
        raise NotImplementedError(
            f"model {model!r} is not available in this version of fsd "
            f"(available: {', '.join(AVAILABLE_MODELS)})"
        )


def solve(
    positions,
    box,
    *,
    shear_rate: float = 0.0,
    forces=None,
    torques=None,
    orientations=None,
    B1=0.0,
    B2=0.0,
    C1=0.0,
    model: str = "fsd",
    tol: float = 1e-3,
    pair_stress=None,
) -> Solution:
    """Velocities and stresslets of force- and torque-free squirmers.

    ``forces``/``torques`` (N,3) are the external (interparticle) force and
    torque on each particle.  ``pair_stress`` (N,3,3) is each particle's
    interparticle stresslet -1/2 Σ_j r_ij F_ij; it gives the interparticle
    part of the bulk stress (the -n<xF> term in pair form, which is the form
    that is well defined in a periodic box).
    """
    check_model(model)
    x = np.asarray(positions, dtype=np.float64)
    n = x.shape[0]
    p = np.zeros((n, 3)) if orientations is None else np.asarray(orientations, dtype=np.float64)
    F = np.zeros((n, 3)) if forces is None else np.asarray(forces, dtype=np.float64)
    L = np.zeros((n, 3)) if torques is None else np.asarray(torques, dtype=np.float64)
    Us, Os, Es = squirmer_kinematics(p, B1, B2, C1)
    _, _, Einf = imposed_flow(x[:1], shear_rate)

    # free draining (the only level so far)
    U = Us + F
    Omega = Os + ROTATIONAL_MOBILITY * L
    S = STRESSLET_COEFF * (Einf[None] + Es)

    V = box.volume
    inter = np.zeros((3, 3)) if pair_stress is None else np.sum(pair_stress, axis=0) / V
    stress = BulkStress(hydro=S.sum(axis=0) / V, inter=inter)
    return Solution(U=U, Omega=Omega, S=S, stress=stress, E_s=Es, iterations=0, model=model)
