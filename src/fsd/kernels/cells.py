"""Cell lists and periodic geometry in a Lees–Edwards (tilted) box.

Pure numba kernels on float64 arrays.  The lattice of the sheared box has the
basis vectors

    a1 = (Lx, 0, 0),   a2 = (shift, Ly, 0),   a3 = (0, 0, Lz),

with ``shift = tilt * Ly`` the x offset of the image one box up in y.
Fractional coordinates s satisfy x = s1 a1 + s2 a2 + s3 a3.
"""

import numpy as np
from numba import njit, prange


@njit(cache=True)
def to_fractional(x, Lx, Ly, Lz, shift, out):
    """Fractional coordinates of x (N,3), wrapped to [0, 1)."""
    n = x.shape[0]
    for i in range(n):
        s2 = x[i, 1] / Ly
        s1 = (x[i, 0] - shift * s2) / Lx
        s3 = x[i, 2] / Lz
        s1 -= np.floor(s1)
        s2 -= np.floor(s2)
        s3 -= np.floor(s3)
        # floor can round up to exactly 1.0 for tiny negative inputs
        if s1 >= 1.0:
            s1 = 0.0
        if s2 >= 1.0:
            s2 = 0.0
        if s3 >= 1.0:
            s3 = 0.0
        out[i, 0] = s1
        out[i, 1] = s2
        out[i, 2] = s3
    return out


@njit(cache=True)
def wrap_rectangular(x, Lx, Ly, Lz, shift, out):
    """Wrap x (N,3) into the rectangular primary cell [0,Lx)x[0,Ly)x[0,Lz).

    Crossing the y faces shifts x by the Lees–Edwards offset.
    """
    n = x.shape[0]
    for i in range(n):
        ny = np.floor(x[i, 1] / Ly)
        xx = x[i, 0] - ny * shift
        yy = x[i, 1] - ny * Ly
        zz = x[i, 2] - np.floor(x[i, 2] / Lz) * Lz
        xx = xx - np.floor(xx / Lx) * Lx
        if xx >= Lx:
            xx = 0.0
        if yy >= Ly:
            yy = 0.0
        if zz >= Lz:
            zz = 0.0
        out[i, 0] = xx
        out[i, 1] = yy
        out[i, 2] = zz
    return out


@njit(cache=True)
def minimum_image(d, Lx, Ly, Lz, shift, out):
    """Shortest lattice-equivalent vector of each displacement d (M,3)."""
    m = d.shape[0]
    for p in range(m):
        s2 = d[p, 1] / Ly
        s1 = (d[p, 0] - shift * s2) / Lx
        s3 = d[p, 2] / Lz
        s1 -= np.round(s1)
        s2 -= np.round(s2)
        s3 -= np.round(s3)
        bx = s1 * Lx + s2 * shift
        by = s2 * Ly
        bz = s3 * Lz
        best = bx * bx + by * by
        ox = bx
        oy = by
        # the rounded point of a tilted lattice is not always the nearest one:
        # look at the neighbouring images in the shear plane
        for n1 in range(-1, 2):
            for n2 in range(-1, 2):
                cx = bx + n1 * Lx + n2 * shift
                cy = by + n2 * Ly
                r2 = cx * cx + cy * cy
                if r2 < best - 1e-300:
                    best = r2
                    ox = cx
                    oy = cy
        out[p, 0] = ox
        out[p, 1] = oy
        out[p, 2] = bz
    return out


@njit(cache=True)
def _floordiv(a, b):
    q = a // b
    return q, a - q * b


