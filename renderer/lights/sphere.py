"""Sphere lights, sampled inside the cone they subtend (uniform in solid angle), which
never wastes a sample on the far side: p_ω = 1 / (2π(1 − cosθmax)), sin²θmax = r² / d².

A sphere with inward normals (lit from inside) is sampled by area instead: uniform points,
p_ω = r²_pq / (4πR² cosθy). All in float64: the cone of a small far sphere is too narrow
for float32.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import sampling, vec
from .base import LightSample, Lights, mean_rgb
from .tree import LightBounds


@dataclass
class SphereLights(Lights):
    """Every emitting sphere of the scene, float64 arrays (3, n) / (n,)."""
    of_sphere: np.ndarray          # (S,) the light of each scene sphere, −1 if none
    center: np.ndarray             # (3, n)
    radius: np.ndarray             # (n,)
    radiance: np.ndarray           # (3, n) Le
    emitter: np.ndarray            # (n,) the scene emitter of each sphere
    flip: np.ndarray               # (n,) bool: normals inward (emits into the sphere)
    inset: float                   # depth of the traced icosphere inside the sphere, relative
    #                                (0: spheres traced analytically, no icosphere)
    offset_scale: float
    pmf: np.ndarray | None = None  # (n,) P(select), once selected()
    delta = False
    #: what sample() gathers per sphere, once selected(): the rows of SAMPLE_ROWS, float64
    table: np.ndarray | None = field(default=None, init=False, repr=False)
    radiance32: np.ndarray | None = field(default=None, init=False, repr=False)
    any_flip: bool = field(default=False, init=False, repr=False)

    #: the rows of `table`: centre (3), r, r², the r² that a point must exceed to lie
    #: outside, how far shadow rays stop short of the sphere (δ of its coordinates; and
    #: 2⁻¹⁹ of the ray's length, added in sample), P(select)
    SAMPLE_ROWS = 8

    def __post_init__(self):
        if self.pmf is None:
            return
        r2 = self.radius * self.radius
        self.table = np.vstack((self.center, self.radius, r2, r2 * (1 + 1e-9),
                                self.offset_scale * (vec.max_abs_component(self.center) + self.radius),
                                self.pmf))
        self.radiance32 = self.radiance.astype(np.float32)
        self.any_flip = bool(np.any(self.flip))

    @property
    def count(self):
        return len(self.radius)

    @property
    def power(self):
        """Φ = Le · 4πr² · π of each sphere."""
        return mean_rgb(self.radiance) * 4 * np.pi * self.radius ** 2 * np.pi

    def bounds(self) -> LightBounds:
        """Each sphere's box; it emits into every direction (θo = π)."""
        r = self.radius[None, :]
        return LightBounds.omnidirectional(self.center - r, self.center + r, self.power)

    def sample(self, p, i, u1, u2) -> LightSample:
        g = np.take(self.table, i, 1)              # the rows of SAMPLE_ROWS of sphere i
        c, r, r2, r2_outside, offset, pmf = g[0:3], g[3], g[4], g[5], g[6], g[7]
        p = p.astype(np.float64, copy=False)       # exact; once, not inside every operation
        to = c - p
        dc2 = vec.dot(to, to)
        dc = np.sqrt(dc2)
        outside = dc2 > r2_outside
        axis = to / np.where(dc > 0, dc, 1)
        # the cone the sphere subtends: sin²θmax = r²/d², 1 − cosθmax = sin² / (1 + cosθmax)
        sin2 = np.minimum(r2 / np.where(outside, dc2, 1), 1)
        cos_max = np.sqrt(1 - sin2)
        omc = sin2 / (1 + cos_max)
        s, t = vec.onb(axis)
        wl = sampling.square_to_uniform_cone(u1, u2, omc)
        wi = vec.to_world(wl, s, t, axis)
        # first intersection of p + τ wi with the sphere (tangent rays clamp to the tangent)
        b = vec.dot(wi, to)
        tau = b - np.sqrt(np.maximum(b * b - (dc2 - r2), 0))
        q = p + tau * wi
        nl = (q - c) / r[None, :]
        pdf = sampling.pdf_uniform_cone(omc)
        valid = outside & (omc > 0)
        # the shadow ray ends just off the sphere, toward p: by δ of the sphere's coordinates
        # and by 2⁻¹⁹ of the ray's length τ, beyond the float32 rounding of its direction
        # (2⁻²⁴ τ), which would otherwise put the end of a long ray inside a small sphere
        target = q + nl * (offset + self.offset_scale * tau)
        pdf = np.where(valid, pdf, 0)
        if self.any_flip and (flip := np.take(self.flip, i)).any():
            # a sphere lit from inside: uniform points on its area, p_ω = r²_pq / (A cosθy)
            w = sampling.square_to_uniform_sphere(u1, u2).astype(np.float64)
            qa = c + r * w
            na = -w                                       # inward normal
            toa = qa - p
            d2 = vec.dot(toa, toa)
            wia = toa / np.sqrt(np.where(d2 > 0, d2, 1))
            cos_l = -vec.dot(wia, na)
            # inside, with room for the rounding of points on the sphere itself
            inside = dc2 < r2 * (1 + 1e-4)
            ok = inside & (cos_l > 0) & (d2 > 0)
            with np.errstate(divide="ignore", invalid="ignore"):
                pdfa = np.where(ok, d2 / (4 * np.pi * r * r * cos_l), 0)
            # the shadow ray ends inside the inscribed icosphere (if traced), or it would hit it
            ta = qa + na * np.maximum(offset, self.inset * r)
            wi, target = np.where(flip, wia, wi), np.where(flip, ta, target)
            pdf, valid = np.where(flip, pdfa, pdf), np.where(flip, ok, valid)
        Le = np.take(self.radiance32, i, 1) * valid
        return LightSample(wi, target, True, Le, pdf * pmf, False, valid)

    def pdf_light(self, i, origin, dist=None, cos_l=None):
        """P(select) / (2π(1 − cosθmax)) as seen from the ray origin (3, N); for a sphere
        lit from inside, P(select) · r² / (4π R² |cosθy|) at the point hit."""
        c = np.take(self.center, i, 1)
        r = np.take(self.radius, i)
        to = c - origin
        dc2 = vec.dot(to, to)
        sin2 = np.minimum(r * r / np.maximum(dc2, 1e-300), 1)
        omc = sin2 / (1 + np.sqrt(1 - sin2))
        outside = dc2 > r * r * (1 + 1e-9)
        pmf = np.take(self.pmf, i)
        p = np.where(outside & (omc > 0), pmf * sampling.pdf_uniform_cone(np.maximum(omc, 1e-300)), 0)
        flip = np.take(self.flip, i)
        if flip.any() and dist is not None:
            with np.errstate(divide="ignore", invalid="ignore"):
                pa = pmf * dist * dist / (4 * np.pi * r * r * np.abs(cos_l))
            inside = dc2 < r * r * (1 + 1e-4)
            p = np.where(flip, np.where(inside & (np.abs(cos_l) > 0), pa, 0), p)
        return p
