"""The contract every kind of light keeps (Light), the sample it returns (LightSample) and
what a ray that found a light knows of it (LightHit).

One object holds all the lights of one kind as arrays with named fields (structure of
arrays); light i of the kind is entry i of each array. A kind gives the density p(y) with
which it samples a point y (or a direction) on one of its lights — in solid angle: the area
density converted, p_ω = p_A · r² / cosθy, where it samples by area — and never the
probability of having picked that light: light selection multiplies P(light) in, once, for
every kind (LightSampler.sample: p = P(light) · p(y)).

Every kind provides (Light's abstract members and class flags):

  count                    how many lights of the kind
  power                    Φ of each light: what the power policy and the light tree weigh
  emitter, share           the scene emitter of each light and its share of that emitter's
                           area: what the uniform policy weighs (defaults: LightsWithoutShape,
                           share 1)
  delta                    True: no ray can find these lights (point, spot, directional)
  infinite                 True: infinitely far (environment, directional): the light tree
                           leaves them out and picks them by power
  sample(p, i, u1, u2)     a point on light i for each shading point p (3, N): a LightSample
                           whose pdf is p(y) (a delta light's: 1, its direction is certain)
  bounds()                 a box, the intensity and the cone of emission directions of each
                           light: what the light tree weighs (the finite kinds)
  far_bounds()             the irradiance and direction (or mean radiance) of each light: what
                           the light tree's first choice weighs of them (the infinite kinds)

and the kinds a ray can find (delta False) also

  found(prim, sphere)      which of the kind's lights the rays that hit triangle prim (sphere
                           index, or −1) found: (N,) int, −1 where none; None: these lights
                           are no surfaces (the environment: every ray that escapes finds it)
  pdf(hit)                 p(y) with which sample() would have drawn what the ray found (the
                           MIS weight's p_light, P(light) left out)
  Le(hit)                  the radiance it sends back along the ray, (3, N) float32

A new kind is one file: a dataclass subclass of Light (or of PointLights, whose falloff()
shapes the intensity of a spot or a projector), a field of SceneLights, and the line of the
scene compiler that builds it. Light checks the contract when the class is defined.
"""
from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

if TYPE_CHECKING:
    from .tree import FarBounds, LightBounds


class LightSample(NamedTuple):
    """One light sample per shading point. `finite`, `delta` and `valid` may be plain bools
    where every sample shares the value (one kind of light): they broadcast like arrays.
    A kind fills the first seven fields; the light sampler adds select and pdf_light."""
    wi: np.ndarray        # (3, N) unit direction from the shading point to the light
    target: np.ndarray    # (3, N) end of the shadow ray (already off the light's surface)
    finite: np.ndarray    # (N,) bool: False for the environment (shadow ray to infinity)
    Le: np.ndarray        # (3, N) float32 radiance arriving (point lights: I / r²)
    pdf: np.ndarray       # (N,) float64 p(y): the kind's density of the point, in solid angle
    delta: np.ndarray     # (N,) bool: a delta light (no BSDF sample can reach it)
    valid: np.ndarray     # (N,) bool: the sample can contribute (front side, pdf > 0)
    select: np.ndarray | None = None      # (N,) P(light): the probability of picking it
    pdf_light: np.ndarray | None = None   # (N,) p = P(light) · p(y)


#: the fields of LightSample that a kind fills
KIND_FIELDS = LightSample._fields[:7]


class LightHit(NamedTuple):
    """Rays that found lights of one kind: light i of the kind, from the ray's origin along
    d, at distance dist where cosθy at the light is cos_l (dist and cos_l None for lights
    infinitely far, which the direction alone names; `at`: what the kind works out once
    of each ray for both its pdf and its Le, or None: the environment map's coordinates)."""
    i: np.ndarray                  # (n,) int
    origin: np.ndarray             # (3, n)
    d: np.ndarray                  # (3, n) unit directions
    dist: np.ndarray | None        # (n,)
    cos_l: np.ndarray | None       # (n,)
    at: object = None


def mean_rgb(rgb):
    """The mean of the three channels of (3, n) colours: the scalar that power weighs."""
    return np.asarray(rgb, np.float64).mean(axis=0)


class Light(ABC):
    """All the lights of one kind (see the module's docstring for the contract)."""
    delta: bool = False
    infinite: bool = False

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        abstract = [m for m in dir(cls) if getattr(getattr(cls, m, None), "__isabstractmethod__", False)]
        if not abstract:                              # a kind, not a partial base
            missing = [m for m in (() if cls.delta else ("found", "pdf", "Le"))
                       + (("far_bounds",) if cls.infinite else ("bounds",))
                       if getattr(cls, m) is getattr(Light, m)]
            if missing:
                raise TypeError(f"{cls.__name__} breaks the light contract: a "
                                f"{'finite ' if 'bounds' in missing else ''}"
                                f"{'infinite ' if 'far_bounds' in missing else ''}kind that "
                                f"{'rays can find ' if not cls.delta else ''}needs "
                                f"{', '.join(missing)} (lights/base.py)")

    @property
    @abstractmethod
    def count(self) -> int:
        """How many lights of the kind."""

    @property
    @abstractmethod
    def power(self) -> np.ndarray:
        """(count,) Φ of each light."""

    @property
    def share(self) -> np.ndarray:
        """(count,) each light's share of its emitter's area: all of it, unless the kind
        splits emitters (a mesh's triangles)."""
        return np.ones(self.count)

    @abstractmethod
    def sample(self, p, i, u1, u2) -> LightSample:
        """A point on light i (N,) for each shading point p (3, N), from the uniforms u1,
        u2: LightSample with pdf = p(y), P(light) left out."""

    def bounds(self) -> "LightBounds":
        """What the light tree weighs of each light: box, power, emission cone."""
        raise NotImplementedError(f"{type(self).__name__} has no place in the light tree")

    def far_bounds(self) -> "FarBounds":
        """What the light tree's first choice weighs of each light infinitely far."""
        raise NotImplementedError(f"{type(self).__name__} is not infinitely far")

    def found(self, prim, sphere) -> np.ndarray | None:
        """The light of the kind that rays hitting triangles prim (sphere: their sphere, −1
        or None) found, −1 where none; None: no ray finds these lights on a surface."""
        raise NotImplementedError(f"no ray can find a {type(self).__name__}")

    def escaping(self, origin, d) -> LightHit:
        """What rays from `origin` along d that leave the scene find of the kind (the kinds
        infinitely far that a ray can find: the environment)."""
        return LightHit(np.zeros(d.shape[1], np.int32), origin, d, None, None)

    def pdf(self, hit: LightHit) -> np.ndarray:
        """p(y) with which sample() draws what the rays of `hit` found."""
        raise NotImplementedError(f"no ray can find a {type(self).__name__}")

    def Le(self, hit: LightHit) -> np.ndarray:
        """The radiance (3, n) float32 (or (3, 1), the same for all) that the lights of
        `hit` send back along the rays."""
        raise NotImplementedError(f"no ray can find a {type(self).__name__}")


class LightsWithoutShape(Light):
    """Lights that are no shape of the scene (point, spot, directional): delta lights, each
    its own emitter, numbered −2, −3, ... apart from the shapes' emitters."""
    delta = True

    @property
    def emitter(self):
        return -2 - np.arange(self.count)
