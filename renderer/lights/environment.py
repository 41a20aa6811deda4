"""The constant environment: radiance Le from every direction, sampled uniformly on the
sphere, p_ω = 1 / 4π. Its shadow rays go to infinity. (An image of the sky: envmap.py.)"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import sampling
from .base import Light, LightHit, LightSample, mean_rgb
from .tree import FarBounds


@dataclass
class EnvironmentLight(Light):
    radiance: np.ndarray           # (3,) float64 Le
    bound_radius: float            # the scene's bounding sphere, for the sky's power
    infinite = True
    count = 1

    @property
    def power(self):
        """Φ = Le · π · πR²: the radiance through the scene's bounding disk."""
        r = max(self.bound_radius, 1e-6)
        return np.array([mean_rgb(self.radiance.reshape(3, 1))[0] * np.pi * np.pi * r * r])

    emitter = np.array([-1])

    def far_bounds(self) -> FarBounds:
        """For the light tree's first choice: Le, the same from every direction, sampled
        with p = 1 / 4π."""
        return FarBounds(mean_rgb(self.radiance.reshape(3, 1)), None, np.array([1 / (4 * np.pi)]))

    def sample(self, p, i, u1, u2) -> LightSample:
        wi = sampling.square_to_uniform_sphere(u1, u2).astype(np.float64, copy=False)
        n = p.shape[1]
        Le = np.broadcast_to(self.radiance.reshape(3, 1), (3, n)).astype(np.float32, copy=False)
        return LightSample(wi, p + wi, False, Le, np.full(n, 1 / (4 * np.pi)), False, True)

    def found(self, prim, sphere):
        return None                       # no surface: every ray that escapes finds the sky

    def pdf(self, hit: LightHit):
        """1 / 4π for every ray that leaves the scene, whatever its direction."""
        return np.full(len(hit.i), 1 / (4 * np.pi))

    def Le(self, hit: LightHit):
        """The radiance arriving along every ray that escapes: Le, the same from everywhere."""
        return self.radiance.astype(np.float32, copy=False).reshape(3, 1)
