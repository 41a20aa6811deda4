"""Smooth conductor: a perfect mirror, wi = (−wo.x, −wo.y, wo.z), weight F(cosθo)·R.
A Dirac delta: eval and pdf are zero for any sampled pair; only sample() reaches it."""
from __future__ import annotations

import numpy as np

from ..scene.specs import Spec
from .base import BSDF, BSDFSample, register, rgb
from .fresnel import FRESNEL_PARAMS, fresnel_conductor, fresnel_params


@register("conductor")
class Conductor(BSDF):
    params = Spec(dict(FRESNEL_PARAMS))
    is_delta = True
    texturable = ("eta", "k", "specular_reflectance")

    @classmethod
    def from_params(cls, plugin):
        return fresnel_params(plugin)

    def __init__(self, eta, k, specular_reflectance, fresnel_none=False):
        self.set_colours(eta, k, specular_reflectance)
        self.fresnel_none = fresnel_none

    def set_colours(self, eta, k, specular_reflectance):
        self.eta, self.k = rgb(eta), rgb(k)
        self.spec = rgb(specular_reflectance)

    def sample(self, wo, u1, u2, u3):
        wi = mirror(wo)
        ok = wo[2] > 0
        if self.fresnel_none:
            weight = self.spec * ok
        else:
            weight = fresnel_conductor(wo[2], self.eta, self.k)
            weight *= self.spec
            weight *= ok                               # F(cosθo) R on the front side
        n = wo.shape[1]
        return BSDFSample(wi, weight.astype(np.float32, copy=False), np.ones(n, np.float32),
                          np.ones(n, bool))


def mirror(wo):
    """The mirror direction (−wo.x, −wo.y, wo.z)."""
    wi = np.empty(wo.shape, wo.dtype)
    np.negative(wo[0], out=wi[0])
    np.negative(wo[1], out=wi[1])
    wi[2] = wo[2]
    return wi
