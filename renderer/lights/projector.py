"""Projectors: a perspective camera run backwards (Mitsuba 3's `projector`). A delta light at
the origin of its frame (to_world: rigid), shining along +z through an image, its irradiance
E(u, v) on the plane z = 1 in front of it. A point y seen at (x, y, z) in the light's frame
(z > 0) lies at the image coordinates of the perspective camera of the same field of view,

    u = 1/2 − x / (2 z tan(fov/2)),   v = 1/2 − a y / (2 z tan(fov/2))   (a: the aspect),

and receives from it, at distance r and angle θ off the axis,

    Le = π · scale · E(u, v) / (z² cosθ)  = π · scale · E(u, v) / (r² cos³θ),

the intensity I(ω) = π · scale · E / cos³θ of a point whose irradiance on the plane z = 1
(E = I cos³θ there) is the image's: a constant image lights a plane at z = 1 evenly. As for
a point light (point.py: this is its falloff()), p(y) is 1; outside the image (u, v ∉ [0, 1])
or behind the light nothing arrives. Φ = π · scale · ∫ E dA over the image's rectangle on
z = 1 (2 tan(fov/2) wide, 2 tan(fov/2) / a high).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import vec
from .base import mean_rgb
from .point import PointLights
from .tree import LightBounds


@dataclass
class ProjectorLights(PointLights):
    # position (3, n); intensity (3, n): π · scale, gray (PointLights' I, times falloff())
    to_local: np.ndarray           # (n, 3, 3) the rotation from the world into each frame
    tan_half: np.ndarray           # (n,) tan(fov / 2), fov along the image's x
    aspect: np.ndarray             # (n,) the image's width / height (1 for a colour)
    images: list                   # per light: a textures.Texture, or None for a colour
    colour: np.ndarray             # (3, n) the irradiance of a light without an image

    @classmethod
    def from_descs(cls, descs) -> "ProjectorLights":
        """The projector emitters of a scene description (type 'projector')."""
        rot = np.array([d.to_world[:3, :3] for d in descs], np.float64).reshape(-1, 3, 3)
        return cls(position=np.array([d.to_world[:3, 3] for d in descs], np.float64).reshape(-1, 3).T,
                   intensity=np.array([np.full(3, np.pi * d.scale) for d in descs],
                                      np.float64).reshape(-1, 3).T,
                   to_local=np.transpose(rot, (0, 2, 1)),
                   tan_half=np.tan(np.radians([d.fov / 2 for d in descs])),
                   aspect=np.array([1.0 if d.texture is None else d.texture.width / d.texture.height
                                    for d in descs]),
                   images=[d.texture for d in descs],
                   colour=np.array([np.zeros(3) if d.irradiance is None else d.irradiance
                                    for d in descs], np.float64).reshape(-1, 3).T)

    @property
    def axis(self):
        """(3, n) the unit direction of each projector's axis in the world (+z of its frame)."""
        return self.to_local[:, 2, :].T.copy()

    def mean_irradiance(self):
        """(3, n) the mean of each image (or its colour)."""
        return np.stack([self.colour[:, k] if img is None else img.mean
                         for k, img in enumerate(self.images)], axis=1).reshape(3, -1)

    @property
    def power(self):
        """Φ = π · scale · mean(E) · (2 tan(fov/2))² / a."""
        area = 4 * self.tan_half ** 2 / self.aspect
        return mean_rgb(self.intensity) * mean_rgb(self.mean_irradiance()) * area

    def bounds(self) -> LightBounds:
        """A point emitting I = π · scale · mean(E) (its intensity along the axis, for the
        image's mean) into the cone around its axis that holds the image's corners (θo, half
        the diagonal's angle), nothing past it (θe: a milliradian)."""
        p = self.position
        half_diagonal = np.arctan(self.tan_half * np.sqrt(1 + 1 / self.aspect ** 2))
        return LightBounds(p.copy(), p.copy(),
                           mean_rgb(self.intensity) * mean_rgb(self.mean_irradiance()),
                           self.axis, np.cos(half_diagonal),
                           np.full(self.count, np.cos(1e-3)))

    def falloff(self, i, wi):
        """I(ω) / (π · scale) toward the shading points that see lights i along wi (3, N):
        E(u, v) / cos³θ, a colour (3, N); zero outside the image and behind the light."""
        local = np.einsum("nij,jn->in", np.take(self.to_local, i, 0), -wi)
        z = local[2]
        front = z > 0
        with np.errstate(divide="ignore", invalid="ignore"):
            k = 0.5 / (np.where(front, z, 1) * np.take(self.tan_half, i))
            uv = np.stack((0.5 - k * local[0], 0.5 - k * np.take(self.aspect, i) * local[1]))
        inside = front & np.all((uv >= 0) & (uv <= 1), axis=0)
        E = np.zeros((3, len(i)))
        for light in np.unique(i[inside]):
            on = np.flatnonzero(inside & (i == light))
            img = self.images[light]
            E[:, on] = (np.repeat(self.colour[:, light:light + 1], len(on), 1) if img is None
                        else img.eval(uv[:, on].astype(np.float32)))
        cos = np.where(inside, z, 1) / np.maximum(np.sqrt(vec.dot(local, local)), 1e-300)
        return E / (cos * cos * cos)
