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
        #: the density of each cell in (u, v)
        self.density = w / total * (self.nu * self.nv)

    def sample(self, u1, u2):
        """(u, v) in [0, 1)² and their density p(u, v), from two uniforms: u1 picks the row
        (v), u2 the column (u)."""
        u1 = np.asarray(u1, np.float64)
        u2 = np.asarray(u2, np.float64)
        j = np.clip(np.searchsorted(self.cdf_v, u1, side="right") - 1, 0, self.nv - 1)
        lo, hi = self.cdf_v[j], self.cdf_v[j + 1]
        dv = np.clip((u1 - lo) / np.where(hi > lo, hi - lo, 1.0), 0.0, 1.0)
        k = np.searchsorted(self.flat_u, j + u2, side="right") - 1
        i = np.clip(k - j * (self.nu + 1), 0, self.nu - 1)
        lo, hi = self.cdf_u[j, i], self.cdf_u[j, i + 1]
        du = np.clip((u2 - lo) / np.where(hi > lo, hi - lo, 1.0), 0.0, 1.0)
        one = np.nextafter(1.0, 0.0)
        u = np.minimum((i + du) / self.nu, one)
        v = np.minimum((j + dv) / self.nv, one)
        return u, v, self.density[j, i]

    def pdf(self, u, v):
        """p(u, v) of points of the unit square."""
        i = np.clip((np.asarray(u, np.float64) * self.nu).astype(np.int64), 0, self.nu - 1)
        j = np.clip((np.asarray(v, np.float64) * self.nv).astype(np.int64), 0, self.nv - 1)
        return self.density[j, i]
