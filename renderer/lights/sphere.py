"""Sphere lights, sampled inside the cone they subtend (uniform in solid angle), which
never wastes a sample on the far side: p_ω = 1 / (2π(1 − cosθmax)), sin²θmax = r² / d².

The direction is sampled in float32 from quantities that keep their relative precision
however small and far the sphere: the vector d to the centre (a float64 difference, rounded
once), 1 − cosθmax = sin²θmax / (1 + cosθmax), sinθ from (1 − cosθ)(1 + cosθ), and the distance
to the sphere along the sampled direction from the angles alone (sample below); the pdf is
float64. A sphere with inward normals (lit from inside) is sampled by area instead, in
float64: uniform points, p_ω = r²_pq / (4πR² cosθy). These are p(y): the probability of
having picked the sphere is light selection's (selection.py).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import sampling, vec
from .base import Light, LightHit, LightSample, mean_rgb
from .tree import LightBounds


@dataclass
class SphereLights(Light):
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
    #: what sample() gathers per sphere besides the centre: `table32` r² and how far shadow
    #: rays stop short of the sphere (δ of its coordinates; 2⁻¹⁹ of the ray's length is
    #: added in sample)
    table32: np.ndarray | None = field(default=None, init=False, repr=False)
    radiance32: np.ndarray | None = field(default=None, init=False, repr=False)
    any_flip: bool = field(default=False, init=False, repr=False)

    def __post_init__(self):
        self.table32 = np.vstack((self.radius * self.radius, self.offset_scale
                                  * (vec.max_abs_component(self.center) + self.radius))).astype(np.float32)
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
        """Each sphere's box; it emits I = Le · πr² (= Φ / 4π) into every direction (θo = π)."""
        r = self.radius[None, :]
        return LightBounds.omnidirectional(self.center - r, self.center + r, self.power / (4 * np.pi))

    def sample(self, p, i, u1, u2) -> LightSample:
        c = np.take(self.center, i, 1)
        r2, offset = np.take(self.table32, i, 1)
        to64 = c - p                               # float64: exact enough for any sphere
        to = to64.astype(np.float32)
        dc2 = vec.dot(to, to)
        outside = dc2 > r2
        dc = np.sqrt(dc2)
        axis = to / np.where(dc > 0, dc, 1)
        # the cone the sphere subtends: sin²θmax = r²/d², 1 − cosθmax = sin² / (1 + cosθmax)
        sin2 = np.minimum(r2 / np.where(outside, dc2, 1), 1)
        omc = sin2 / (1 + np.sqrt(1 - sin2))
        s, t = vec.onb(axis)
        wi = vec.to_world(sampling.square_to_uniform_cone(u1, u2, omc), s, t, axis)
        # the near crossing of p + τ wi with the sphere, θ from the axis: τ = d (cosθ − √(sin²θmax
        # − sin²θ)), where sin²θmax − sin²θ = (1 − cosθmax)(1 − u1)(2 − (1 − cosθmax)(1 + u1))
        # (1 − cosθ = u1 (1 − cosθmax)) has no cancellation
        tau = dc * ((1 - u1 * omc) - np.sqrt(np.maximum(omc * (1 - u1) * (2 - omc * (1 + u1)), 0)))
        q = p + tau * wi
        valid = outside & (omc > 0)
        pdf = np.where(valid, sampling.pdf_uniform_cone(np.where(valid, omc, 1).astype(np.float64)), 0)
        # the shadow ray ends just off the sphere, toward p (normal (q − c)/r = (τ wi − d)/r):
        # by δ of the sphere's coordinates and by 2⁻¹⁹ of the ray's length τ, beyond the
        # float32 rounding of its direction (2⁻²⁴ τ), which would otherwise put the end of a
        # long ray inside a small sphere
        nl = tau * wi - to
        nl /= np.sqrt(np.maximum(vec.dot(nl, nl), np.float32(1e-38)))
        target = q + nl * (offset + np.float32(self.offset_scale) * tau)
        if self.any_flip and (flip := np.take(self.flip, i)).any():
            # a sphere lit from inside: uniform points on its area, p_ω = r²_pq / (A cosθy)
            w = sampling.square_to_uniform_sphere(u1, u2).astype(np.float64)
            r = np.take(self.radius, i)
            qa = c + r * w
            na = -w                                       # inward normal
            toa = qa - p.astype(np.float64)
            d2 = vec.dot(toa, toa)
            wia = toa / np.sqrt(np.where(d2 > 0, d2, 1))
            cos_l = -vec.dot(wia, na)
            # inside, with room for the rounding of points on the sphere itself
            inside = vec.dot(to64, to64) < r * r * (1 + 1e-4)
            ok = inside & (cos_l > 0) & (d2 > 0)
            with np.errstate(divide="ignore", invalid="ignore"):
                pdfa = np.where(ok, d2 / (4 * np.pi * r * r * cos_l), 0)
            # the shadow ray ends inside the inscribed icosphere (if traced), or it would hit it
            ta = qa + na * np.maximum(offset.astype(np.float64), self.inset * r)
            wi, target = np.where(flip, wia, wi), np.where(flip, ta, target)
            pdf, valid = np.where(flip, pdfa, pdf), np.where(flip, ok, valid)
        Le = np.take(self.radiance32, i, 1) * valid
        return LightSample(wi, target, True, Le, pdf, False, valid)

    def found(self, prim, sphere):
        """The light of each sphere that rays hit (−1: none, or no sphere)."""
        if sphere is None:
            return None
        return np.where(sphere >= 0, np.take(self.of_sphere, sphere), -1)

    def pdf(self, hit: LightHit):
        """1 / (2π(1 − cosθmax)) as seen from the ray origin; for a sphere lit from inside,
        r² / (4π R² |cosθy|) at the point hit."""
        i, dist, cos_l = hit.i, hit.dist, hit.cos_l
        c = np.take(self.center, i, 1)
        r = np.take(self.radius, i)
        to = c - hit.origin.astype(np.float64, copy=False)
        dc2 = vec.dot(to, to)
        sin2 = np.minimum(r * r / np.maximum(dc2, 1e-300), 1)
        omc = sin2 / (1 + np.sqrt(1 - sin2))
        outside = dc2 > r * r * (1 + 1e-9)
        p = np.where(outside & (omc > 0), sampling.pdf_uniform_cone(np.maximum(omc, 1e-300)), 0)
        flip = np.take(self.flip, i)
        if flip.any():
            with np.errstate(divide="ignore", invalid="ignore"):
                pa = dist * dist / (4 * np.pi * r * r * np.abs(cos_l))
            inside = dc2 < r * r * (1 + 1e-4)
            p = np.where(flip, np.where(inside & (np.abs(cos_l) > 0), pa, 0), p)
        return p

    def Le(self, hit: LightHit):
        """The sphere's radiance, the same every way it emits."""
        return np.take(self.radiance32, hit.i, axis=1)
