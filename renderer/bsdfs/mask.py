"""Opacity mask (Mitsuba's mask): the nested BSDF where the surface is opaque, nothing where
it is transparent. With opacity α in [0, 1] (a number or a texture's luminance, clamped, as
Mitsuba's eval_1), the surface is the mixture

    f = α f_nested + (1 − α) δ(wi = −wo),

the second term a null interaction: the ray goes on through the surface, unchanged.

Sampling picks the nested BSDF with probability α (u3 < α, u3 rescaled to [0, 1) for it),
else the null lobe. A null sample continues the ray along −wo with weight 1 (its share
(1 − α) over its probability (1 − α)); it is a Dirac lobe, so the light that it finds behind
the surface counts in full (as after a mirror), and it is a segment of the path (Mitsuba
counts it in max_depth too). A nested sample keeps its own weight f/p (α f over α p), and
its density is α p_nested, the pdf that eval_pdf gives for light samples (as Mitsuba 3's).

Shadow rays stop at a mask, transparent or not, as Mitsuba's path tracer's do: light
through the transparent parts arrives by the null lobe (the BSDF strategy), unbiased.
"""
from __future__ import annotations

import copy

import numpy as np

from ..scene.description import BSDFDesc
from ..scene.specs import P, Plugin, Spec
from ..scene.xml import fail
from .base import BSDF, BSDFSample, make_bsdf, register

BELOW_ONE = np.float32(1 - 2 ** -24)


@register("mask")
class Mask(BSDF):
    params = Spec({"opacity": P("float", 0.5)}, nested={"bsdf": 1})
    texturable_numbers = ("opacity",)
    needs_third_random = True            # u3 chooses between the nested BSDF and the null lobe
    one_sided = False                    # it transmits (the null lobe): twosided goes inside
    linear_in_nested = False             # the null lobe takes no colour of the nested BSDF

    @classmethod
    def describe(cls, plugin: Plugin) -> BSDFDesc:
        bsdf = plugin.one("bsdf")
        if bsdf is None:
            fail(plugin.node, "mask needs a nested <bsdf> (or <ref>): the material where the "
                              "surface is opaque")
        return BSDFDesc(type=cls.name, params=cls.from_params(plugin), source=plugin.source,
                        id=plugin.node.attrs.get("id"), nested=[bsdf])

    @classmethod
    def build(cls, params, nested, hemisphere):
        return cls(make_bsdf(nested[0], hemisphere), opacity=params["opacity"])

    def __init__(self, nested: BSDF, opacity=0.5):
        self.nested = nested
        self.alpha = np.clip(np.asarray(opacity, np.float32), 0, 1)
        self.is_delta = nested.is_delta      # light sampling applies where the nested does

    @property
    def textured(self):
        return bool(self.textures) or self.nested.textured

    def at(self, where):
        new = copy.copy(self)
        new.nested = self.nested.at(where)
        if "opacity" in self.textures:
            new.alpha = np.clip(self.textures["opacity"].at_1(where), 0, 1).astype(np.float32)
        return new

    def eval_pdf(self, wo, wi):
        """α f_nested and α p_nested (the null lobe is a Dirac: nothing for given pairs)."""
        f, p = self.nested.eval_pdf(wo, wi)
        return ((self.alpha * f).astype(np.float32, copy=False),
                (self.alpha * p).astype(np.float32, copy=False))

    def sample(self, wo, u1, u2, u3):
        n = wo.shape[1]
        alpha = np.broadcast_to(self.alpha, (n,))
        nested = u3 < alpha                            # the nested BSDF with probability α
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.nan_to_num(np.minimum(u3 / alpha, BELOW_ONE), nan=0, posinf=0, neginf=0)
        bs = self.nested.sample(wo, u1, u2, u.astype(np.float32, copy=False))
        # the null lobe: on through the surface along −wo, weight (1 − α) / (1 − α) = 1
        wi = np.where(nested, bs.wi, -wo).astype(np.float32, copy=False)
        weight = np.where(nested, bs.weight, np.float32(1)).astype(np.float32, copy=False)
        pdf = np.where(nested, alpha * bs.pdf, 1 - alpha).astype(np.float32, copy=False)
        delta = np.where(nested, bs.delta, True)
        eta = None if bs.eta is None else np.where(nested, bs.eta, np.float32(1))
        return BSDFSample(wi, weight, pdf, delta, eta)
