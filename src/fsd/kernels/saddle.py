"""The saddle-point operator's and preconditioner's vector assembly (numba).

One pass each, in place of the slicing, copies and concatenation of
``fsd.model.saddle``: every entry is the same operation on the same numbers,
so the results are bitwise those of the numpy expressions they replace.
"""

from numba import njit


@njit(cache=True)
def product(top, V, lam, nv, out):
    """out = [top − (V, 0); lam[:, :6] + nv] for the far-field product top
    (n, 11), velocities V (n, 6), multipliers lam (n, 11) and the near-field
    product nv (6n,), or lam[:, :6] alone when nv is empty (no near field;
    ``SaddlePointSolver.matvec``)."""
    n = top.shape[0]
    near = nv.shape[0] > 0
    for p in range(n):
        o = 11 * p
        for c in range(6):
            out[o + c] = top[p, c] - V[p, c]
        for c in range(6, 11):
            out[o + c] = top[p, c]
    b = 11 * n
    for p in range(n):
        for c in range(6):
            if near:
                out[b + 6 * p + c] = lam[p, c] + nv[6 * p + c]
            else:
                out[b + 6 * p + c] = lam[p, c]


@njit(cache=True)
def block_precond(r1, y2, ahat_inv, out):
    """out = [((r1 + (y2, 0)) · ahat_inv); y2] for r1 (n, 11), y2 (n, 6) and
    ahat_inv (11n,) (``SaddlePointSolver.precond`` without long-wave modes)."""
    n = r1.shape[0]
    for p in range(n):
        o = 11 * p
        for c in range(6):
            out[o + c] = (r1[p, c] + y2[p, c]) * ahat_inv[o + c]
        for c in range(6, 11):
            out[o + c] = r1[p, c] * ahat_inv[o + c]
    b = 11 * n
    for p in range(n):
        for c in range(6):
            out[b + 6 * p + c] = y2[p, c]
