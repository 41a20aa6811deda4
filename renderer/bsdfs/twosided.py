"""Two-sided adapter: the nested BSDF on both sides of the surface (or a second BSDF on the
back). Seen from below, both directions are mirrored to the front, z → −z, and back again."""
from __future__ import annotations

import numpy as np

from ..scene.description import BSDFDesc
from ..scene.specs import Plugin, Spec
from ..scene.xml import fail
from .base import REGISTRY, BSDF, register, make_bsdf


def _flip(w, back):
    return np.stack((w[0], w[1], np.where(back, -w[2], w[2])))


@register("twosided")
class TwoSided(BSDF):
    params = Spec({}, nested={"bsdf": 2})
    one_sided = False

    @classmethod
    def describe(cls, plugin: Plugin) -> BSDFDesc:
        """No parameters; the nested BSDFs (front, optional back), each one-sided."""
        items = plugin.nested.get("bsdf", [])
        if not items:
            fail(plugin.node, "twosided needs a nested <bsdf> (or <ref>) for its front side "
                              "(and optionally a second one for the back)")
        for node, bsdf in items:
            if bsdf.type == "mask":
                fail(node, "a mask cannot be nested in twosided: nest the twosided in the mask "
                           "(<bsdf type=\"mask\"> holding <bsdf type=\"twosided\">), as "
                           "Mitsuba's documentation does")
            if not REGISTRY[bsdf.type].one_sided:
                fail(node, f"a {bsdf.type} BSDF cannot be nested in twosided (Mitsuba allows "
                           f"only materials without transmission)")
        return BSDFDesc(type=cls.name, params={}, source=plugin.source,
                        id=plugin.node.attrs.get("id"), nested=[bsdf for _, bsdf in items])

    @classmethod
    def build(cls, params, nested, hemisphere):
        return cls(*[make_bsdf(d, hemisphere) for d in nested])

    def __init__(self, front: BSDF, back: BSDF | None = None):
        self.front = front
        self.back = back if back is not None else front
        self.is_delta = front.is_delta and self.back.is_delta
        self.needs_third_random = front.needs_third_random or self.back.needs_third_random

    def with_colours(self, colours):
        """The one nested BSDF with its colours given per path, on both sides (the loader
        lets only a lone nested BSDF be textured)."""
        return TwoSided(self.front.with_colours(colours))

    @property
    def textured(self):
        return self.front.textured or self.back.textured

    def at(self, where):
        """Each side at the hits (one BSDF on both sides stays one)."""
        front = self.front.at(where)
        return TwoSided(front, front if self.back is self.front else self.back.at(where))

    def _both(self, method, wo, *args):
        back = wo[2] < 0
        wo_f = _flip(wo, back)
        if self.back is self.front:
            return back, getattr(self.front, method)(wo_f, *args)
        idx_f, idx_b = np.flatnonzero(~back), np.flatnonzero(back)
        rf = getattr(self.front, method)(wo_f[:, idx_f], *[_take(a, idx_f) for a in args])
        rb = getattr(self.back, method)(wo_f[:, idx_b], *[_take(a, idx_b) for a in args])
        return back, _merge(rf, rb, idx_f, idx_b, wo.shape[1])

    def sample(self, wo, u1, u2, u3):
        back, s = self._both("sample", wo, u1, u2, u3)
        return s._replace(wi=_flip(s.wi, back))

    def eval_pdf(self, wo, wi):
        back = wo[2] < 0
        return self._both("eval_pdf", wo, _flip(wi, back))[1]


def _take(a, idx):
    return np.take(a, idx, axis=-1)


def _merge(rf, rb, idx_f, idx_b, n):
    """Scatter two partial results (tuples of arrays over the last axis) into one."""
    out = []
    for a, b in zip(rf, rb):
        if a is None or b is None:
            a = np.ones(len(idx_f), np.float32) if a is None else a
            b = np.ones(len(idx_b), np.float32) if b is None else b
        full = np.empty(a.shape[:-1] + (n,), a.dtype)
        full[..., idx_f] = a
        full[..., idx_b] = b
        out.append(full)
    return type(rf)(*out) if hasattr(rf, "_fields") else tuple(out)
