"""Imposed shear flow and squirmer kinematics (physics.md §2-3, paper eq:Es)."""

import numpy as np


def imposed_flow(positions, shear_rate: float):
    """U∞(x) = γ̇ y e_x, Ω∞ = -(γ̇/2) e_z, E∞ = (γ̇/2)(e_x e_y + e_y e_x)."""
    x = np.asarray(positions, dtype=np.float64)
    U = np.zeros_like(x)
    U[:, 0] = shear_rate * x[:, 1]
    Omega = np.array([0.0, 0.0, -0.5 * shear_rate])
    E = np.zeros((3, 3))
    E[0, 1] = E[1, 0] = 0.5 * shear_rate
    return U, Omega, E


_EYE_THIRD = np.eye(3) / 3.0


def _per_particle(b, n: int, ndim: int):
    """A squirmer coefficient as a float (one species) or as a column of n
    values broadcast over ``ndim`` trailing axes (mixtures)."""
    if isinstance(b, (float, int)):
        return float(b)
    return np.broadcast_to(np.asarray(b, dtype=np.float64), (n,))[(slice(None),) + (None,) * ndim]


def squirmer_kinematics(orientations, B1=0.0, B2=0.0, C1=0.0):
    """U_s = (2/3) B1 p, Ω_s = C1 p, E_s = (3 B2/5)(pp - I/3), a = 1.

    B1, B2, C1 are scalars or per-particle arrays (mixtures).
    """
    p = np.asarray(orientations, dtype=np.float64)
    n = p.shape[0]
    Us = ((2.0 / 3.0) * _per_particle(B1, n, 1)) * p
    Os = _per_particle(C1, n, 1) * p
    Es = (0.6 * _per_particle(B2, n, 2)) * (p[:, :, None] * p[:, None, :] - _EYE_THIRD)
    return Us, Os, Es
    B1 = np.broadcast_to(np.asarray(B1, dtype=np.float64), p.shape[:1])[:, None]
    B2 = np.broadcast_to(np.asarray(B2, dtype=np.float64), p.shape[:1])[:, None, None]
    C1 = np.broadcast_to(np.asarray(C1, dtype=np.float64), p.shape[:1])[:, None]
    Us = (2.0 / 3.0) * B1 * p
    Os = C1 * p
    Es = 0.6 * B2 * (p[:, :, None] * p[:, None, :] - np.eye(3) / 3.0)
    return Us, Os, Es
