"""Rough plastic: a diffuse base under a rough dielectric coating (Mitsuba's roughplastic).

The coating reflects with the rough dielectric's microfacet lobe,
  f_spec·cosθi = F(wo·m) D(m) G(wo, wi) / (4 cosθo) · R,
and the diffuse base is seen through it, as for the smooth plastic, with the coating's
transmittances in place of 1 − F:
  f_diffuse·cosθi = ρ/(1 − R_int) · t(cosθo) t(cosθi) / η² · cosθi / π,
t(μ) = the share of light entering a rough dielectric surface at cosθ = μ (its refracted
energy), R_int = 2∫R(μ)μ dμ the share reflected back in from inside (energy). Both are
integrals of the microfacet model, tabulated once per material as Mitsuba 3 does: t on 64
values of μ (interpolated linearly), R_int from the same 64 values. Both lobes are smooth;
u3 chooses which one to sample, P(specular) ∝ (1 − t(cosθo)) w_s, and the pdf is the mixture.
"""
from __future__ import annotations

import functools

import numpy as np

from .. import sampling, vec
from ..scene.specs import Spec
from ..vec import dot
from .arrays import keep, normalized
from .base import BSDFSample, register
from .fresnel import fresnel_dielectric
from .microfacet import DISTRIBUTIONS, ROUGH_PARAMS, roughness
from .plastic import PLASTIC_PARAMS, Coated

#: the table of t(μ): μ = 0, 1/63, ..., 1 (μ = 0 evaluated at 1e-6), as in Mitsuba 3
TABLE_SIZE = 64
#: Gauss-Legendre nodes per dimension of the square of (u1, u2) that draws the normals
QUADRATURE = 64


def albedos(dist, mu, eta):
    """(R(μ), T(μ)): the reflected and refracted energy of a rough dielectric interface of
    relative IOR eta lit from cosθ = μ (above), ∫ over the square of the microfacet sampler
    of its weight times F or 1 − F (Gauss-Legendre, float64 sums)."""
    x, w = np.polynomial.legendre.leggauss(QUADRATURE)
    u = (0.5 * (x + 1)).astype(np.float32)
    u1, u2 = (a.ravel() for a in np.meshgrid(u, u, indexing="ij"))
    weights = (0.25 * np.outer(w, w)).ravel()
    R, T = np.zeros(len(mu)), np.zeros(len(mu))
    for j, c in enumerate(mu):
        wo = np.zeros((3, len(u1)), np.float32)
        wo[0], wo[2] = np.sqrt(1 - c * c), c
        m = dist.sample(wo, u1, u2)
        wo_m = vec.dot(wo, m)
        F, cos_t, _, eta_ti = fresnel_dielectric(wo_m, np.float32(eta))
        wr = 2 * wo_m * m - wo
        wt = m * (wo_m * eta_ti + cos_t) - wo * eta_ti
        g_r = np.where(wr[2] > 0, dist.weight(wo, wr, m), 0)
        g_t = np.where(wt[2] < 0, dist.weight(wo, wt, m), 0)
        R[j] = np.sum(weights * F * g_r, dtype=np.float64)
        T[j] = np.sum(weights * (1 - F) * g_t, dtype=np.float64)
    return R, T


@functools.lru_cache(maxsize=64)
def coating(distribution: str, alpha: float, eta: float):
    """The rough coating's tables: t(μ) on TABLE_SIZE values of μ (float32, read-only) and
    R_int. Made once per (distribution, α, η) in a process (about 0.3 s each), and inherited
    by the render's forked workers (renderer/workers.py)."""
    dist = DISTRIBUTIONS[distribution](alpha)
    mu = np.maximum(1e-6, np.linspace(0, 1, TABLE_SIZE))
    t = albedos(dist, mu, eta)[1].astype(np.float32)
    t.flags.writeable = False
    return t, 2 * float(np.mean(albedos(dist, mu, 1 / eta)[0] * mu))


def lerp_table(table, mu):
    """The table's value at μ ∈ [0, 1], linearly interpolated between its nodes."""
    x = np.clip(mu, 0, 1) * np.float32(len(table) - 1)
    i = np.minimum(x.astype(np.int32), len(table) - 2)
    w1 = x - i
    return ((1 - w1) * table[i] + w1 * table[i + 1]).astype(np.float32, copy=False)


@register("roughplastic")
class RoughPlastic(Coated):
    params = Spec({"distribution": ROUGH_PARAMS["distribution"],
                   "alpha": ROUGH_PARAMS["alpha"],
                   "sample_visible": ROUGH_PARAMS["sample_visible"],
                   **PLASTIC_PARAMS})

    @classmethod
    def from_params(cls, plugin):
        v = plugin.values
        return {**roughness(plugin), **{k: v[k] for k in PLASTIC_PARAMS}}

    def __init__(self, alpha, diffuse_reflectance, specular_reflectance, int_ior, ext_ior,
                 nonlinear, distribution="beckmann"):
        self.dist = DISTRIBUTIONS[distribution](alpha)
        self.t, internal = coating(distribution, float(alpha), float(int_ior / ext_ior))
        super().__init__(diffuse_reflectance, specular_reflectance, int_ior, ext_ior, nonlinear,
                         internal)

    def sample(self, wo, u1, u2, u3):
        ps = self.prob_specular(lerp_table(self.t, wo[2]))
        specular = u3 < ps
        m = self.dist.sample(wo, u1, u2)
        wr = m * (2 * dot(wo, m))
        wr -= wo                                         # wr = 2 (wo·m) m − wo
        wd = sampling.square_to_cosine_hemisphere(u1, u2)
        wi = np.where(specular, wr, wd).astype(np.float32, copy=False)
        value, pdf = self.eval_pdf(wo, wi)
        ok = (pdf > 0) & (wo[2] > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            value /= pdf                                 # the weight f·cosθi / p
        return BSDFSample(wi, keep(value, ok), keep(pdf, ok), np.zeros(wo.shape[1], bool))

    def eval_pdf(self, wo, wi):
        front = (wo[2] > 0) & (wi[2] > 0)
        m = normalized(wo + wi)
        wo_m = dot(wo, m)
        D = self.dist.D(m)
        g1o = self.dist.G1(wo, m, wo_m)
        F = fresnel_dielectric(wo_m, self.eta)[0]
        t_o, t_i = lerp_table(self.t, wo[2]), lerp_table(self.t, wi[2])
        cos_i = np.where(front, wi[2], 0).astype(np.float32, copy=False)
        ps = self.prob_specular(t_o)
        with np.errstate(divide="ignore", invalid="ignore"):
            # common = G1(wo) D / (4 cosθo); f_spec·cosθi = R F common G1(wi)
            common = g1o
            common *= D
            common /= 4 * wo[2]
            spec = F * common
            spec *= self.dist.G1(wi, m)
            value = self.spec * spec
            value += self.diffuse(cos_i, t_o, t_i)
            if self.dist.visible:
                p_spec = common
            else:
                p_spec = self.dist.pdf(wo, m)
                p_spec /= 4 * wo_m
            # pdf = P(spec) p_spec + (1 − P(spec)) cosθi / π
            pdf = ps * p_spec
            p_diffuse = 1 - ps
            p_diffuse *= cos_i
            p_diffuse *= sampling.INV_PI
            pdf += p_diffuse
        # zero off the front side and where the ratios overflowed
        ok = np.isfinite(value)
        ok &= front
        value = keep(value, ok).astype(np.float32, copy=False)
        pdf = keep(pdf, front & np.isfinite(pdf)).astype(np.float32, copy=False)
        return value, pdf
