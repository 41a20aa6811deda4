"""BSDFs, one per file, each registered under its Mitsuba XML name.

Every BSDF works on batches of local directions (z = shading normal), SoA arrays (3, N):
  sample(wo, u1, u2, u3) -> BSDFSample(wi, weight = f·cosθi / pdf, pdf, delta, eta)
  eval(wo, wi)           -> f(wo, wi) · cosθi        (zero for delta BSDFs)
  pdf(wo, wi)            -> pdf_bsdf(wi | wo) in solid angle (zero for delta BSDFs)
(for a BSDF with a delta lobe beside a smooth one, plastic, eval and pdf are the smooth
lobe's, and `delta` marks the samples drawn from the delta lobe)
"""
from .base import BSDF, BSDFSample, make_bsdf, REGISTRY  # noqa: F401
from . import (diffuse, roughconductor, conductor, dielectric, twosided,  # noqa: F401  (register)
               thindielectric, plastic, roughplastic, roughdielectric, blendbsdf, normalmap, mask)
