"""The constant environment: radiance Le from every direction, sampled uniformly on the
sphere, p_ω = 1 / 4π. Its shadow rays go to infinity. (An image of the sky: envmap.py.)"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import sampling
from .base import LightSample, Lights, mean_rgb


@dataclass
class EnvironmentLight(Lights):
    radiance: np.ndarray           # (3,) float64 Le
    bound_radius: float            # the scene's bounding sphere, for the sky's power
    pmf: np.ndarray | None = None  # (1,) P(select), once selected()
    delta = False
    count = 1

    @property
    def power(self):
        """Φ = Le · π · πR²: the radiance through the scene's bounding disk."""
        r = max(self.bound_radius, 1e-6)
        return np.array([mean_rgb(self.radiance.reshape(3, 1))[0] * np.pi * np.pi * r * r])

    emitter = np.array([-1])
    share = np.ones(1)

    def sample(self, p, i, u1, u2) -> LightSample:
        wi = sampling.square_to_uniform_sphere(u1, u2).astype(np.float64, copy=False)
        n = p.shape[1]
        Le = np.broadcast_to(self.radiance.reshape(3, 1), (3, n)).astype(np.float32, copy=False)
        pdf = np.full(n, float(self.pmf[0]) / (4 * np.pi))
        return LightSample(wi, p + wi, False, Le, pdf, False, True)

    def pdf_light(self, i, origin=None, dist=None, cos_l=None):
        """P(select) / 4π for every ray that leaves the scene."""
        return np.full(len(i), float(self.pmf[0]) / (4 * np.pi))

    def pdf_escaped(self, n, direction=None):
        """P(select) / 4π of n rays that leave the scene, whatever their direction."""
        return self.pdf_light(np.zeros(n, np.int32))

    def Le(self, d):
        """The radiance arriving from directions d (3, N): Le, the same from everywhere."""
        return self.radiance.astype(np.float32, copy=False).reshape(3, 1)
