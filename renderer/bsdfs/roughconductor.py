"""Rough conductor: GGX or Beckmann microfacet reflection (Walter et al. 2007), one-sided,
isotropic or anisotropic (alpha_u along dp/du, alpha_v across it: microfacet.py).

f(wo, wi) = F(wo·m) D(m) G1(wo) G1(wi) / (4 cosθo cosθi),   m = (wo + wi)/|wo + wi|
p(wi) = p(m) / (4 wo·m), the Jacobian of the mirror map. Sampling the GGX visible normals:
p(wi) = D_wo(m) / (4 wo·m) = G1(wo) D(m) / (4 cosθo), so the weight f·cosθi/p is just
F(wo·m) · G1(wi); Beckmann normals m ~ D cosθm give F · G1(wo) G1(wi) (wo·m) / (cosθo cosθm).
eval_pdf computes m, wo·m, D(m) and G1(wo) once for both f·cosθi and p.
"""
from __future__ import annotations

import copy

import numpy as np

from ..scene.specs import Spec
from ..vec import dot
from .arrays import keep, normalized
from .base import BSDF, BSDFSample, register, rgb
from .fresnel import FRESNEL_PARAMS, fresnel_conductor, fresnel_params
from .microfacet import ROUGH_PARAMS, Rough, make_distribution, roughness


@register("roughconductor")
class RoughConductor(Rough, BSDF):
    params = Spec({**ROUGH_PARAMS, **FRESNEL_PARAMS})
    texturable = ("eta", "k", "specular_reflectance")
    #: plates of one metal but of different roughness share one kernel, α per path
    shared_param = "alpha"

    @classmethod
    def from_params(cls, plugin):
        return {**roughness(plugin), **fresnel_params(plugin)}

    def __init__(self, alpha, eta, k, specular_reflectance, fresnel_none=False,
                 distribution="ggx", alpha_v=None):
        self.set_roughness(distribution, alpha, alpha_v)
        if alpha_v is not None:
            self.shared_param = None        # α_u and α_v: no kernel shared by α alone
        self.set_colours(eta, k, specular_reflectance)
        self.fresnel_none = fresnel_none

    def with_param(self, values):
        new = copy.copy(self)
        new.dist = make_distribution(self.dist.name, values)
        return new

    def set_colours(self, eta, k, specular_reflectance):
        self.eta, self.k = rgb(eta), rgb(k)
        self.spec = rgb(specular_reflectance)

    def fresnel(self, cos_h, x):
        """F(cos θh) R x (R x for the material "none"), x per path."""
        if self.fresnel_none:
            return self.spec * x
        F = fresnel_conductor(cos_h, self.eta, self.k)
        F *= self.spec
        F *= x
        return F

    def sample(self, wo, u1, u2, u3):
        m = self.dist.sample(wo, u1, u2)
        wo_m = dot(wo, m)
        wi = m * (2 * wo_m)
        wi -= wo                                   # wi = 2 (wo·m) m − wo: wo mirrored about m
        wi = wi.astype(np.float32, copy=False)
        ok = (wo[2] > 0) & (wi[2] > 0) & (wo_m > 0)
        weight = self.fresnel(wo_m, keep(self.dist.weight(wo, wi, m), ok))
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.dist.visible:
                # p = G1(wo) D(m) / (4 cosθo)
                pdf = self.dist.G1(wo, m, wo_m)
                pdf *= self.dist.D(m)
                pdf /= 4 * wo[2]
            else:
                # p = p(m) / (4 wo·m)
                pdf = self.dist.pdf(wo, m)
                pdf /= 4 * wo_m
        return BSDFSample(wi, weight.astype(np.float32, copy=False),
                          keep(pdf, ok).astype(np.float32, copy=False),
                          np.zeros(wo.shape[1], bool))

    def eval_pdf(self, wo, wi):
        ok = (wo[2] > 0) & (wi[2] > 0)
        m = normalized(wo + wi)
        wo_m = dot(wo, m)
        D = self.dist.D(m)
        # common = G1(wo) D / (4 cosθo)
        common = self.dist.G1(wo, m, wo_m)
        common *= D
        with np.errstate(divide="ignore", invalid="ignore"):
            common /= 4 * wo[2]
        common = keep(common, ok).astype(np.float32, copy=False)
        # f·cosθi = F D G1(wo) G1(wi) / (4 cosθo) = F · common · G1(wi); pdf = common
        # (visible normals) or p(m) / (4 wo·m)
        g1i = self.dist.G1(wi, m)
        g1i *= common
        value = self.fresnel(wo_m, g1i)
        if not self.dist.visible:
            with np.errstate(divide="ignore", invalid="ignore"):
                common = self.dist.pdf(wo, m)
                common /= 4 * wo_m
            common = keep(common, ok & (wo_m > 0)).astype(np.float32, copy=False)
        return value.astype(np.float32, copy=False), common
