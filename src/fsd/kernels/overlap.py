"""Soft harmonic overlap relaxation of equal spheres (pure numba kernels).

Used to build non-overlapping random packings (``fsd.runs.packing``).  Each
overlapping pair at centre distance r < D carries the energy ½ (D − r)², so
the force on i from j is −(D − r) d̂ with d̂ the unit vector from i to j.  The
energy is minimised with FIRE (Bitzek et al., Phys. Rev. Lett. 97, 170201
(2006)), with unit masses, until no pair is closer than a stop distance.

Neighbours are held in a per-particle (CSR) Verlet list: ``ptr[i]:ptr[i+1]``
indexes the neighbours ``nbr`` of i and the lattice shifts ``shift`` such that
the separation is ``x[nbr] + shift − x[i]``.  The list stays valid while no
particle has moved more than half the skin from ``x_ref``.
"""

import numpy as np
from numba import njit

# FIRE constants (Bitzek et al. 2006, the values recommended there)
_N_MIN = 5
_F_INC = 1.1
_F_DEC = 0.5
ALPHA0 = 0.1
_F_ALPHA = 0.99


@njit(cache=True)
def csr_neighbours(n, pi, pj, shift):
    """Both-direction CSR neighbour list from unordered pair images.

    ``shift[p]`` is the lattice vector H @ image of pair p (separation
    x_j + shift − x_i).  Rows with pi == pj (a particle's own images) are
    dropped: the forces from the images +n and −n cancel.
    """
    m = pi.shape[0]
    counts = np.zeros(n + 1, dtype=np.int64)
    for p in range(m):
        if pi[p] != pj[p]:
            counts[pi[p] + 1] += 1
            counts[pj[p] + 1] += 1
    for i in range(n):
        counts[i + 1] += counts[i]
    ptr = counts.copy()
    fill = counts[:n].copy()
    nbr = np.empty(ptr[n], dtype=np.int64)
    sh = np.empty((ptr[n], 3), dtype=np.float64)
    for p in range(m):
        i = pi[p]
        j = pj[p]
        if i == j:
            continue
        a = fill[i]
        nbr[a] = j
        sh[a, 0] = shift[p, 0]
        sh[a, 1] = shift[p, 1]
        sh[a, 2] = shift[p, 2]
        fill[i] += 1
        b = fill[j]
        nbr[b] = i
        sh[b, 0] = -shift[p, 0]
        sh[b, 1] = -shift[p, 1]
        sh[b, 2] = -shift[p, 2]
        fill[j] += 1
    return ptr, nbr, sh


@njit(cache=True)
def overlap_forces(x, ptr, nbr, sh, diam, f, rmin):
    """Harmonic overlap forces f (N,3) and each particle's nearest listed distance rmin (N,).

    Serial on purpose: it is called once per FIRE step from ``fire_relax``,
    and a parallel launch per step (about a millisecond with OpenMP on a
    loaded machine) would cost more than the work for N <= 8192.
    """
    n = x.shape[0]
    for i in range(n):
        fx = 0.0
        fy = 0.0
        fz = 0.0
        best = np.inf
        for a in range(ptr[i], ptr[i + 1]):
            j = nbr[a]
            dx = x[j, 0] + sh[a, 0] - x[i, 0]
            dy = x[j, 1] + sh[a, 1] - x[i, 1]
            dz = x[j, 2] + sh[a, 2] - x[i, 2]
            r = np.sqrt(dx * dx + dy * dy + dz * dz)
            if r < best:
                best = r
            if r < diam and r > 0.0:
                c = (diam - r) / r
                fx -= c * dx
                fy -= c * dy
                fz -= c * dz
        f[i, 0] = fx
        f[i, 1] = fy
        f[i, 2] = fz
        rmin[i] = best


@njit(cache=True)
def fire_relax(x, v, x_ref, ptr, nbr, sh, diam, stop, half_skin, max_move, state, max_steps):
    """FIRE minimisation of the overlap energy, in place on x and v.

    ``state`` = [dt, alpha, n_positive, dt_max] carries the FIRE state between
    calls.  Returns (steps, status): status 0 when every listed distance is
    at least ``stop``, 1 when a particle has moved more than ``half_skin``
    from ``x_ref`` (the list must be rebuilt), 2 when ``max_steps`` ran out.
    """
    n = x.shape[0]
    f = np.empty_like(x)
    rmin = np.empty(n)
    dt = state[0]
    alpha = state[1]
    npos = int(state[2])
    dt_max = state[3]
    half_skin2 = half_skin * half_skin
    status = 2
    steps = 0
    overlap_forces(x, ptr, nbr, sh, diam, f, rmin)
    while steps < max_steps:
        if np.min(rmin) >= stop:
            status = 0
            break
        # semi-implicit Euler velocity update, then the FIRE mixing
        power = 0.0
        fnorm2 = 0.0
        vnorm2 = 0.0
        for i in range(n):
            for k in range(3):
                v[i, k] += dt * f[i, k]
                power += f[i, k] * v[i, k]
                fnorm2 += f[i, k] * f[i, k]
                vnorm2 += v[i, k] * v[i, k]
        if power > 0.0:
            if fnorm2 > 0.0:
                mix = alpha * np.sqrt(vnorm2 / fnorm2)
                for i in range(n):
                    for k in range(3):
                        v[i, k] = (1.0 - alpha) * v[i, k] + mix * f[i, k]
            npos += 1
            if npos > _N_MIN:
                dt = min(dt * _F_INC, dt_max)
                alpha *= _F_ALPHA
        else:
            npos = 0
            dt = max(dt * _F_DEC, 1e-3 * dt_max)
            alpha = ALPHA0
            for i in range(n):
                for k in range(3):
                    v[i, k] = 0.0
        moved = False
        for i in range(n):
            sx = dt * v[i, 0]
            sy = dt * v[i, 1]
            sz = dt * v[i, 2]
            s2 = sx * sx + sy * sy + sz * sz
            if s2 > max_move * max_move:  # cap single steps (large early overlaps)
                c = max_move / np.sqrt(s2)
                sx *= c
                sy *= c
                sz *= c
            x[i, 0] += sx
            x[i, 1] += sy
            x[i, 2] += sz
            ex = x[i, 0] - x_ref[i, 0]
            ey = x[i, 1] - x_ref[i, 1]
            ez = x[i, 2] - x_ref[i, 2]
            if ex * ex + ey * ey + ez * ez > half_skin2:
                moved = True
        steps += 1
        if moved:
            status = 1
            break
        overlap_forces(x, ptr, nbr, sh, diam, f, rmin)
    state[0] = dt
    state[1] = alpha
    state[2] = npos
    return steps, status
