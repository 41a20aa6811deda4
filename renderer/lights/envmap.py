"""The environment map (Mitsuba 3's `envmap`): radiance from every direction, read from a
latitude-longitude image, importance-sampled by a 2-D distribution over the image.

Mitsuba's lat-long convention, in the map's own frame (to_world turns it into the world):

    u = atan2(x, −z) / 2π (wrapped into [0, 1)),   v = arccos(y) / π,
    d(u, v) = (sinφ sinθ, cosθ, −cosφ sinθ),       φ = 2πu, θ = πv:

the image's top row looks along +y, its left edge (u = 0) along −z, a quarter of the way
across along +x, the middle along +z. Texel column i sits at u = (i + ½) / W, texel row j
at v = j / (H − 1): the first and last rows on the poles. Le(u, v) is the bilinear interpolation of the four
surrounding texels (the first column repeated after the last: the map wraps), times scale.

Sampling. The image's cells (between texel centres: W columns, H − 1 rows) are weighted by
the mean luminance of their four corners times the mean of sinθ over the row, the
Jacobian of the map: dω = sinθ dθ dφ = 2π² sinθ du dv. A PiecewiseConstant2D picks a cell
(marginal over rows, then the column in the row) and a point in it, so that

    p_ω(ω) = p(u, v) / (2π² sinθ).

Every cell where Le can be non-zero has a positive weight, so the estimator is unbiased;
the same p_ω is p(y) of the MIS weight for BSDF-sampled rays that escape."""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .. import vec
from ..sampling2d import PiecewiseConstant2D
from .base import Light, LightHit, LightSample, mean_rgb
from .tree import FarBounds

#: Mitsuba's luminance weights of linear sRGB (the distribution's, as Mitsuba weighs it)
LUMINANCE = np.array([0.212671, 0.715160, 0.072169])


