"""Rough conductor: GGX or Beckmann microfacet reflection (Walter et al. 2007), one-sided,
isotropic or anisotropic (alpha_u along dp/du, alpha_v across it: microfacet.py).

f(wo, wi) = F(wo·m) D(m) G1(wo) G1(wi) / (4 cosθo cosθi),   m = (wo + wi)/|wo + wi|
p(wi) = p(m) / (4 wo·m), the Jacobian of the mirror map. Sampling the GGX visible normals:
p(wi) = D_wo(m) / (4 wo·m) = G1(wo) D(m) / (4 cosθo), so the weight f·cosθi/p is just
F(wo·m) · G1(wi); Beckmann normals m ~ D cosθm give F · G1(wo) G1(wi) (wo·m) / (cosθo cosθm).
"""
from __future__ import annotations

import numpy as np

from .. import vec
from ..scene.specs import Spec
from .base import BSDF, BSDFSample, register, rgb
from .fresnel import FRESNEL_PARAMS, fresnel_conductor, fresnel_params
from .microfacet import ROUGH_PARAMS, make_distribution, roughness


@register("roughconductor")
class RoughConductor(BSDF):
    params = Spec({**ROUGH_PARAMS, **FRESNEL_PARAMS})
    texturable = ("eta", "k", "specular_reflectance")

    @classmethod
    def from_params(cls, plugin):
        return {**roughness(plugin), **fresnel_params(plugin)}

    def __init__(self, alpha, eta, k, specular_reflectance, fresnel_none=False,
                 distribution="ggx", alpha_v=None):
        self.dist = make_distribution(distribution, alpha, alpha_v)
        self.set_colours(eta, k, specular_reflectance)
        self.fresnel_none = fresnel_none

    def set_colours(self, eta, k, specular_reflectance):
        self.eta, self.k = rgb(eta), rgb(k)
        self.spec = rgb(specular_reflectance)

    def fresnel(self, cos_h):
        if self.fresnel_none:
            return self.spec
        return self.spec * fresnel_conductor(cos_h, self.eta, self.k)

    def sample(self, wo, u1, u2, u3):
        m = self.dist.sample(wo, u1, u2)
        wo_m = vec.dot(wo, m)
        wi = (2 * wo_m * m - wo).astype(np.float32, copy=False)          # mirror wo about m
        ok = (wo[2] > 0) & (wi[2] > 0) & (wo_m > 0)
        weight = self.fresnel(wo_m) * np.where(ok, self.dist.weight(wo, wi, m), 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.dist.visible:
                pdf = np.where(ok, self.dist.G1(wo, m) * self.dist.D(m) / (4 * wo[2]), 0)
            else:
                pdf = np.where(ok, self.dist.pdf(wo, m) / (4 * wo_m), 0)
        return BSDFSample(wi, weight.astype(np.float32, copy=False), pdf.astype(np.float32, copy=False),
                          np.zeros(wo.shape[1], bool))

    def eval_pdf(self, wo, wi):
        ok = (wo[2] > 0) & (wi[2] > 0)
        m = vec.normalize(wo + wi)
        D = self.dist.D(m)
        g1o = self.dist.G1(wo, m)
        with np.errstate(divide="ignore", invalid="ignore"):
            common = np.where(ok, g1o * D / (4 * wo[2]), 0).astype(np.float32, copy=False)
        # f·cosθi = F D G1(wo) G1(wi) / (4 cosθo); pdf = G1(wo) D / (4 cosθo) (visible
        # normals) or p(m) / (4 wo·m)
        wo_m = vec.dot(wo, m)
        value = self.fresnel(wo_m) * (common * self.dist.G1(wi, m))
        if not self.dist.visible:
            with np.errstate(divide="ignore", invalid="ignore"):
                common = np.where(ok & (wo_m > 0), self.dist.pdf(wo, m) / (4 * wo_m), 0)
            common = common.astype(np.float32, copy=False)
        return value.astype(np.float32, copy=False), common

    def eval(self, wo, wi):
        return self.eval_pdf(wo, wi)[0]

    def pdf(self, wo, wi):
        return self.eval_pdf(wo, wi)[1]
