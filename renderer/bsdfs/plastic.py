"""Smooth plastic: a diffuse base under a smooth dielectric coating (Mitsuba's plastic).

Two lobes. The coating reflects specularly with the Fresnel reflectance F(cosθo) (a Dirac
delta). The rest of the light enters, scatters diffusely in the base, and leaves through the
coating; the light reflected back in at the coating, an average F_dr of it (the diffuse Fresnel
reflectance seen from inside), bounces again, which sums to ρ / (1 − F_dr) (or, `nonlinear`,
ρ / (1 − ρ F_dr), which also darkens the colour):
  f_diffuse·cosθi = ρ/(1 − F_dr) · (1 − F(cosθo)) (1 − F(cosθi)) / η² · cosθi / π.
One-sided. The integrator reads the lobe of every sample from its `delta` flag: light
sampling and MIS see the diffuse lobe only (eval and pdf), the specular lobe is reached by
sampling alone. u3 chooses the lobe with probability
  P(specular) ∝ F(cosθo) · w_s,  P(diffuse) ∝ (1 − F(cosθo)) · (1 − w_s),
w_s = mean(specular_reflectance) / (mean(diffuse_reflectance) + mean(specular_reflectance))
(a textured colour counts with its mean over the texture, as in Mitsuba 3).
"""
from __future__ import annotations

import numpy as np

from .. import sampling
from ..scene.specs import IOR_TABLE, POSITIVE, UNIT, P, Spec, gray
from .arrays import keep
from .base import BSDF, BSDFSample, register, rgb
from .conductor import mirror
from .fresnel import fresnel_diffuse_reflectance, fresnel_dielectric

#: the parameters of both plastics (Mitsuba's defaults: polypropylene in air)
PLASTIC_PARAMS = {"diffuse_reflectance": P("color", gray(0.5), UNIT),
                  "specular_reflectance": P("color", None, UNIT),
                  "int_ior": P("ior", IOR_TABLE["polypropylene"], POSITIVE),
                  "ext_ior": P("ior", IOR_TABLE["air"], POSITIVE),
                  "nonlinear": P("boolean", False)}


def specular_sampling_weight(diffuse_reflectance, specular_reflectance) -> float:
    """w_s = s / (d + s) of the mean reflectances (s = 1 without a specular_reflectance)."""
    d = float(np.mean(diffuse_reflectance))
    s = 1.0 if specular_reflectance is None else float(np.mean(specular_reflectance))
    return s / (d + s) if d + s > 0 else 0.5


class Coated(BSDF):
    """What both plastics share: the diffuse base under a coating of relative IOR η."""
    needs_third_random = True           # u3 chooses the lobe
    texturable = ("diffuse_reflectance", "specular_reflectance")
    needs_mean = texturable             # w_s weighs the lobes by their means

    def __init__(self, diffuse_reflectance, specular_reflectance, int_ior, ext_ior, nonlinear,
                 internal_reflectance):
        eta = int_ior / ext_ior
        self.eta = np.float32(eta)
        self.inv_eta2 = np.float32(1 / (eta * eta))
        self.nonlinear, self.internal_reflectance = nonlinear, internal_reflectance
        # of the constant colours, or of a texture's mean: w_s does not vary over the surface
        self.w_s = np.float32(specular_sampling_weight(diffuse_reflectance, specular_reflectance))
        self.set_colours(diffuse_reflectance, specular_reflectance)

    def set_colours(self, diffuse_reflectance, specular_reflectance):
        rho = rgb(diffuse_reflectance)
        # ρ / (1 − F_dr) or ρ / (1 − ρ F_dr): the base with its bounces under the coating
        F_dr = self.internal_reflectance
        self.rho = (rho / (1 - (rho if self.nonlinear else 1) * F_dr)).astype(np.float32)
        self.spec = rgb(gray(1) if specular_reflectance is None else specular_reflectance)

    def prob_specular(self, t_o):
        """P(specular lobe) for the share t_o of light entering the coating at wo."""
        ps = (1 - t_o) * self.w_s
        pd = t_o * (1 - self.w_s)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(ps + pd > 0, ps / (ps + pd), 0).astype(np.float32, copy=False)

    def diffuse(self, cos_i, t_o, t_i):
        """f_diffuse · cosθi = ρ' (t_o t_i / η²) cosθi / π."""
        return self.rho * (t_o * t_i * self.inv_eta2 * cos_i * sampling.INV_PI)


@register("plastic")
class Plastic(Coated):
    params = Spec(dict(PLASTIC_PARAMS))

    def __init__(self, diffuse_reflectance, specular_reflectance, int_ior, ext_ior, nonlinear):
        super().__init__(diffuse_reflectance, specular_reflectance, int_ior, ext_ior, nonlinear,
                         fresnel_diffuse_reflectance(ext_ior / int_ior))

    def sample(self, wo, u1, u2, u3):
        F_o = fresnel_dielectric(wo[2], self.eta)[0]
        ps = self.prob_specular(1 - F_o)
        specular = u3 < ps
        wd = sampling.square_to_cosine_hemisphere(u1, u2)
        wi = np.where(specular, mirror(wo), wd).astype(np.float32, copy=False)
        F_i = fresnel_dielectric(wd[2], self.eta)[0]
        pdf_d = (1 - ps) * sampling.pdf_cosine_hemisphere(wd)
        ok = (specular & (ps > 0)) | (~specular & (pdf_d > 0))
        ok &= wo[2] > 0
        with np.errstate(divide="ignore", invalid="ignore"):
            # specular: F(cosθo)·R / P(specular); diffuse: f·cosθi / (P(diffuse) cosθi/π)
            w_spec = self.spec * (F_o / ps)
            w_diff = self.rho * ((1 - F_o) * (1 - F_i) * self.inv_eta2 / (1 - ps))
            weight = keep(np.where(specular, w_spec, w_diff), ok).astype(np.float32, copy=False)
        pdf = keep(np.where(specular, ps, pdf_d), ok).astype(np.float32, copy=False)
        return BSDFSample(wi, weight, pdf, specular & ok)

    def eval_pdf(self, wo, wi):
        """The diffuse lobe only (the specular one is a Dirac delta): f·cosθi and
        P(diffuse) · cosθi / π."""
        front = (wo[2] > 0) & (wi[2] > 0)
        F_o = fresnel_dielectric(wo[2], self.eta)[0]
        F_i = fresnel_dielectric(wi[2], self.eta)[0]
        cos_i = np.where(front, wi[2], 0).astype(np.float32, copy=False)
        value = self.diffuse(cos_i, 1 - F_o, 1 - F_i)
        pdf = (1 - self.prob_specular(1 - F_o)) * cos_i * sampling.INV_PI
        return value.astype(np.float32, copy=False), pdf.astype(np.float32, copy=False)
