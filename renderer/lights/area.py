"""Area lights: the emitting triangles of meshes, rectangles, disks and cubes.

A uniform point q on the chosen triangle has p_A = 1 / area; in solid angle, as seen from
the shading point p, p(y) = p_ω = p_A · r² / cosθy (cosθy at the light; zero when it faces
away). The probability of having picked the triangle is light selection's (selection.py).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .. import sampling, vec
from .base import Light, LightHit, LightSample, mean_rgb
from .tree import LightBounds


class Gather32(NamedTuple):
    """What sample() gathers per triangle, in float32 (the precision of shading points);
    pdf() of a ray that hits the triangle reads the float64 inv_area. The fields are rows
    of one table, so that a sample gathers them all in one np.take; a field that every
    triangle shares (the normal of one rectangle, one radiance, one area) is not gathered
    at all but broadcast, as a column of shape (rows, 1)."""
    v0: np.ndarray                 # (3, n)
    e1: np.ndarray
    e2: np.ndarray
    n: np.ndarray
    radiance: np.ndarray
    inv_area: np.ndarray           # (n,) 1 / area
    offset: np.ndarray             # (n,) how far shadow rays stop short of the light

    #: the rows of each field in the table
    ROWS = ((0, 3), (3, 6), (6, 9), (9, 12), (12, 15), (15, 16), (16, 17))

    @classmethod
    def split(cls, table):
        """(rows of the fields that vary, gathered per sample; a function of the gathered
        rows giving every field, the shared ones as broadcast columns)."""
        shared = [bool(np.all(table[a:b] == table[a:b, :1])) for a, b in cls.ROWS]
        varying = np.concatenate([np.arange(a, b) for (a, b), sh in zip(cls.ROWS, shared) if not sh]
                                 + [np.zeros(0, int)])
        columns = [table[a:b, :1] if b - a > 1 else table[a, :1] for a, b in cls.ROWS]

        def fields(gathered):
            out, start = [], 0
            for (a, b), sh, col in zip(cls.ROWS, shared, columns):
                if sh:
                    out.append(col)
                else:
                    out.append(gathered[start:start + b - a] if b - a > 1 else gathered[start])
                    start += b - a
            return cls(*out)
        return np.ascontiguousarray(table[varying]), fields


@dataclass
class AreaLights(Light):
    """Every emitting triangle of the scene, float64 arrays (3, n) / (n,)."""
    of_triangle: np.ndarray        # (T,) the light of each scene triangle, −1 if none
    v0: np.ndarray                 # (3, n) vertex and edges: q = v0 + b1·e1 + b2·e2
    e1: np.ndarray
    e2: np.ndarray
    n: np.ndarray                  # (3, n) unit normal (emitting side)
    area: np.ndarray               # (n,)
    radiance: np.ndarray           # (3, n) Le
    emitter: np.ndarray            # (n,) the scene emitter (shape) of each triangle
    mag: np.ndarray                # (n,) offset scale of the triangle
    offset_scale: float
    inv_area: np.ndarray | None = field(default=None, init=False, repr=False)
    radiance32: np.ndarray | None = field(default=None, init=False, repr=False)
    table32: np.ndarray | None = field(default=None, init=False, repr=False)   # Gather32's rows
    #: the rows of table32 that differ between triangles, and how they become Gather32's fields
    varying32: np.ndarray | None = field(default=None, init=False, repr=False)
    fields32: object = field(default=None, init=False, repr=False)

    def __post_init__(self):
        self.inv_area = 1 / np.maximum(self.area, 1e-300)
        self.radiance32 = self.radiance.astype(np.float32)
        self.table32 = np.vstack((self.v0, self.e1, self.e2, self.n, self.radiance,
                                  self.inv_area, self.offset_scale * self.mag)).astype(np.float32)
        if self.count:
            self.varying32, self.fields32 = Gather32.split(self.table32)

    def __getstate__(self):
        """The lights pickle (a scene sent to worker processes) without what __post_init__
        derives, which is rebuilt where they are unpickled."""
        state = self.__dict__.copy()
        for name in ("inv_area", "radiance32", "table32", "varying32", "fields32"):
            state.pop(name, None)
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self.__post_init__()

    @property
    def count(self):
        return len(self.area)

    @property
    def power(self):
        """Φ = Le · area · π of each triangle."""
        return mean_rgb(self.radiance) * self.area * np.pi

    @property
    def share(self):
        """Each triangle's share of its emitter's area."""
        em_area = np.bincount(self.emitter, weights=self.area)
        return self.area / np.maximum(em_area[self.emitter], 1e-300)

    def bounds(self) -> LightBounds:
        """Each triangle's box, its intensity along its normal I = Le · area (= Φ / π), and
        it emits into the hemisphere of its normal (θo = 0, θe = π/2)."""
        corners = np.stack([self.v0, self.v0 + self.e1, self.v0 + self.e2])
        n = self.count
        return LightBounds(corners.min(axis=0), corners.max(axis=0), self.power / np.pi, self.n,
                           np.ones(n), np.zeros(n))

    def sample(self, p, i, u1, u2) -> LightSample:
        """q uniform on triangle i, p_ω = r² / (area · cosθy)."""
        b1, b2 = sampling.square_to_uniform_triangle(u1, u2)
        g = self.fields32(np.take(self.varying32, i, axis=1))   # every field of triangle i
        q = g.v0 + b1 * g.e1 + b2 * g.e2
        to = q - p
        dist2 = vec.dot(to, to)
        dist = np.sqrt(dist2)
        wi = to / np.where(dist > 0, dist, 1)
        cos_l = -vec.dot(wi, g.n)                       # the light's cosθy: emits on its front
        valid = (cos_l > 0) & (dist2 > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            pdf = np.where(valid, dist2.astype(np.float64, copy=False) * g.inv_area
                           / cos_l, 0)
        # the shadow ray ends just off the light, toward p: by δ of the light's coordinates
        # and by 2⁻¹⁹ of the ray's length, beyond the float32 rounding of its direction (2⁻²⁴
        # of it), which would otherwise end a long ray to a small light behind the light
        target = q + g.n * (g.offset + self.offset_scale * dist)
        Le = g.radiance * valid
        return LightSample(wi, target, True, Le, pdf, False, valid)

    def found(self, prim, sphere):
        """The light of each triangle that rays hit (−1: it emits nothing)."""
        return np.take(self.of_triangle, prim)

    def pdf(self, hit: LightHit):
        """p_ω = r² / (area · |cosθy|) of the point a ray hit on triangle hit.i."""
        with np.errstate(divide="ignore", invalid="ignore"):
            p = np.take(self.inv_area, hit.i) * hit.dist * hit.dist / np.abs(hit.cos_l)
        return np.where(np.abs(hit.cos_l) > 0, p, 0)

    def Le(self, hit: LightHit):
        """The triangle's radiance, the same every way it emits."""
        return np.take(self.radiance32, hit.i, axis=1)
