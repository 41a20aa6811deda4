"""Rough dielectric: microfacet reflection and refraction (Walter et al. 2007), two-sided,
isotropic or anisotropic (alpha_u along dp/du, alpha_v across it: microfacet.py).

With η the relative IOR from wo's side to the other, the half vector of a pair is
m = ±(wo + wi) (reflection) or ±(wo + η wi) (refraction), turned to the upper side, and
  reflection  f·|cosθi| = F(wo·m) D(m) G(wo, wi) / (4 |cosθo|)
  refraction  f·|cosθi| = (1 − F) D(m) G(wo, wi) |wo·m| |wi·m| / (|cosθo| (wo·m + η wi·m)²)
(the second with the radiance scaling 1/η², which cancels Walter's η²). A normal m is drawn
for wo turned to the upper side, then u3 < F(wo·m) reflects about it, else wo refracts
through it:
  p(wi) = p(m) F / (4 |wi·m|)   or   p(m) (1 − F) η² |wi·m| / (wo·m + η wi·m)²,
so the weight f·|cosθi| / p is the distribution's weight (G1(wi) for GGX visible normals),
times 1/η² on refraction. η_it is returned for Russian roulette, as by the smooth dielectric.
"""
from __future__ import annotations

import numpy as np

from ..scene.specs import Spec
from ..vec import dot
from .arrays import keep, normalized
from .base import BSDFSample, register
from .dielectric import DIELECTRIC_PARAMS, DielectricInterface
from .fresnel import fresnel_dielectric
from .microfacet import ROUGH_PARAMS, Rough, roughness


def up(w):
    """w turned to the upper side of the surface (−w below it)."""
    return np.where(w[2] < 0, -w, w).astype(np.float32, copy=False)


@register("roughdielectric")
class RoughDielectric(Rough, DielectricInterface):
    params = Spec({**ROUGH_PARAMS, **DIELECTRIC_PARAMS})

    @classmethod
    def from_params(cls, plugin):
        v = plugin.values
        return {**roughness(plugin), **{k: v[k] for k in DIELECTRIC_PARAMS}}

    def __init__(self, alpha, int_ior, ext_ior, specular_reflectance, specular_transmittance,
                 distribution="beckmann", alpha_v=None):
        self.set_roughness(distribution, alpha, alpha_v)
        super().__init__(int_ior, ext_ior, specular_reflectance, specular_transmittance)

    def sample(self, wo, u1, u2, u3):
        wo_up = up(wo)
        m = self.dist.sample(wo_up, u1, u2)
        wo_m = dot(wo, m)
        F, cos_t, eta_it, eta_ti = fresnel_dielectric(wo_m, self.eta)
        reflect = u3 < F
        wr = m * (2 * wo_m)
        wr -= wo                                                 # reflect wo about m
        wt = m * (wo_m * eta_ti + cos_t)
        wt -= wo * eta_ti                                        # refract wo through m
        wi = np.where(reflect, wr, wt).astype(np.float32, copy=False)
        wi_m = dot(wi, m)
        side = wi[2] * wo[2]
        ok = (reflect & (side > 0)) | (~reflect & (side < 0))
        ok &= wo[2] != 0
        with np.errstate(divide="ignore", invalid="ignore"):
            denom = wo_m + eta_it * wi_m
            abs_wi_m = np.abs(wi_m)
            dwm_dwi = np.where(reflect, 1 / (4 * abs_wi_m),
                             eta_it * eta_it * abs_wi_m / (denom * denom))
            pdf = self.dist.pdf(wo_up, m)
            pdf *= np.where(reflect, F, 1 - F)
            pdf *= dwm_dwi
        g = self.dist.weight(wo_up, wi, m)
        ok &= (g > 0) & (pdf > 0) & np.isfinite(pdf)
        weight = np.where(reflect, self.R, self.T * (eta_ti * eta_ti))
        weight *= keep(g, ok)
        return BSDFSample(wi, weight.astype(np.float32, copy=False),
                          keep(pdf, ok).astype(np.float32, copy=False),
                          np.zeros(wo.shape[1], bool),
                          np.where(reflect, 1, eta_it).astype(np.float32, copy=False))

    def eval_pdf(self, wo, wi):
        reflect = wo[2] * wi[2] > 0
        eta = np.where(wo[2] > 0, self.eta, 1 / self.eta).astype(np.float32, copy=False)
        m = up(normalized(wo + wi * np.where(reflect, 1, eta)))
        wo_m, wi_m = dot(wo, m), dot(wi, m)
        ok = (wo[2] * wi[2] != 0) & (wo_m * wo[2] > 0) & (wi_m * wi[2] > 0)
        D = self.dist.D(m)
        G = self.dist.G1(wo, m, wo_m)
        G *= self.dist.G1(wi, m, wi_m)
        F = fresnel_dielectric(wo_m, self.eta)[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            denom = wo_m + eta * wi_m
            FDG = F * D * G
            f_r = FDG / (4 * np.abs(wo[2]))
            f_t = np.abs((1 - F) * D * G * wo_m * wi_m / (wo[2] * denom * denom))
            value = np.where(reflect, self.R * f_r, self.T * f_t)
            abs_wi_m = np.abs(wi_m)
            dwm_dwi = np.where(reflect, 1 / (4 * abs_wi_m), eta * eta * abs_wi_m / (denom * denom))
            pdf = self.dist.pdf(up(wo), m)
            pdf *= np.where(reflect, F, 1 - F)
            pdf *= dwm_dwi
        value = keep(value, ok & np.isfinite(value)).astype(np.float32, copy=False)
        pdf = keep(pdf, ok & np.isfinite(pdf)).astype(np.float32, copy=False)
        return value, pdf
