"""Spot lights: a point light whose intensity falls off with the angle θ from its axis
(Mitsuba 3's `spot`). A delta light, reached only by light sampling:

    I(θ) = I · falloff(θ),   falloff = 1 for θ ≤ β (beam_width),
                             (c − θ) / (c − β) for β < θ < c (cutoff_angle), 0 beyond,

linear in the angle between the beam and the cutoff: a point light (point.py) whose
falloff() is this one. θ is measured in the light's own frame (to_world⁻¹ applied to the
direction, then normalised), as Mitsuba does, so a scaled to_world bends the cone the same
way. A spot's texture multiplies the falloff by its colour at

    u = 1/2 + x / (2 z tan c),   v = 1/2 + y / (2 z tan c)

of the direction (x, y, z) in that frame: the image spans the square that holds the cone."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import vec
from .base import mean_rgb
from .point import PointLights
from .tree import LightBounds


@dataclass
class SpotLights(PointLights):
    # position (3, n) and intensity I (3, n) at the centre of the beam: PointLights'
    to_local: np.ndarray           # (n, 3, 3) inverse of the linear part of to_world
    cutoff: np.ndarray             # (n,) c, radians
    beam: np.ndarray               # (n,) β, radians, β ≤ c
    textures: list | None = None   # per light: a textures.Texture over the beam, or None

    @classmethod
    def from_descs(cls, descs) -> "SpotLights":
        """The spot emitters of a scene description (type 'spot')."""
        m = np.array([d.to_world[:3, :3] for d in descs], np.float64).reshape(-1, 3, 3)
        return cls(position=np.array([d.to_world[:3, 3] for d in descs], np.float64).reshape(-1, 3).T,
                   intensity=np.array([d.intensity for d in descs], np.float64).reshape(-1, 3).T,
                   to_local=np.linalg.inv(m) if len(descs) else m,
                   cutoff=np.radians([d.cutoff_angle for d in descs]),
                   beam=np.radians([d.beam_width for d in descs]),
                   textures=[d.texture for d in descs])

    @property
    def axis(self):
        """(3, n) the unit direction of each beam in the world: to_world applied to +z."""
        return vec.normalize(np.linalg.inv(self.to_local)[:, :, 2].T) if self.count else \
            np.zeros((3, 0))

    @property
    def power(self):
        """Φ = ∫ I(θ) dω = 2π I [1 − (sin c − sin β) / (c − β)] (2π I (1 − cos c) if β = c)."""
        c, b = self.cutoff, self.beam
        width = np.maximum(c - b, 1e-12)
        solid = np.where(c - b > 1e-6, 1 - (np.sin(c) - np.sin(b)) / width, 1 - np.cos(c))
        return mean_rgb(self.intensity) * 2 * np.pi * solid * self.tint

    @property
    def tint(self):
        """(n,) a texture's mean colour over the image (1 without one): what light selection
        weighs of it."""
        return np.array([1.0 if t is None else mean_rgb(t.mean.reshape(3, 1))[0]
                         for t in (self.textures or [None] * self.count)])

    def bounds(self) -> LightBounds:
        """A point emitting I, its intensity in the beam (times a texture's mean), into the cone of the beam (θo = β)
        and past it up to the cutoff (θe = c − β, at least a milliradian so that the beam
        itself is never cut): its falloff, bounded by cos θ' (tree.py). A to_world
        that is not a rotation with a uniform scale bends the cone: such a spot is bounded
        as emitting every way (θo = π)."""
        p = self.position
        m = np.linalg.inv(self.to_local)
        gram = np.einsum("nji,njk->nik", m, m)           # MᵀM = s² I for a similarity
        s2 = np.trace(gram, axis1=1, axis2=2) / 3
        similar = np.all(np.abs(gram - s2[:, None, None] * np.eye(3)) <= 1e-9 * s2[:, None, None],
                         axis=(1, 2))
        cos_o = np.where(similar, np.cos(self.beam), -1.0)
        cos_e = np.where(similar, np.cos(np.maximum(self.cutoff - self.beam, 1e-3)), 0.0)
        return LightBounds(p.copy(), p.copy(), mean_rgb(self.intensity) * self.tint, self.axis,
                           cos_o, cos_e)

    def falloff(self, i, wi):
        """falloff(θ) toward the shading points that see lights i along wi (3, N), times the
        texture's colour there if a light has one."""
        local = np.einsum("nij,jn->in", np.take(self.to_local, i, 0), -wi)
        fall = self.falloff_local(i, local)
        colour = self.texture(i, local, fall > 0)
        return fall if colour is None else fall * colour

    def texture(self, i, local, lit):
        """(3, N) the textures' colours toward the directions `local` of lights i (1 for a
        light without one; only `lit` ones looked up), or None if no light has a texture."""
        if not self.textures or all(t is None for t in self.textures):
            return None
        colour = np.ones((3, len(i)))
        for light in np.unique(i[lit]):
            t = self.textures[light]
            on = np.flatnonzero(lit & (i == light))
            if t is None:
                continue
            x, y, z = local[:, on]
            k = 0.5 / (z * np.tan(self.cutoff[light]))
            colour[:, on] = t.eval(np.stack((0.5 + k * x, 0.5 + k * y)).astype(np.float32))
        return colour

    def falloff_local(self, i, local):
        """falloff(θ) of lights i for directions `local` (3, N) in their own frames."""
        cos = local[2] / np.maximum(np.sqrt(vec.dot(local, local)), 1e-300)
        c, b = np.take(self.cutoff, i), np.take(self.beam, i)
        with np.errstate(divide="ignore", invalid="ignore"):
            ramp = (c - np.arccos(np.clip(cos, -1, 1))) / (c - b)
        return np.where(cos > np.cos(c), np.where(cos >= np.cos(b), 1.0, ramp), 0.0)
