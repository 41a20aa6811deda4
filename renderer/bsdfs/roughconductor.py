"""Rough conductor: GGX microfacet reflection (Walter et al. 2007), one-sided.

f(wo, wi) = F(wo·m) D(m) G1(wo) G1(wi) / (4 cosθo cosθi),   m = (wo + wi)/|wo + wi|
Sampling the visible normals: p(wi) = D_wo(m) / (4 wo·m) = G1(wo) D(m) / (4 cosθo),
so the weight f·cosθi/p is just F(wo·m) · G1(wi).
"""
from __future__ import annotations

import numpy as np

from .. import vec
from ..scene.specs import P, Plugin, Spec, in_range
from ..scene.xml import fail
from .base import BSDF, BSDFSample, register, rgb
from .fresnel import FRESNEL_PARAMS, fresnel_conductor, fresnel_params
from .microfacet import GGX


def _must_be_true(v: bool) -> str | None:
    return None if v else "only true (Mitsuba's default: sample visible normals) is supported"


def roughness(p: Plugin) -> float:
    """The GGX α of a <bsdf type="roughconductor">: `alpha`, or equal `alpha_u`/`alpha_v`
    (PathLab is isotropic), default 0.1 as in Mitsuba."""
    v, given = p.values, p.given
    dist = v["distribution"]
    if dist is None:
        fail(p.node, "roughconductor needs <string name=\"distribution\" value=\"ggx\"/>: "
                     "Mitsuba's default is beckmann, which PathLab does not implement")
    if dist != "ggx":
        fail(p.where("distribution"), f"distribution '{dist}' is not supported; PathLab "
                                      f"implements ggx only")
    if "alpha_u" in given or "alpha_v" in given:
        if "alpha" in given:
            fail(given["alpha"], "give either alpha or alpha_u/alpha_v, not both")
        if "alpha_u" not in given or "alpha_v" not in given:
            fail(p.node, "both alpha_u and alpha_v must be given (as in Mitsuba)")
        if v["alpha_u"] != v["alpha_v"]:
            fail(given["alpha_v"], f"anisotropic roughness (alpha_u {v['alpha_u']:g} != "
                                   f"alpha_v {v['alpha_v']:g}) is not supported")
        return v["alpha_u"]
    return 0.1 if v["alpha"] is None else v["alpha"]   # Mitsuba's default alpha


@register("roughconductor")
class RoughConductor(BSDF):
    params = Spec({
        "distribution": P("string", None, None, ("ggx", "beckmann")),
        "alpha": P("float", None, in_range(0, 1, lo_open=True)),
        "alpha_u": P("float", None, in_range(0, 1, lo_open=True)),
        "alpha_v": P("float", None, in_range(0, 1, lo_open=True)),
        "sample_visible": P("boolean", True, _must_be_true),
        **FRESNEL_PARAMS})

    @classmethod
    def from_params(cls, plugin):
        return {"alpha": roughness(plugin), **fresnel_params(plugin)}

    def __init__(self, alpha, eta, k, specular_reflectance, fresnel_none=False):
        self.ggx = GGX(alpha)
        self.eta, self.k = rgb(eta), rgb(k)
        self.spec = rgb(specular_reflectance)
        self.fresnel_none = fresnel_none

    def fresnel(self, cos_h):
        if self.fresnel_none:
            return self.spec
        return self.spec * fresnel_conductor(cos_h, self.eta, self.k)

    def sample(self, wo, u1, u2, u3):
        m = self.ggx.sample_visible(wo, u1, u2)
        wo_m = vec.dot(wo, m)
        wi = (2 * wo_m * m - wo).astype(np.float32, copy=False)          # mirror wo about m
        ok = (wo[2] > 0) & (wi[2] > 0) & (wo_m > 0)
        weight = self.fresnel(wo_m) * np.where(ok, self.ggx.G1(wi, m), 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            pdf = np.where(ok, self.ggx.G1(wo, m) * self.ggx.D(m) / (4 * wo[2]), 0)
        return BSDFSample(wi, weight.astype(np.float32, copy=False), pdf.astype(np.float32, copy=False),
                          np.zeros(wo.shape[1], bool))

    def eval_pdf(self, wo, wi):
        ok = (wo[2] > 0) & (wi[2] > 0)
        m = vec.normalize(wo + wi)
        D = self.ggx.D(m)
        g1o = self.ggx.G1(wo, m)
        with np.errstate(divide="ignore", invalid="ignore"):
            common = np.where(ok, g1o * D / (4 * wo[2]), 0).astype(np.float32, copy=False)
        # f·cosθi = F D G1(wo) G1(wi) / (4 cosθo); pdf = G1(wo) D / (4 cosθo)
        value = self.fresnel(vec.dot(wo, m)) * (common * self.ggx.G1(wi, m))
        return value.astype(np.float32, copy=False), common

    def eval(self, wo, wi):
        return self.eval_pdf(wo, wi)[0]

    def pdf(self, wo, wi):
        return self.eval_pdf(wo, wi)[1]
