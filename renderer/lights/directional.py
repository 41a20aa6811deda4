"""Directional lights (Mitsuba 3's `directional`): light from infinitely far away, arriving
at every point from one direction −d with irradiance E on a surface facing it. A delta
light: Le stands for E, p(y) is 1 (p = P(light)), and the shadow ray goes to infinity. Its power, for light selection, is what crosses the scene's bounding
disc: Φ = E · πR² (Mitsuba's sample_ray weight)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import LightSample, LightsWithoutShape, mean_rgb
from .tree import FarBounds


@dataclass
class DirectionalLights(LightsWithoutShape):
    direction: np.ndarray          # (3, n) float64 unit direction the light travels along
    irradiance: np.ndarray         # (3, n) float64 E
    bound_radius: float            # the scene's bounding sphere, for the power
    infinite = True

    @classmethod
    def from_descs(cls, descs, bound_radius) -> "DirectionalLights":
        """The directional emitters of a scene description (type 'directional')."""
        return cls(direction=np.array([d.direction for d in descs], np.float64).reshape(-1, 3).T,
                   irradiance=np.array([d.irradiance for d in descs], np.float64).reshape(-1, 3).T,
                   bound_radius=bound_radius)

    @property
    def count(self):
        return self.direction.shape[1]

    @property
    def power(self):
        """Φ = E · πR² through the scene's bounding disc."""
        r = max(self.bound_radius, 1e-6)
        return mean_rgb(self.irradiance) * np.pi * r * r

    def far_bounds(self) -> FarBounds:
        """For the light tree's first choice: E of each light and the direction to it, −d."""
        return FarBounds(mean_rgb(self.irradiance), -self.direction.copy())

    def sample(self, p, i, u1, u2) -> LightSample:
        wi = -np.take(self.direction, i, 1)
        E = np.take(self.irradiance, i, 1).astype(np.float32)
        return LightSample(wi, p + wi, False, E, np.ones(len(i)), True, True)
