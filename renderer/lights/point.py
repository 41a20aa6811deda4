"""Point lights: a delta light, reached only by light sampling. Le stands for I / r² and
the pdf is the selection probability alone (the direction is certain)."""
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
    pmf: np.ndarray | None = None  # (n,) P(select), once selected()
    delta = True

    @property
    def count(self):
        return self.position.shape[1]

    @property
    def power(self):
        """Φ = I · 4π of each point light."""
        return mean_rgb(self.intensity) * 4 * np.pi

    def bounds(self) -> LightBounds:
        """A point; it emits into every direction (θo = π)."""
        return LightBounds.omnidirectional(self.position.copy(), self.position.copy(), self.power)

    def sample(self, p, i, u1, u2) -> LightSample:
        pos = np.take(self.position, i, 1)
        to = pos - p
        dist2 = vec.dot(to, to)
        valid = dist2 > 0
        wi = to / np.sqrt(np.where(valid, dist2, 1))
        I = np.take(self.intensity, i, 1)
        Le = (I / np.where(valid, dist2, 1)).astype(np.float32, copy=False) * valid
        return LightSample(wi, pos, True, Le, np.take(self.pmf, i), True, valid)
