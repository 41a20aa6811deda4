"""The isotropic GGX (Trowbridge-Reitz) microfacet distribution with separable Smith masking.

D(m) = α² / (π (sin²θm + α² cos²θm)²)            — written with sin² = mx² + my², exact
                                                     near the normal even for α = 0.01
G1(v) = 2 / (1 + √(1 + α² tan²θv))                — zero where v·m and v·n disagree
Visible normals (Heitz 2018): m ~ D_v(m) = G1(v) max(0, v·m) D(m) / cosθv.
"""
from __future__ import annotations

import numpy as np

from .. import vec

PI = np.float32(np.pi)


class GGX:
    def __init__(self, alpha: float):
        self.alpha = np.float32(alpha)
        self.a2 = np.float32(alpha * alpha)

    def D(self, m):
        s2 = m[0] * m[0] + m[1] * m[1]
        c2 = m[2] * m[2]
        den = s2 + self.a2 * c2
        with np.errstate(divide="ignore", invalid="ignore"):
            d = self.a2 / (PI * den * den)
        return np.where((m[2] > 0) & (den > 0), d, 0).astype(np.float32, copy=False)

    def G1(self, v, m):
        s2 = v[0] * v[0] + v[1] * v[1]
        c2 = v[2] * v[2]
        with np.errstate(divide="ignore", invalid="ignore"):
            tan2 = s2 / c2
            g = 2 / (1 + np.sqrt(1 + self.a2 * tan2))
        same_side = vec.dot(v, m) * v[2] > 0
        return np.where(same_side & (c2 > 0), g, 0).astype(np.float32, copy=False)

    def sample_visible(self, v, u1, u2):
        """A microfacet normal m with density D_v(m) (v must be above the surface)."""
        a = self.alpha
        # stretch the view vector into the hemisphere configuration
        vh = vec.normalize(np.stack((a * v[0], a * v[1], v[2])))
        lensq = vh[0] * vh[0] + vh[1] * vh[1]
        inv = np.where(lensq > 0, 1 / np.sqrt(np.where(lensq > 0, lensq, 1)), 0)
        t1 = np.stack((np.where(lensq > 0, -vh[1] * inv, 1), vh[0] * inv, np.zeros_like(lensq)))
        t2 = vec.cross(vh, t1)
        # a uniform disk point, squeezed onto the visible half of the projected hemisphere
        r = np.sqrt(u1)
        phi = np.float32(2 * np.pi) * u2
        p1 = r * np.cos(phi)
        p2 = r * np.sin(phi)
        s = 0.5 * (1 + vh[2])
        p2 = (1 - s) * np.sqrt(np.maximum(0, 1 - p1 * p1)) + s * p2
        p3 = np.sqrt(np.maximum(0, 1 - p1 * p1 - p2 * p2))
        nh = p1 * t1 + p2 * t2 + p3 * vh
        # unstretch
        m = np.stack((a * nh[0], a * nh[1], np.maximum(nh[2], 0)))
        return vec.normalize(m).astype(np.float32, copy=False)

    def pdf_visible(self, v, m):
        """D_v(m) = G1(v, m) max(0, v·m) D(m) / cosθv."""
        with np.errstate(divide="ignore", invalid="ignore"):
            p = self.G1(v, m) * np.maximum(vec.dot(v, m), 0) * self.D(m) / v[2]
        return np.where(v[2] > 0, p, 0).astype(np.float32, copy=False)
