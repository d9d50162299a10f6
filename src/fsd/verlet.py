"""Verlet lists with a skin in the sheared periodic box (Lees–Edwards).

A ``VerletList`` keeps the pair images within ``rc + skin`` of the positions
x0 it was built from, as candidates (i, j, image).  Later, for positions x in
a box of the same sides and any tilt, ``pairs(x, box, rc)`` returns the pair
images closer than rc — exactly the set a new ``Box.pairs(x, rc)`` search
finds (to round-off at r = rc) — by recomputing each candidate's vector from
the current positions and the current lattice, without a search.

Why the candidates suffice.  Each image of particle i moves with the affine
flow, so a pair image that was d0 at the build is, a strain ε later,

    d = (I + ε e_x e_y) d0 + ν_j − ν_i,

with ν the non-affine displacements since the build (``kernels.cells.
verlet_offsets``).  The shear matrix shrinks no vector by more than a factor
1 − |ε|/2, so a pair image that was not a candidate (|d0| ≥ rc + skin) is
still at |d| ≥ rc while

    2 max |ν| + (rc + skin) |ε| / 2 < skin,

and the list is rebuilt as soon as that fails (or N, the sides or a larger
rc are asked for).  The strain since the build is taken from the tilts
modulo their period: the list must be used at least once per half period of
strain (any run does: a step strains by γ̇ Δt ≪ 1/2).

Order.  The candidates are sorted by (i, j, image_y, image_z, image_x), with
i ≤ j and a particle's own images (i == j) taken with (image_y, image_z,
image_x) lexicographically positive.  Later images of a pair differ from its
build images by one integer vector (the lattice offsets of its particles and
the tilt's wraps add image_y to image_x), which keeps this order, so the
list returned is a function of (x, box, rc) alone, whenever and from
whatever positions the list was built: a resumed run sees the same pairs in
the same order as an uninterrupted one.
"""

from __future__ import annotations

import math

import numpy as np

from .box import Box, PairList
from .kernels import cells as _cells

#: default skin (units of the radius)
SKIN = 0.5


def canonical(pl: PairList) -> tuple:
    """(i, j, image, d) of a pair list in the order of a Verlet list's output:
    self images with (image_y, image_z, image_x) positive, rows sorted by
    (i, j, image_y, image_z, image_x)."""
    i, j = pl.i.copy(), pl.j.copy()
    img, d = pl.image.copy(), pl.d.copy()
    swap = i > j
    i[swap], j[swap] = pl.j[swap], pl.i[swap]
    img[swap], d[swap] = -img[swap], -d[swap]
    y, z, xx = img[:, 1], img[:, 2], img[:, 0]
    neg = (i == j) & ((y < 0) | ((y == 0) & ((z < 0) | ((z == 0) & (xx < 0)))))
    img[neg], d[neg] = -img[neg], -d[neg]
    order = np.lexsort((img[:, 0], img[:, 2], img[:, 1], j, i))
    return i[order], j[order], img[order], d[order]


class VerletList:
    """Pair images within a cutoff, kept across configurations with a skin.

    ``pairs(x, box, rc)`` returns the ``PairList`` of these positions in this
    box at cutoff rc (rebuilding the candidates when needed); ``builds``
    counts the builds, ``uses`` the calls.
    """

    def __init__(self, skin: float = SKIN):
        skin = float(skin)
        if not skin > 0 or not math.isfinite(skin):
            raise ValueError(f"VerletList: skin must be positive and finite, got {skin}")
        self.skin = skin
        self.builds = 0
        self.uses = 0
        self._ref = None  # (x0, L, shift0, reach, ci, cj, cimg)

    def invalidate(self) -> None:
        self._ref = None

    def _build(self, x, box, rc):
        reach = rc + self.skin
        ci, cj, cimg, _ = canonical(box.pairs(x, reach))
        self._ref = (
            x.copy(), box.L.copy(), float(box.shift), reach,
            np.ascontiguousarray(ci), np.ascontiguousarray(cj), np.ascontiguousarray(cimg),
        )  # fmt: skip
        self.builds += 1

    def _offsets(self, x, box):
        """(n, continued shift, wraps) when the list still covers x, else None."""
        x0, L, shift0, reach, *_ = self._ref
        if x.shape != x0.shape or not np.array_equal(L, box.L):
            return None
        Lx, Ly, Lz = (float(v) for v in box.L)
        ds = box.shift - shift0
        ds -= Lx * round(ds / Lx)  # the strain since the build, modulo the period
        strain = ds / Ly
        shift = shift0 + ds
        n, nu = _cells.verlet_offsets(x, x0, Lx, Ly, Lz, shift, strain)
        if not 2.0 * nu + 0.5 * reach * abs(strain) < self.skin:
            return None
        return n, shift, int(round((shift - box.shift) / Lx))

    def pairs(self, positions, box: Box, cutoff: float) -> PairList:
        """The pair images of ``positions`` in ``box`` closer than ``cutoff``."""
        cutoff = float(cutoff)
        if not cutoff > 0:
            raise ValueError(f"pairs: cutoff must be positive, got {cutoff}")
        x = np.ascontiguousarray(np.atleast_2d(np.asarray(positions, dtype=np.float64)))
        self.uses += 1
        got = None
        if self._ref is not None and cutoff + self.skin <= self._ref[3]:
            got = self._offsets(x, box)
        if got is None:
            keep = self._ref is not None and self._ref[0].shape == x.shape
            keep = keep and np.array_equal(self._ref[1], box.L)
            self._build(x, box, max(cutoff, self._ref[3] - self.skin) if keep else cutoff)
            got = self._offsets(x, box)
        n, _shift, wraps = got
        ci, cj, cimg = self._ref[4:]
        Lx, Ly, Lz = (float(v) for v in box.L)
        i, j, d, r, img = _cells.verlet_select(
            x, ci, cj, cimg, n, wraps, Lx, Ly, Lz, float(box.shift), cutoff
        )
        return PairList(i=i, j=j, d=d, r=r, image=img, cutoff=cutoff)
