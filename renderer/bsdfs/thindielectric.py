"""Thin dielectric: a pane of glass of negligible thickness (Mitsuba's thindielectric).

Light either reflects (wi = mirror of wo) or passes straight through (wi = −wo: the two
refractions cancel). Summing the paths bouncing inside the pane, R + T R T + T R³ T + … with
T = 1 − R, gives R' = R + T²R / (1 − R²) and T' = 1 − R'. Reflect with probability R' (weight
the specular reflectance), pass with probability T' (weight the specular transmittance);
no radiance scaling, no change of medium (η = 1). A Dirac delta, two-sided."""
from __future__ import annotations

import numpy as np

from .base import BSDFSample, register
from .dielectric import DielectricInterface
from .fresnel import fresnel_dielectric


@register("thindielectric")
class ThinDielectric(DielectricInterface):
    is_delta = True

    def sample(self, wo, u1, u2, u3):
        R = fresnel_dielectric(np.abs(wo[2]), self.eta)[0]
        T = 1 - R
        with np.errstate(divide="ignore", invalid="ignore"):
            R = np.where(R < 1, R + T * T * R / (1 - R * R), R).astype(np.float32, copy=False)
        reflect = u3 < R
        wi = np.where(reflect, np.stack((-wo[0], -wo[1], wo[2])), -wo).astype(np.float32, copy=False)
        weight = np.where(reflect, self.R, self.T) * (wo[2] != 0)
        pdf = np.where(reflect, R, 1 - R).astype(np.float32, copy=False)
        return BSDFSample(wi, weight.astype(np.float32, copy=False), pdf, np.ones(wo.shape[1], bool))
