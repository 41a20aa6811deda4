"""A piecewise-constant 2-D distribution on the unit square, sampled by inversion: a
marginal distribution over the rows, then the conditional distribution of the column in
the chosen row (pbrt's PiecewiseConstant2D; Nori's and Mitsuba's hierarchical warps do the
same job). For an nu x nv grid of cells with weights w[j, i] (row j, column i):

    p(u, v) = w[j, i] / (Σ w · |cell|),   |cell| = 1 / (nu · nv),

    row j with probability    P(j)     = Σ_i w[j, i] / Σ w,
    column i with probability P(i | j) = w[j, i] / Σ_i w[j, i],

and the point uniform inside the cell, from what is left of each uniform after its
choice. The environment map samples directions with it (lights/envmap.py).
"""
from __future__ import annotations

import numpy as np


class PiecewiseConstant2D:
    def __init__(self, weights):
        w = np.asarray(weights, np.float64)
        if w.ndim != 2 or w.size == 0 or not np.all(np.isfinite(w)) or np.any(w < 0):
            raise ValueError("the 2-D distribution needs a grid of finite, non-negative weights")
        if w.sum() <= 0:                  # nothing to prefer: uniform
            w = np.ones_like(w)
        self.nv, self.nu = w.shape
        rows = w.sum(axis=1)
        total = rows.sum()
        #: the marginal cdf over rows (nv + 1,) and the conditional cdf of each row (nv, nu + 1)
        self.cdf_v = np.concatenate([[0.0], np.cumsum(rows)]) / total
        self.cdf_v[-1] = 1.0
        safe = np.where(rows > 0, rows, 1.0)
        self.cdf_u = np.concatenate([np.zeros((self.nv, 1)), np.cumsum(w, axis=1)], axis=1) / safe[:, None]
        self.cdf_u[:, -1] = 1.0
        # row j's cdf shifted into [j, j + 1]: one searchsorted finds the column of every row
        self.flat_u = (self.cdf_u + np.arange(self.nv)[:, None]).ravel()
        # where each search starts (guide tables; the searches' results are searchsorted's)
        self.guide_v = guide_table(self.cdf_v, np.arange(4 * self.nv) / (4 * self.nv))
        self.guide_u = guide_table(self.flat_u, (np.arange(self.nv)[:, None]
                                                 + np.arange(self.nu) / self.nu).ravel())
        #: the density of each cell in (u, v)
        self.density = w / total * (self.nu * self.nv)

    def sample(self, u1, u2):
        """(u, v) in [0, 1)² and their density p(u, v), from two uniforms: u1 picks the row
        (v), u2 the column (u)."""
        u1 = np.asarray(u1, np.float64)
        u2 = np.asarray(u2, np.float64)
        j = np.clip(last_at_most(self.cdf_v, u1, self.guide_v, u1 * len(self.guide_v)), 0, self.nv - 1)
        lo, hi = self.cdf_v[j], self.cdf_v[j + 1]
        dv = np.clip((u1 - lo) / np.where(hi > lo, hi - lo, 1.0), 0.0, 1.0)
        k = last_at_most(self.flat_u, j + u2, self.guide_u, j * self.nu + u2 * self.nu)
        row = j * (self.nu + 1)
        i = np.clip(k - row, 0, self.nu - 1)
        lo, hi = np.take(self.cdf_u, row + i), np.take(self.cdf_u, row + i + 1)    # cdf_u[j, i], [j, i + 1]
        du = np.clip((u2 - lo) / np.where(hi > lo, hi - lo, 1.0), 0.0, 1.0)
        one = np.nextafter(1.0, 0.0)
        u = np.minimum((i + du) / self.nu, one)
        v = np.minimum((j + dv) / self.nv, one)
        return u, v, np.take(self.density, j * self.nu + i)     # density[j, i]

    def pdf(self, u, v):
        """p(u, v) of points of the unit square."""
        i = np.clip((np.asarray(u, np.float64) * self.nu).astype(np.int64), 0, self.nu - 1)
        j = np.clip((np.asarray(v, np.float64) * self.nv).astype(np.int64), 0, self.nv - 1)
        return np.take(self.density, j * self.nu + i)          # density[j, i]


# -- the searches, below the maths ----------------------------------------------------------
#: steps forward from a guide table's start before the keys left fall back to a search
GUIDE_STEPS = 2


def guide_table(cdf, starts):
    """For each bucket of keys beginning at `starts` (increasing): the last index of the
    sorted cdf whose value is ≤ the bucket's start, where last_at_most's search begins."""
    return np.searchsorted(cdf, starts, side="right") - 1


def last_at_most(cdf, keys, guide, bucket):
    """The last index i with cdf[i] ≤ key, for each key: np.searchsorted(cdf, keys,
    side="right") − 1, exactly, without a binary search per key. Each key starts at the
    guide entry of its bucket (bucket: a float whose integer part indexes guide, chosen so
    that the bucket's start is ≤ the key), steps forward while the next value is ≤ the key,
    and the few keys that are not settled after GUIDE_STEPS steps (a bucket holding many
    cells of little weight) are searched."""
    i = np.take(guide, np.asarray(bucket, np.float64).astype(np.intp), mode="clip")
    last = len(cdf) - 1
    for _ in range(GUIDE_STEPS):
        i += (np.take(cdf, i + 1, mode="clip") <= keys) & (i < last)
    after = np.take(cdf, i + 1, mode="clip")
    unsettled = np.flatnonzero((np.take(cdf, i, mode="clip") > keys) | ((after <= keys) & (i < last)))
    if len(unsettled):
        i[unsettled] = np.searchsorted(cdf, keys[unsettled], side="right") - 1
    return i
