"""The long-wave part of the periodic far-field mobility, as a low-rank operator.

In a periodic box the velocity that forces F_j induce at the particles is the
lattice sum of the Stokeslet (Hasimoto, JFM 5, 317, 1959),

    U_i = (1/V) Σ_{k≠0} (1/(η k²)) (I − k̂k̂) f(k)² Σ_j F_j e^{i k·(x_i − x_j)},

over the reciprocal lattice k = 2π H⁻ᵀ n of the (sheared) box, with the
Rotne–Prager form factor f(k) = sin(ka)/(ka) of a sphere's surface average.
For small k this term dwarfs the isolated-sphere mobility: projected on one
mode, its eigenvalue is about λ(k) = 6π n f²/k² (n = N/V; Σ_i cos²(k·x_i) ≈
N/2), 21 for the smallest k at N = 1024, φ = 0.4, against the self term 1.  These few modes are what make the
far-field block ill conditioned, increasingly so with N (k_min ∝ N^{-1/3}).

``long_wave_modes`` returns them as U C Uᵀ on the force slots: for each k of
a half space (k and −k together), cos(k·x) and sin(k·x) times two unit
vectors transverse to k, each column with the coefficient
C = 2 f(k)² / (η V k²) (units a = 1, 6πηa = 1, so 1/η = 6π).  The saddle-point
preconditioner (``fsd.model.saddle``) adds them to its isolated-sphere
mobility.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

#: 1/η in units where 6πηa = 1 and a = 1
INV_ETA = 6.0 * math.pi


def mode_eigenvalue(k, number_density: float):
    """λ(k) = 6π n f(k)²/k²: the long-wave mobility of one mode, over the self term."""
    k = np.asarray(k, dtype=np.float64)
    return INV_ETA * number_density * (np.sin(k) / k) ** 2 / k**2


def wave_vectors(box, *, kmax: float, nmax: int) -> np.ndarray:
    """Reciprocal-lattice vectors of a half space with 0 < |k| ≤ kmax and |n|∞ ≤ nmax.

    Sorted by |k|; (nk, 3).
    """
    if not kmax > 0 or nmax < 0:
        raise ValueError(f"wave_vectors: need kmax > 0 and nmax >= 0, got {kmax}, {nmax}")
    B = box.reciprocal
    ks = []
    for n in itertools.product(range(-nmax, nmax + 1), repeat=3):
        if n <= (0, 0, 0):  # one of each ±n, and not n = 0
            continue
        k = B @ np.array(n, dtype=np.float64)
        if np.linalg.norm(k) <= kmax:
            ks.append(k)
    ks = np.array(ks, dtype=np.float64).reshape(-1, 3)
    return ks[np.argsort(np.linalg.norm(ks, axis=1), kind="stable")]


def _transverse(k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two orthonormal vectors perpendicular to k."""
    kh = k / np.linalg.norm(k)
    helper = np.array([1.0, 0.0, 0.0]) if abs(kh[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(kh, helper)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(kh, e1)


def long_wave_modes(x, box, *, min_eigenvalue: float = 5.0, nmax: int = 2):
    """The modes and coefficients of the long-wave mobility U C Uᵀ.

    The wave vectors are those with λ(k) ≥ ``min_eigenvalue`` (the modes that
    dominate the self term; their number grows with the box volume) and
    |n|∞ ≤ ``nmax`` (which caps it).  Returns ``U`` (N, 3, r), the force-slot
    columns, and ``C`` (r,), r four times the number of wave vectors: the
    mobility of forces F (N, 3) is approximately F + U C Uᵀ F for the smooth
    part of F (isolated-sphere self term plus these modes).
    """
    x = np.asarray(x, dtype=np.float64).reshape(-1, 3)
    if not min_eigenvalue > 0:
        raise ValueError(f"long_wave_modes: min_eigenvalue must be > 0, got {min_eigenvalue}")
    density = x.shape[0] / box.volume
    # λ(k) falls monotonically for k < π: bisect for the k where it equals the bound
    lo, hi = 1e-9, math.pi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if mode_eigenvalue(mid, density) >= min_eigenvalue else (lo, mid)
    ks = wave_vectors(box, kmax=lo, nmax=nmax)
    nk = ks.shape[0]
    if nk == 0:  # a small box: no mode reaches the bound
        return np.zeros((x.shape[0], 3, 0)), np.zeros(0)
    kk = np.linalg.norm(ks, axis=1)
    coef = 2.0 * INV_ETA * (np.sin(kk) / kk) ** 2 / (box.volume * kk * kk)
    e1, e2 = (np.array(v).reshape(nk, 3) for v in zip(*(_transverse(k) for k in ks)))
    phase = x @ ks.T  # (N, nk)
    cos, sin = np.cos(phase), np.sin(phase)
    # column 4m + q of wave vector m: (cos e1, cos e2, sin e1, sin e2)
    f = np.stack([cos, cos, sin, sin], axis=-1)  # (N, nk, 4)
    e = np.stack([e1, e2, e1, e2], axis=-1).transpose(1, 0, 2)  # (3, nk, 4)
    U = (f[:, None, :, :] * e[None, :, :, :]).reshape(x.shape[0], 3, 4 * nk)
    return U, np.repeat(coef, 4)
