"""Point lights: a delta light, reached only by light sampling. Le stands for I(ω) / r² and
p(y) is 1 (the direction is certain): p = P(light). I(ω) = I · falloff(ω); a point light
has none (falloff 1), a spot (spot.py) is a point light whose falloff() narrows it to a
beam."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import vec
from .base import LightSample, LightsWithoutShape, mean_rgb
from .tree import LightBounds


@dataclass
class PointLights(LightsWithoutShape):
    position: np.ndarray           # (3, n) float64
    intensity: np.ndarray          # (3, n) float64 I

    @property
    def count(self):
        return self.position.shape[1]

    @property
    def power(self):
        """Φ = I · 4π of each point light."""
        return mean_rgb(self.intensity) * 4 * np.pi

    def bounds(self) -> LightBounds:
        """A point; it emits I (= Φ / 4π) into every direction (θo = π)."""
        return LightBounds.omnidirectional(self.position.copy(), self.position.copy(),
                                           mean_rgb(self.intensity))

    def falloff(self, i, wi):
        """The factor of I toward the shading points, which see lights i along wi (3, N):
        (N,) or a colour (3, N); None: 1 every way."""
        return None

    def sample(self, p, i, u1, u2) -> LightSample:
        pos = np.take(self.position, i, 1)
        to = pos - p
        dist2 = vec.dot(to, to)
        valid = dist2 > 0
        wi = to / np.sqrt(np.where(valid, dist2, 1))
        I = np.take(self.intensity, i, 1)
        fall = self.falloff(i, wi)
        if fall is not None:                                 # I(ω) = I · falloff(ω)
            valid &= np.any(np.atleast_2d(fall) > 0, axis=0)
            I = I * fall
        Le = (I / np.where(valid, dist2, 1)).astype(np.float32, copy=False) * valid
        return LightSample(wi, pos, True, Le, np.ones(len(valid)), True, valid)
