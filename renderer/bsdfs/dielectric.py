"""Smooth dielectric (glass): reflection or refraction, chosen with probability F.

Reflect with probability F (weight R), refract with probability 1 − F (weight T·η_ti²:
radiance is scaled by 1/η² on entering a denser medium). Two-sided by nature: the side
is read from the sign of cosθo. eta returned is η_it, which Russian roulette compensates."""
from __future__ import annotations

import numpy as np

from ..scene.specs import IOR_TABLE, POSITIVE, UNIT, P, Spec, gray
from .base import BSDF, BSDFSample, register, rgb
from .conductor import mirror
from .fresnel import fresnel_dielectric


#: the parameters of the dielectric interfaces (smooth, thin, rough)
DIELECTRIC_PARAMS = {"int_ior": P("ior", IOR_TABLE["bk7"], POSITIVE),
                     "ext_ior": P("ior", IOR_TABLE["air"], POSITIVE),
                     "specular_reflectance": P("color", gray(1), UNIT),
                     "specular_transmittance": P("color", gray(1), UNIT)}


class DielectricInterface(BSDF):
    """What the dielectric interfaces (smooth, thin, rough) share: the relative IOR
    η = int_ior / ext_ior, the reflected and transmitted colours R and T, two sides, and a
    third random number that chooses between reflection and transmission."""
    params = Spec(dict(DIELECTRIC_PARAMS))
    texturable = ("specular_reflectance", "specular_transmittance")
    needs_third_random = True           # u3 chooses reflection or transmission
    one_sided = False                   # the side is read from the sign of cosθo

    def __init__(self, int_ior, ext_ior, specular_reflectance, specular_transmittance):
        self.eta = np.float32(int_ior / ext_ior)
        self.set_colours(specular_reflectance, specular_transmittance)

    def set_colours(self, specular_reflectance, specular_transmittance):
        self.R = rgb(specular_reflectance)
        self.T = rgb(specular_transmittance)


@register("dielectric")
class Dielectric(DielectricInterface):
    is_delta = True

    def sample(self, wo, u1, u2, u3):
        F, cos_t, eta_it, eta_ti = fresnel_dielectric(wo[2], self.eta)
        reflect = u3 < F
        wt = np.empty(wo.shape, np.result_type(eta_ti, wo))    # (−η_ti wo.x, −η_ti wo.y, cosθt)
        eta_ti_neg = -eta_ti
        np.multiply(eta_ti_neg, wo[0], out=wt[0])
        np.multiply(eta_ti_neg, wo[1], out=wt[1])
        wt[2] = cos_t
        wi = np.where(reflect, mirror(wo), wt).astype(np.float32, copy=False)
        weight = np.where(reflect, self.R, self.T * (eta_ti * eta_ti)).astype(np.float32, copy=False)
        pdf = np.where(reflect, F, 1 - F).astype(np.float32, copy=False)
        eta = np.where(reflect, 1, eta_it).astype(np.float32, copy=False)
        weight *= wo[2] != 0
        return BSDFSample(wi, weight, pdf, np.ones(wo.shape[1], bool), eta)
