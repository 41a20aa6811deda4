"""Lambertian reflection: f = ρ/π on the front side, zero below it (one-sided).

Sampling either the uniform hemisphere, p = 1/(2π), weight f·cosθ/p = 2ρcosθ, or the cosine
hemisphere, p = cosθ/π, weight exactly ρ (the chapter starts from the first, then the second).
"""
from __future__ import annotations

import numpy as np

from .. import sampling
from ..scene.specs import UNIT, P, Spec, gray
from .base import BSDF, BSDFSample, register, rgb


@register("diffuse")
class Diffuse(BSDF):
    params = Spec({"reflectance": P("color", gray(0.5), UNIT)})
    tint_param = "reflectance"          # f = ρ/π is linear in ρ
    texturable = ("reflectance",)

    @classmethod
    def build(cls, params, nested, hemisphere):
        return cls(hemisphere=hemisphere, **params)

    def __init__(self, reflectance, hemisphere: str = "cosine"):
        self.set_colours(reflectance)
        self.cosine = hemisphere == "cosine"

    def set_colours(self, reflectance):
        self.rho = rgb(reflectance)

    def sample(self, wo, u1, u2, u3):
        if self.cosine:
            wi = sampling.square_to_cosine_hemisphere(u1, u2)
            pdf = sampling.pdf_cosine_hemisphere(wi)
        else:
            wi = sampling.square_to_uniform_hemisphere(u1, u2)
            pdf = sampling.pdf_uniform_hemisphere(wi)
        ok = (wo[2] > 0) & (pdf > 0)
        # weight = f·cosθ / p: ρ for cosine sampling, 2ρcosθ for uniform sampling
        # (ok as a factor: 2cosθ ≥ 0 is finite, so the product is the masked value exactly)
        if self.cosine:
            weight = self.rho * ok
        else:
            scale = 2 * wi[2]
            scale *= ok
            weight = self.rho * scale.astype(np.float32, copy=False)
        return BSDFSample(wi, weight, pdf, np.zeros(wo.shape[1], bool))

    def eval(self, wo, wi):
        cos_i = np.where((wo[2] > 0) & (wi[2] > 0), wi[2], 0).astype(np.float32, copy=False)
        return self.rho * (cos_i * sampling.INV_PI)

    def eval_pdf(self, wo, wi):
        """f·cosθi and the pdf, sharing the front-side test (cosine sampling: pdf = cosθi/π,
        the same number as f·cosθi / ρ)."""
        if not self.cosine or wi.dtype != np.float32:
            return self.eval(wo, wi), self.pdf(wo, wi)
        front = (wo[2] > 0) & (wi[2] > 0)
        cos_pdf = np.where(front, wi[2], 0).astype(np.float32, copy=False)
        cos_pdf *= sampling.INV_PI
        return self.rho * cos_pdf, cos_pdf

    def pdf(self, wo, wi):
        front = (wo[2] > 0) & (wi[2] > 0)
        if self.cosine:
            return np.where(front, wi[2] * sampling.INV_PI, 0).astype(np.float32, copy=False)
        return np.where(front, sampling.INV_2PI, 0).astype(np.float32, copy=False)
