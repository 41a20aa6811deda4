"""Choosing which light to sample: uniformly or in proportion to power (the many-light problem).

An alias table (Walker 1977, Vose's construction) draws from any discrete distribution in O(1):
one uniform picks a column, a second one decides between the column and its alias. The
probability of the light picked is part of pdf_light wherever that pdf is used.
"""
from __future__ import annotations

import numpy as np


class AliasTable:
    def __init__(self, weights):
        w = np.asarray(weights, np.float64)
        if w.ndim != 1 or len(w) == 0 or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
            raise ValueError("alias table needs finite, non-negative weights with a positive sum")
        n = len(w)
        self.pmf = w / w.sum()
        scaled = self.pmf * n
        prob = np.ones(n)
        alias = np.arange(n)
        small = [i for i in range(n) if scaled[i] < 1]
        large = [i for i in range(n) if scaled[i] >= 1]
        while small and large:
            s, g = small.pop(), large.pop()
            prob[s] = scaled[s]
            alias[s] = g
            scaled[g] -= 1 - scaled[s]
            (small if scaled[g] < 1 else large).append(g)
        # what is left is 1 up to rounding
        self.prob = prob.astype(np.float32)
        self.alias = alias.astype(np.int32)
        self.n = n

    def sample(self, u1, u2):
        """Index i with probability pmf[i], from two uniforms in [0, 1)."""
        col = np.minimum((u1 * self.n).astype(np.int64), self.n - 1)
        keep = u2 < np.take(self.prob, col)
        return np.where(keep, col, np.take(self.alias, col)).astype(np.int32)


def selection_weights(power, emitter_id, area_share, policy: str):
    """Per light primitive, the weight of picking it.

    power:      Φ of each primitive (radiance × area × π, or intensity × 4π)
    emitter_id: which scene emitter each primitive belongs to (a mesh emitter has many)
    area_share: the primitive's share of its emitter's area (1 for spheres, points, the sky)
    'uniform':  each emitter equally likely, then its triangles by area
    'power':    proportional to Φ
    """
    power = np.asarray(power, np.float64)
    if policy == "power":
        if power.sum() > 0:
            return power
        policy = "uniform"
    if policy == "uniform":
        n_emitters = len(np.unique(emitter_id))
        return np.asarray(area_share, np.float64) / n_emitters
    raise ValueError(f"unknown light selection {policy!r}")