@dataclass
class EnvMapLight(Light):
    texels: np.ndarray             # (H, W + 1, 3) float32 Le · scale, the first column repeated
    to_world: np.ndarray           # (3, 3) the map's frame: a rotation
    distribution: PiecewiseConstant2D
    bound_radius: float            # the scene's bounding sphere, for the sky's power
    infinite = True
    count = 1
    emitter = np.array([-1])

    @classmethod
    def from_image(cls, image, scale, to_world, bound_radius) -> "EnvMapLight":
        """image (H, W, 3) linear RGB, H ≥ 3 and W ≥ 2; to_world (4, 4) a rotation."""
        img = np.asarray(image, np.float64) * scale
        texels = np.concatenate([img, img[:, :1]], axis=1)
        h, w = img.shape[:2]
        lum = np.maximum(texels @ LUMINANCE, 0)
        corners = (lum[:-1, :-1] + lum[:-1, 1:] + lum[1:, :-1] + lum[1:, 1:]) / 4
        theta = np.pi * np.arange(h) / (h - 1)
        # the mean of sinθ over each row of cells: (cosθ0 − cosθ1) / (θ1 − θ0)
        sin_mean = (np.cos(theta[:-1]) - np.cos(theta[1:])) / (np.pi / (h - 1))
        light = cls(texels.astype(np.float32), np.asarray(to_world, np.float64)[:3, :3].copy(),
                    PiecewiseConstant2D(corners * sin_mean[:, None]), bound_radius)
        light.mean_radiance(), light.mean_density()   # made with the scene, not by each render's selection
        return light

    @property
    def width(self):
        return self.texels.shape[1] - 1

    @property
    def power(self):
        """Φ = π · πR² · the mean of Le over the sphere: the sky's light through the scene's
        bounding disk (as for the constant environment)."""
        r = max(self.bound_radius, 1e-6)
        return np.array([self.mean_radiance() * np.pi * np.pi * r * r])

    def far_bounds(self) -> FarBounds:
        """For the light tree's first choice: the mean of Le over the sphere, and the mean
        density of the map's sampling at its samples, Σ P_cell² / Ω_cell (1 / 4π for a
        uniform map; large where a sun holds most of the light)."""
        return FarBounds(np.array([self.mean_radiance()]), None, np.array([self.mean_density()]))

    def mean_density(self) -> float:
        """∫ p_ω² dω of the map's sampling (computed once, when the map is made)."""
        return self._once("_mean_density", self._mean_density)

    def _mean_density(self) -> float:
        """Each cell's probability P and solid angle Ω: Σ P² / Ω."""
        d = self.distribution
        prob = d.density / (d.nu * d.nv)
        theta = np.pi * np.arange(d.nv + 1) / d.nv
        solid = (np.cos(theta[:-1]) - np.cos(theta[1:]))[:, None] * (2 * np.pi / d.nu)
        return float((prob * prob / solid).sum())

    def mean_radiance(self) -> float:
        """The mean of Le over the sphere of directions (of the channels' mean); computed
        once, when the map is made (every render's light selection asks for it, and it takes
        0.07 s for a 1024×512 sky)."""
        return self._once("_mean_radiance", self._mean_radiance)

    def _once(self, name, compute):
        """compute(), kept in the instance's own __dict__ under `name` after the first call."""
        if name not in self.__dict__:
            self.__dict__[name] = compute()
        return self.__dict__[name]

    def _mean_radiance(self) -> float:
        t = self.texels.astype(np.float64)
        h = t.shape[0]
        cells = (t[:-1, :-1] + t[:-1, 1:] + t[1:, :-1] + t[1:, 1:]) / 4
        theta = np.pi * np.arange(h) / (h - 1)
        solid = (np.cos(theta[:-1]) - np.cos(theta[1:]))[:, None] * (2 * np.pi / self.width)
        mean = (cells * solid[..., None]).sum(axis=(0, 1)) / (4 * np.pi)
        return float(mean_rgb(mean.reshape(3, 1))[0])

    # -- the lat-long map --------------------------------------------------------------------
    def to_uv(self, d):
        """World directions (3, N) -> (u, v) of the map, and sinθ in its frame."""
        local = self.to_world.T @ np.asarray(d, np.float64)
        u = np.arctan2(local[0], -local[2]) / (2 * np.pi)
        v = np.arccos(np.clip(local[1], -1, 1)) / np.pi
        return u - np.floor(u), v, np.sqrt(local[0] ** 2 + local[2] ** 2)

    def from_uv(self, u, v):
        """(u, v) -> world directions (3, N) and sinθ."""
        theta, phi = np.pi * v, 2 * np.pi * u
        s = np.sin(theta)
        local = np.stack([np.sin(phi) * s, np.cos(theta), -np.cos(phi) * s])
        return self.to_world @ local, s

    def cell_uv(self, u, v):
        """Map (u, v) -> the distribution's (u, v): columns start half a texel later."""
        x = u - 0.5 / self.width
        return x - np.floor(x), v

    def lookup(self, u, v):
        """Bilinear Le (3, N) float32 at map coordinates (u, v), as Mitsuba's eval_spectrum."""
        h, w1 = self.texels.shape[:2]
        x, y = self.cell_uv(u, v)
        x, y = x * (w1 - 1), y * (h - 1)
        i = np.minimum(x.astype(np.int64), w1 - 2)
        j = np.minimum(y.astype(np.int64), h - 2)
        fx, fy = (x - i).astype(np.float32), (y - j).astype(np.float32)
        # (1 − fy)·((1 − fx)·t[j, i] + fx·t[j, i + 1]) + fy·((1 − fx)·t[j + 1, i] + fx·t[j + 1, i + 1])
        return bilinear(self.planes, w1, j * w1 + i, fx, fy)

    @cached_property
    def planes(self):
        """The texels as three flat planes (3, H·(W + 1)), one a channel, for bilinear."""
        return np.ascontiguousarray(self.texels.reshape(-1, 3).T)

    def radiance_from(self, d):
        """The radiance arriving from world directions d (3, N) (unit vectors)."""
        u, v, _ = self.to_uv(d)
        return self.lookup(u, v)

    def pdf_direction(self, d, uv=None):
        """p_ω of sample() for world directions d (3, N) (uv: their to_uv, if known)."""
        u, v, sin_t = uv if uv is not None else self.to_uv(d)
        x, y = self.cell_uv(u, v)
        p = self.distribution.pdf(x, y)
        return np.where(sin_t > 0, p / (2 * np.pi * np.pi * np.maximum(sin_t, 1e-300)), 0.0)

    # -- the light contract ------------------------------------------------------------------
    def sample_direction(self, u1, u2):
        """Directions (3, N) drawn by the map's luminance and their p_ω."""
        x, y, p_uv = self.distribution.sample(u1, u2)
        u = x + 0.5 / self.width
        u = u - np.floor(u)
        d, sin_t = self.from_uv(u, y)
        with np.errstate(divide="ignore"):
            pdf = np.where(sin_t > 0, p_uv / (2 * np.pi * np.pi * sin_t), 0.0)
        return vec.normalize(d), u, y, pdf

    def sample(self, p, i, u1, u2) -> LightSample:
        wi, u, v, pdf = self.sample_direction(u1, u2)
        valid = pdf > 0
        Le = self.lookup(u, v) * valid
        return LightSample(wi, p + wi, False, Le, pdf, False, valid)

    def found(self, prim, sphere):
        return None                       # no surface: every ray that escapes finds the sky

    def escaping(self, origin, d) -> LightHit:
        """The escaping rays, with their map coordinates (u, v, sinθ), which pdf and Le
        both need."""
        return LightHit(np.zeros(d.shape[1], np.int32), origin, d, None, None, self.to_uv(d))

    def pdf(self, hit: LightHit):
        """p_ω of the directions of the rays that leave the scene."""
        return self.pdf_direction(hit.d, hit.at)

    def Le(self, hit: LightHit):
        u, v, _ = hit.at if hit.at is not None else self.to_uv(hit.d)
        return self.lookup(u, v)


def bilinear(planes, row, k, fx, fy):
    """The bilinear interpolation of each plane (3, n_texels) at the cells whose top-left
    texel is k (rows of `row` texels), at fractions fx, fy (float32) across the cell: one
    1-D gather a corner and a channel, far cheaper than gathering (N, 3) rows of a 3-D
    array, and the same float32 products and sums as the formula in EnvMapLight.lookup."""
    out = np.empty((len(planes), len(k)), np.float32)
    gx, gy = 1 - fx, 1 - fy
    k_right, k_below = k + 1, k + row
    k_diag = k_below + 1
    for c, t in enumerate(planes):
        top = t[k] * gx + t[k_right] * fx
        bottom = t[k_below] * gx + t[k_diag] * fx
        out[c] = top * gy + bottom * fy
    return out