@njit(cache=True)
def _build_cells(s, n1, n2, n3):
    """Counting sort of particles into n1*n2*n3 cells of fractional space."""
    n = s.shape[0]
    ncell = n1 * n2 * n3
    cell_of = np.empty(n, dtype=np.int64)
    counts = np.zeros(ncell + 1, dtype=np.int64)
    for i in range(n):
        c1 = min(int(s[i, 0] * n1), n1 - 1)
        c2 = min(int(s[i, 1] * n2), n2 - 1)
        c3 = min(int(s[i, 2] * n3), n3 - 1)
        c = (c1 * n2 + c2) * n3 + c3
        cell_of[i] = c
        counts[c + 1] += 1
    for c in range(ncell):
        counts[c + 1] += counts[c]
    start = counts.copy()
    order = np.empty(n, dtype=np.int64)
    fill = counts[:ncell].copy()
    for i in range(n):
        c = cell_of[i]
        order[fill[c]] = i
        fill[c] += 1
    return cell_of, start, order


@njit(cache=True)
def _visit(i, s, ss, geo, grid, start, order, cell_of, write, base, out_j, out_d, out_img):
    """Count (write=False) or store (write=True) the pair images of particle i.

    ``geo`` = (Lx, Ly, Lz, shift, rc²), ``grid`` = (n1, n2, n3, m1, m2, m3):
    cells per direction and the cell offsets to visit.
    """
    Lx, Ly, Lz, shift, rc2 = geo[0], geo[1], geo[2], geo[3], geo[4]
    n1, n2, n3, m1, m2, m3 = grid[0], grid[1], grid[2], grid[3], grid[4], grid[5]
    c = cell_of[i]
    c1 = c // (n2 * n3)
    c2 = (c // n3) % n2
    c3 = c % n3
    k = 0
    si0 = s[i, 0]
    si1 = s[i, 1]
    si2 = s[i, 2]
    for o1 in range(-m1, m1 + 1):
        q1, w1 = _floordiv(c1 + o1, n1)
        for o2 in range(-m2, m2 + 1):
            q2, w2 = _floordiv(c2 + o2, n2)
            for o3 in range(-m3, m3 + 1):
                q3, w3 = _floordiv(c3 + o3, n3)
                w = (w1 * n2 + w2) * n3 + w3
                for t in range(start[w], start[w + 1]):
                    # distance first (cell-sorted copy: contiguous reads); the
                    # rarely true r2 < rc2 test keeps the branches predictable
                    f1 = ss[t, 0] + q1 - si0
                    f2 = ss[t, 1] + q2 - si1
                    f3 = ss[t, 2] + q3 - si2
                    dx = f1 * Lx + f2 * shift
                    dy = f2 * Ly
                    dz = f3 * Lz
                    r2 = dx * dx + dy * dy + dz * dz
                    if r2 >= rc2:
                        continue
                    j = order[t]
                    if j < i:
                        continue
                    if j == i:
                        # self images: keep one of each +-n pair, drop n = 0
                        if q1 < 0 or (q1 == 0 and (q2 < 0 or (q2 == 0 and q3 <= 0))):
                            continue
                    if write:
                        p = base + k
                        out_j[p] = j
                        out_d[p, 0] = dx
                        out_d[p, 1] = dy
                        out_d[p, 2] = dz
                        out_img[p, 0] = q1
                        out_img[p, 1] = q2
                        out_img[p, 2] = q3
                    k += 1
    return k


@njit(cache=True)
def _search_setup(s, Lx, Ly, Lz, shift, rc, n1, n2, n3, m1, m2, m3):
    """Cell lists, the cell-ordered copy of s, the packed geometry, zero counts."""
    n = s.shape[0]
    cell_of, start, order = _build_cells(s, n1, n2, n3)
    ss = np.empty_like(s)  # positions in cell order
    for t in range(n):
        ss[t, 0] = s[order[t], 0]
        ss[t, 1] = s[order[t], 1]
        ss[t, 2] = s[order[t], 2]
    geo = np.array([Lx, Ly, Lz, shift, rc * rc])
    grid = np.array([n1, n2, n3, m1, m2, m3], dtype=np.int64)
    return cell_of, start, order, ss, geo, grid, np.zeros(n + 1, dtype=np.int64)


@njit(cache=True)
def _empty_output():
    """Zero-length output arrays for the counting pass."""
    return (
        np.empty(0, dtype=np.int64),
        np.empty((0, 3), dtype=np.float64),
        np.empty((0, 3), dtype=np.int64),
    )


@njit(cache=True)
def _allocate(counts):
    """Turn per-particle counts (in counts[1:]) into offsets; allocate the output."""
    n = counts.shape[0] - 1
    for i in range(n):
        counts[i + 1] += counts[i]
    total = counts[n]
    out_i = np.empty(total, dtype=np.int64)
    for i in range(n):
        for p in range(counts[i], counts[i + 1]):
            out_i[p] = i
    out_j = np.empty(total, dtype=np.int64)
    out_d = np.empty((total, 3), dtype=np.float64)
    out_img = np.empty((total, 3), dtype=np.int64)
    return out_i, out_j, out_d, out_img


@njit(cache=True)
def pair_images(s, Lx, Ly, Lz, shift, rc, n1, n2, n3, m1, m2, m3):
    """Every pair image within rc, each unordered pair image once.

    Returns (i, j, d, img): d[p] = x_j + H img[p] - x_i for the fractional
    coordinates s (wrapped to [0,1)), with i < j, or i == j for a particle's
    own periodic images (one of each +-img).  Serial; ``pair_images_parallel``
    is the threaded twin.
    """
    n = s.shape[0]
    cell_of, start, order, ss, geo, grid, counts = _search_setup(
        s, Lx, Ly, Lz, shift, rc, n1, n2, n3, m1, m2, m3
    )
    no_j, no_d, no_img = _empty_output()
    for i in range(n):
        counts[i + 1] = _visit(
            i, s, ss, geo, grid, start, order, cell_of, False, 0, no_j, no_d, no_img
        )
    out_i, out_j, out_d, out_img = _allocate(counts)
    for i in range(n):
        _visit(i, s, ss, geo, grid, start, order, cell_of, True, counts[i], out_j, out_d, out_img)
    return out_i, out_j, out_d, out_img


@njit(cache=True, parallel=True)
def pair_images_parallel(s, Lx, Ly, Lz, shift, rc, n1, n2, n3, m1, m2, m3):
    """``pair_images`` with the two passes over particles threaded.

    A separate function, not a second ``njit`` of the same one: numba's cache
    keys an entry by the function's source, not by its flags, so two builds
    of one function share whichever compiled first.  Each iteration writes
    only its own slots of counts and of the output.
    """
    n = s.shape[0]
    cell_of, start, order, ss, geo, grid, counts = _search_setup(
        s, Lx, Ly, Lz, shift, rc, n1, n2, n3, m1, m2, m3
    )
    no_j, no_d, no_img = _empty_output()
    for i in prange(n):
        counts[i + 1] = _visit(
            i, s, ss, geo, grid, start, order, cell_of, False, 0, no_j, no_d, no_img
        )
    out_i, out_j, out_d, out_img = _allocate(counts)
    for i in prange(n):
        _visit(i, s, ss, geo, grid, start, order, cell_of, True, counts[i], out_j, out_d, out_img)
    return out_i, out_j, out_d, out_img


#: the smallest N searched on threads (when numba has more than one): two
#: threads halved the search from N = 512 up (bench: 0.81 -> 0.39 ms at 512,
#: 6.9 -> 3.4 ms at 4096)
PARALLEL_THRESHOLD = 1024


# -- Verlet lists (fsd.verlet) ---------------------------------------------------


@njit(cache=True)
def verlet_offsets(x, x0, Lx, Ly, Lz, shift, strain):
    """Lattice offsets and non-affine displacements since a Verlet list's build.

    ``x0`` are the positions the list was built from, ``shift`` the x offset of
    the current lattice continued from the build's (the build's shift plus
    ``strain`` Ly, not wrapped).  Each particle's image nearest to the affinely
    sheared x0 is x - H n; returns n (N, 3) and the largest non-affine
    displacement |x - H n - x0 - strain y0 e_x|.
    """
    m = x.shape[0]
    n = np.empty((m, 3), dtype=np.int64)
    worst = 0.0
    for i in range(m):
        wx = x[i, 0] - x0[i, 0] - strain * x0[i, 1]
        wy = x[i, 1] - x0[i, 1]
        wz = x[i, 2] - x0[i, 2]
        s2 = np.rint(wy / Ly)
        s1 = np.rint((wx - shift * s2) / Lx)
        s3 = np.rint(wz / Lz)
        n[i, 0] = int(s1)
        n[i, 1] = int(s2)
        n[i, 2] = int(s3)
        ux = wx - s1 * Lx - s2 * shift
        uy = wy - s2 * Ly
        uz = wz - s3 * Lz
        u2 = ux * ux + uy * uy + uz * uz
        if u2 > worst:
            worst = u2
    return n, np.sqrt(worst)


@njit(cache=True)
def verlet_select(x, ci, cj, cimg, n, wraps, Lx, Ly, Lz, shift, rc):
    """The candidates of a Verlet list closer than rc, with their current images.

    Candidate p (image ``cimg[p]`` of the build) is now the image
    cimg[p] + n[ci] − n[cj] of the continued lattice, which is
    (… + ``wraps`` · img_y, img_y, img_z) in the current (wrapped-tilt)
    lattice of x offset ``shift``.  d = x_j − x_i + H img, kept when
    d·d < rc²; candidates keep their order.
    """
    P = ci.shape[0]
    rc2 = rc * rc
    r2s = np.empty(P)
    im = np.empty((P, 3), dtype=np.int64)
    dd = np.empty((P, 3))
    k = 0
    for p in range(P):
        a = ci[p]
        b = cj[p]
        gy = cimg[p, 1] + n[a, 1] - n[b, 1]
        gx = cimg[p, 0] + n[a, 0] - n[b, 0] + wraps * gy
        gz = cimg[p, 2] + n[a, 2] - n[b, 2]
        dx = x[b, 0] - x[a, 0] + gx * Lx + gy * shift
        dy = x[b, 1] - x[a, 1] + gy * Ly
        dz = x[b, 2] - x[a, 2] + gz * Lz
        r2 = dx * dx + dy * dy + dz * dz
        im[p, 0] = gx
        im[p, 1] = gy
        im[p, 2] = gz
        dd[p, 0] = dx
        dd[p, 1] = dy
        dd[p, 2] = dz
        r2s[p] = r2
        if r2 < rc2:
            k += 1
    out_i = np.empty(k, dtype=np.int64)
    out_j = np.empty(k, dtype=np.int64)
    out_d = np.empty((k, 3))
    out_r = np.empty(k)
    out_img = np.empty((k, 3), dtype=np.int64)
    q = 0
    for p in range(P):
        if r2s[p] < rc2:
            out_i[q] = ci[p]
            out_j[q] = cj[p]
            for c in range(3):
                out_d[q, c] = dd[p, c]
                out_img[q, c] = im[p, c]
            out_r[q] = np.sqrt(r2s[p])
            q += 1
    return out_i, out_j, out_d, out_r, out_img


@njit(cache=True)
def compact_within(i, j, d, r, img, rc):
    """The rows with r·r < rc² of a pair list, in their order."""
    P = r.shape[0]
    rc2 = rc * rc
    k = 0
    for p in range(P):
        if r[p] * r[p] < rc2:
            k += 1
    out_i = np.empty(k, dtype=i.dtype)
    out_j = np.empty(k, dtype=j.dtype)
    out_d = np.empty((k, 3))
    out_r = np.empty(k)
    out_img = np.empty((k, 3), dtype=img.dtype)
    q = 0
    for p in range(P):
        if r[p] * r[p] < rc2:
            out_i[q] = i[p]
            out_j[q] = j[p]
            for c in range(3):
                out_d[q, c] = d[p, c]
                out_img[q, c] = img[p, c]
            out_r[q] = r[p]
            q += 1
    return out_i, out_j, out_d, out_r, out_img


@njit(cache=True)
def pair_order(pi, pj, n):
    """The stable order of pairs by min(pi, pj) ∈ [0, n): a counting sort, the
    permutation ``np.argsort(np.minimum(pi, pj), kind="stable")`` gives."""
    P = pi.shape[0]
    start = np.zeros(n + 1, dtype=np.int64)
    for p in range(P):
        start[min(pi[p], pj[p]) + 1] += 1
    for k in range(n):
        start[k + 1] += start[k]
    order = np.empty(P, dtype=np.int64)
    for p in range(P):
        k = min(pi[p], pj[p])
        order[start[k]] = p
        start[k] += 1
    return order


@njit(cache=True)
def grid_order(s, g0, g1, g2, tile, i, j, d, r):
    """The far field's particle and pair order in one pass.

    ``perm``: the particles by grid tile (edge ``tile`` nodes), then by grid
    cell, the permutation ``np.lexsort((c2, c1, c0, t2, t1, t0))`` gives for
    cells c = ⌊s (g0, g1, g2)⌋ and tiles t = c // tile (a stable sort of one
    mixed-radix key, which orders as the lexsort does).  Returns perm, the
    fractional positions s[perm], and the pairs (i, j, d, r) renumbered in
    that order (pi = inv[i] with inv[perm] = arange(n)) and ordered by
    ``pair_order``: pi, pj, d and r of the pairs in that order.
    """
    n = s.shape[0]
    g = (g0, g1, g2)
    cell = np.empty((n, 3), dtype=np.int64)
    for p in range(n):
        for k in range(3):
            cell[p, k] = int(np.floor(s[p, k] * float(g[k])))
    lo = np.empty(6, dtype=np.int64)
    span = np.empty(6, dtype=np.int64)
    for k in range(6):
        lo[k] = 0
        span[k] = 1
    if n > 0:
        vals = np.empty((n, 6), dtype=np.int64)
        for p in range(n):
            for k in range(3):
                vals[p, k] = cell[p, k] // tile  # the tiles first, then the cells
                vals[p, 3 + k] = cell[p, k]
        for k in range(6):
            a = vals[0, k]
            b = vals[0, k]
            for p in range(n):
                a = min(a, vals[p, k])
                b = max(b, vals[p, k])
            lo[k] = a
            span[k] = b - a + 1
        key = np.empty(n, dtype=np.int64)
        for p in range(n):
            v = 0
            for k in range(6):
                v = v * span[k] + (vals[p, k] - lo[k])
            key[p] = v
        perm = np.argsort(key, kind="mergesort")
    else:
        perm = np.empty(0, dtype=np.int64)
    sp = np.empty((n, 3))
    inv = np.empty(n, dtype=np.int64)
    for q in range(n):
        inv[perm[q]] = q
        for k in range(3):
            sp[q, k] = s[perm[q], k]
    P = i.shape[0]
    pi0 = np.empty(P, dtype=np.int64)
    pj0 = np.empty(P, dtype=np.int64)
    for p in range(P):
        pi0[p] = inv[i[p]]
        pj0[p] = inv[j[p]]
    order = pair_order(pi0, pj0, n)
    pi = np.empty(P, dtype=np.int64)
    pj = np.empty(P, dtype=np.int64)
    pd = np.empty((P, 3))
    pr = np.empty(P)
    for q in range(P):
        p = order[q]
        pi[q] = pi0[p]
        pj[q] = pj0[p]
        for k in range(3):
            pd[q, k] = d[p, k]
        pr[q] = r[p]
    return perm, sp, pi, pj, pd, pr
