"""Area lights: the emitting triangles of meshes, rectangles, disks and cubes.

A uniform point q on the chosen triangle has p_A = 1 / area; in solid angle, as seen from
the shading point p, p_ω = p_A · r² / cosθy (cosθy at the light; zero when it faces away).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np

from .. import sampling, vec
from .base import LightSample, mean_rgb
from .tree import LightBounds


class Gather32(NamedTuple):
    """What sample() gathers per triangle, in float32 (the precision of shading points);
    pdf_light of a ray that hits the triangle reads the float64 pmf_per_area."""
    v0: np.ndarray                 # (3, n)
    e1: np.ndarray
    e2: np.ndarray
    n: np.ndarray
    radiance: np.ndarray
    pmf_per_area: np.ndarray       # (n,) P(select) / area
    offset: np.ndarray             # (n,) how far shadow rays stop short of the light


@dataclass
class AreaLights:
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
    pmf: np.ndarray | None = None  # (n,) P(select), once selected()
    delta = False
    pmf_per_area: np.ndarray | None = field(default=None, init=False, repr=False)
    gather: Gather32 | None = field(default=None, init=False, repr=False)

    def __post_init__(self):
        if self.pmf is None:
            return
        self.pmf_per_area = self.pmf / np.maximum(self.area, 1e-300)
        f32 = lambda a: np.asarray(a, np.float32)          # noqa: E731
        self.gather = Gather32(f32(self.v0), f32(self.e1), f32(self.e2), f32(self.n),
                               f32(self.radiance), f32(self.pmf_per_area),
                               f32(self.offset_scale * self.mag))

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

    def selected(self, pmf):
        return replace(self, pmf=pmf)

    def bounds(self) -> LightBounds:
        """Each triangle's box; it emits into the hemisphere of its normal (θo = 0, θe = π/2)."""
        corners = np.stack([self.v0, self.v0 + self.e1, self.v0 + self.e2])
        n = self.count
        return LightBounds(corners.min(axis=0), corners.max(axis=0), self.power, self.n,
                           np.ones(n), np.zeros(n))

    def sample(self, p, i, u1, u2) -> LightSample:
        """q uniform on triangle i, p_ω = P(select) / area · r² / cosθy."""
        g = self.gather
        b1, b2 = sampling.square_to_uniform_triangle(u1, u2)
        v0, e1, e2, nl = (np.take(a, i, axis=1) for a in (g.v0, g.e1, g.e2, g.n))
        q = v0 + b1 * e1 + b2 * e2
        to = q - p
        dist2 = vec.dot(to, to)
        dist = np.sqrt(dist2)
        wi = to / np.where(dist > 0, dist, 1)
        cos_l = -vec.dot(wi, nl)                        # the light's cosθy: emits on its front
        valid = (cos_l > 0) & (dist2 > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            pdf = np.where(valid, dist2.astype(np.float64, copy=False) * np.take(g.pmf_per_area, i)
                           / cos_l, 0)
        target = q + nl * np.take(g.offset, i)          # just off the light, toward p
        Le = np.take(g.radiance, i, axis=1) * valid
        return LightSample(wi, target, True, Le, pdf, False, valid)

    def pdf_light(self, i, origin=None, dist=None, cos_l=None):
        """p_ω = P(select) / area · r² / |cosθy| of the point a ray hit on triangle i."""
        with np.errstate(divide="ignore", invalid="ignore"):
            p = np.take(self.pmf_per_area, i) * dist * dist / np.abs(cos_l)
        return np.where(np.abs(cos_l) > 0, p, 0)
