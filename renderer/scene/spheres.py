"""Spheres traced analytically: the exact ray–sphere intersection, for scenes with few spheres.

A point o + t·d of a ray lies on the sphere |x − c| = r where (oc = o − c)

    |oc + t·d|² = r²   ⇔   (d·d) t² + 2 (oc·d) t + (oc·oc − r²) = 0.

Solved geometrically (the precise form of pbrt-v4, §6.8.1 of Physically Based Rendering): the
line comes closest to the centre at t₀ = −(oc·d)/(d·d), at the distance ℓ = |oc + t₀·d|, and
the sphere cuts it in a chord of half-length √(r² − ℓ²) (none if ℓ > r), so

    t = t₀ ∓ √((r² − ℓ²) / (d·d)).

Which root: a ray that leaves a surface starts just off it, on the side it goes to
(Scene.spawn), so the sign of oc·oc − r² tells where the origin is, robustly:
  outside (> 0): the near root. The product of the roots, (oc·oc − r²)/(d·d), is > 0, so
      both roots are > 0 (the sphere lies ahead) or both < 0 (behind: no hit). A ray leaving
      the outside of a sphere therefore never finds it again (no self-hit);
  inside (< 0): the far root, the one > 0 (the product is < 0: the near root is behind).
      A ray inside a sphere always finds its surface (no leak).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import vec


def first_crossing(o, d, c, r):
    """t of the ray o + t·d (float64 (3, n), d of any length) crossing the sphere (c (3, 1),
    r): the near root from outside, the far root from inside; ∞ where the line misses the
    sphere. t ≤ 0: the sphere lies behind the origin."""
    oc = o - c
    dd = vec.dot(d, d)
    t0 = -vec.dot(oc, d) / dd             # closest approach of the line to the centre
    f = oc + t0 * d                       # ... the centre to that closest point
    h2 = (r * r - vec.dot(f, f)) / dd     # (half the chord)², in units of t
    half = np.sqrt(np.maximum(h2, 0))
    outside = vec.dot(oc, oc) > r * r
    t = np.where(outside, t0 - half, t0 + half)
    return np.where(h2 >= 0, t, np.inf)


@dataclass
class AnalyticSpheres:
    """The scene's spheres for Scene.intersect and Scene.occluded: each is tested exactly
    (first_crossing, float64) on the rays that may meet it, which a conservative float32
    test picks out first (speed machinery, below)."""
    center: np.ndarray          # (3, S) float64
    radius: np.ndarray          # (S,) float64
    #: float32 centres (S, 3) and r² + K·m² of the cull (_candidates)
    cull_center: np.ndarray = field(init=False, repr=False)
    cull_limit: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        m2 = np.max(np.abs(self.center), axis=0) ** 2
        self.cull_center = self.center.astype(np.float32).T.copy()
        self.cull_limit = (self.radius ** 2 + self.CULL_MARGIN * m2).astype(np.float32)

    def closest(self, o, d, tmax):
        """(sphere, t): the sphere each ray (float32 (3, N)) meets first within (0, tmax)
        and its t (float64), or (−1, tmax) where none is nearer than tmax."""
        sphere = np.full(o.shape[1], -1, np.int32)
        t = np.array(tmax, np.float64)
        for s, cand in self._candidates(o, d):
            ts = first_crossing(vec.cols(o, cand).astype(np.float64),
                                vec.cols(d, cand).astype(np.float64),
                                self.center[:, s:s + 1], self.radius[s])
            nearer = (ts > 0) & (ts < t[cand])
            on = cand[nearer]
            t[on] = ts[nearer]
            sphere[on] = s
        return sphere, t

    def blocked(self, o, d, tfar):
        """True where a sphere lies on o + t·d, 0 < t < tfar (float32 (3, N), (N,))."""
        out = np.zeros(o.shape[1], bool)
        for s, cand in self._candidates(o, d):
            ts = first_crossing(vec.cols(o, cand).astype(np.float64),
                                vec.cols(d, cand).astype(np.float64),
                                self.center[:, s:s + 1], self.radius[s])
            out[cand[(ts > 0) & (ts < tfar[cand])]] = True
        return out

    # -- speed machinery ---------------------------------------------------------------
    #: the cull's margin, relative to dd·(cc + m²): 128 float32 ulps, several times the
    #: worst rounding error of its float32 arithmetic (≈ 21 ulps, from c, oc and the dots)
    CULL_MARGIN = 2.0 ** -17

    def _candidates(self, o, d):
        """For each sphere s, (s, the rays whose line may pass within r of its centre): a
        float32 test of the squared distance of the line from the centre, dd·ℓ² = dd·cc − b²
        (cc = oc·oc, b = oc·d, dd = d·d), against r² with CULL_MARGIN·(cc + m²) added
        (m = max|c|): every ray the exact test could find is kept."""
        c32, limit = self.cull_center, self.cull_limit
        keep = np.float32(1 - self.CULL_MARGIN)
        dd = vec.dot(d, d)
        oc = np.empty_like(o)
        b = np.empty(o.shape[1], np.float32)
        cc = np.empty_like(b)
        tmp = np.empty_like(b)
        for s in range(len(self.radius)):
            np.subtract(o, c32[s][:, None], out=oc)
            np.multiply(oc[0], d[0], out=b)
            b += np.multiply(oc[1], d[1], out=tmp)
            b += np.multiply(oc[2], d[2], out=tmp)
            np.multiply(oc[0], oc[0], out=cc)
            cc += np.multiply(oc[1], oc[1], out=tmp)
            cc += np.multiply(oc[2], oc[2], out=tmp)
            # dd·ℓ² ≤ dd·(r² + margin)  ⇔  b² ≥ dd·(cc·(1 − K) − r² − K·m²)
            cc *= keep
            cc -= limit[s]
            cc *= dd
            np.multiply(b, b, out=b)
            cand = np.flatnonzero(b > cc)      # (a zero direction, dd = 0, is no candidate)
            if len(cand):
                yield s, cand
