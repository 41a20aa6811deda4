"""Blend of two BSDFs (Mitsuba's blendbsdf): f = (1 − w) f₀ + w f₁, the weight w in [0, 1]
a number or a texture (its luminance, clamped, as Mitsuba's eval_1).

A mixture of densities: sampling picks BSDF 1 with probability w (u3 ≤ w, else BSDF 0, u3
rescaled to [0, 1) for the one chosen) and draws wi from it, so the density of wi is the
mixture's
    p(wi) = (1 − w) p₀(wi) + w p₁(wi),
and the weight f·cosθ / p is that of the blend, ((1 − w) f₀ + w f₁)·cosθ / p, both evaluated
at wi; a sample from a Dirac lobe of the one chosen keeps that lobe's weight (its share of
the blend, w_i f_i, drawn with probability w_i P_i). eval and pdf are the blend's: what MIS
weighs, for light samples and BSDF samples alike (Mitsuba 3 returns the chosen BSDF's own
weight and pdf, whose MIS weight then disagrees with its light samples' where p₀ ≠ p₁).
"""
from __future__ import annotations

import copy

import numpy as np

from ..scene.description import BSDFDesc
from ..scene.specs import P, Plugin, Spec
from ..scene.xml import fail
from .base import BSDF, BSDFSample, make_bsdf, register


@register("blendbsdf")
class BlendBSDF(BSDF):
    params = Spec({"weight": P("float", 0.5)}, nested={"bsdf": 2})
    texturable_numbers = ("weight",)
    needs_third_random = True           # u3 chooses the BSDF

    @classmethod
    def describe(cls, plugin: Plugin) -> BSDFDesc:
        """The weight and the two nested BSDFs, in the order written."""
        items = plugin.nested.get("bsdf", [])
        if len(items) != 2:
            fail(plugin.node, f"blendbsdf needs two nested <bsdf> (or <ref>) to blend, not "
                              f"{len(items)} (as in Mitsuba)")
        return BSDFDesc(type=cls.name, params=cls.from_params(plugin), source=plugin.source,
                        id=plugin.node.attrs.get("id"), nested=[bsdf for _, bsdf in items])

    @classmethod
    def build(cls, params, nested, hemisphere):
        return cls(*[make_bsdf(d, hemisphere) for d in nested], weight=params["weight"])

    def __init__(self, first: BSDF, second: BSDF, weight=0.5):
        self.first, self.second = first, second
        self.w = np.clip(np.asarray(weight, np.float32), 0, 1)
        self.is_delta = first.is_delta and second.is_delta

    @property
    def textured(self):
        return bool(self.textures) or self.first.textured or self.second.textured

    def at(self, where):
        new = copy.copy(self)
        new.first, new.second = self.first.at(where), self.second.at(where)
        if "weight" in self.textures:
            new.w = np.clip(self.textures["weight"].at_1(where), 0, 1)
        return new

    def eval_pdf(self, wo, wi):
        """(1 − w) f₀ + w f₁ and (1 − w) p₀ + w p₁."""
        f0, p0 = self.first.eval_pdf(wo, wi)
        f1, p1 = self.second.eval_pdf(wo, wi)
        w = self.w
        return (((1 - w) * f0 + w * f1).astype(np.float32, copy=False),
                ((1 - w) * p0 + w * p1).astype(np.float32, copy=False))

    def sample(self, wo, u1, u2, u3):
        n = wo.shape[1]
        w = np.broadcast_to(self.w, (n,))
        second = u3 <= w                            # BSDF 1 with probability w (Mitsuba's)
        pick = lambda a, b: np.where(second, b, a)  # noqa: E731  (the chosen BSDF's)
        # both BSDFs sample every path (their colours and numbers may be per path), u3
        # rescaled for each: (u3 − w) / (1 − w) for BSDF 0, u3 / w for BSDF 1
        below1 = np.float32(1 - 2 ** -24)
        with np.errstate(divide="ignore", invalid="ignore"):
            u_first = np.nan_to_num(np.minimum((u3 - w) / (1 - w), below1), nan=0, posinf=0, neginf=0)
            u_second = np.nan_to_num(np.minimum(u3 / w, below1), nan=0, posinf=0, neginf=0)
        s0 = self.first.sample(wo, u1, u2, np.maximum(u_first, 0).astype(np.float32))
        s1 = self.second.sample(wo, u1, u2, u_second.astype(np.float32))
        wi = pick(s0.wi, s1.wi).astype(np.float32, copy=False)
        delta = pick(s0.delta, s1.delta)
        share = pick(1 - w, w)
        # a smooth sample: the blend's f·cosθ / p at wi, where the chosen BSDF could draw
        # wi (its own pdf there > 0: elsewhere its sample was void)
        f0, p0 = self.first.eval_pdf(wo, wi)
        f1, p1 = self.second.eval_pdf(wo, wi)
        f, p = (1 - w) * f0 + w * f1, (1 - w) * p0 + w * p1
        ok = (pick(p0, p1) > 0) & (pick(s0.pdf, s1.pdf) > 0) & (p > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            smooth_weight = np.where(ok, f / p, 0)
        # a sample of a Dirac lobe keeps its weight, drawn with probability share · P(lobe)
        weight = np.where(delta, pick(s0.weight, s1.weight), smooth_weight)
        pdf = np.where(delta, share * pick(s0.pdf, s1.pdf), np.where(ok, p, 0))
        eta = None
        if s0.eta is not None or s1.eta is not None:
            one = np.ones(n, np.float32)
            eta = pick(one if s0.eta is None else s0.eta, one if s1.eta is None else s1.eta)
        return BSDFSample(wi, weight.astype(np.float32, copy=False),
                          pdf.astype(np.float32, copy=False), delta, eta)
