"""Time integration of positions, orientations and the Lees–Edwards tilt."""

import numpy as np


def rotate(p, omega, dt: float):
    """Rotate unit vectors p (N,3) by the angle |ω|dt about ω (Rodrigues).

    The result is renormalised, so rounding never lets |p| drift.
    """
    p = np.asarray(p, dtype=np.float64)
    theta = np.asarray(omega, dtype=np.float64) * dt
    ang = np.linalg.norm(theta, axis=1)
    safe = np.where(ang > 0, ang, 1.0)
    k = theta / safe[:, None]
    c = np.cos(ang)[:, None]
    s = np.sin(ang)[:, None]
    kxp = np.cross(k, p)
    kdp = np.einsum("ij,ij->i", k, p)[:, None]
    q = p * c + kxp * s + k * kdp * (1.0 - c)
    q = np.where(ang[:, None] > 0, q, p)
    return q / np.linalg.norm(q, axis=1)[:, None]


def rotational_noise(rng, n: int, d_r: float, dt: float):
    """Angular velocities whose components have variance 2 d_r / dt.

    Over a step this is rotational diffusion: <p(t)·p(0)> = exp(-2 d_r t)
    (physics.md §3).  No random numbers are drawn when d_r = 0.
    """
    if d_r <= 0.0:
        return np.zeros((n, 3))
    return np.sqrt(2.0 * d_r / dt) * rng.standard_normal((n, 3))


def euler_maruyama(x, xu, p, U, Omega, noise, dt: float):
    """One explicit Euler–Maruyama step (the paper's scheme).

    U and Omega are lab-frame velocities (imposed flow included); x and xu
    are the wrapped and unwrapped positions (wrapping is the caller's).
    """
    return x + U * dt, xu + U * dt, rotate(p, Omega + noise, dt)
