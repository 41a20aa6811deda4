"""The BSDF interface and the registry that maps XML names to classes.

Each BSDF class owns what the scene file may say about it and how the renderer treats it:
  params              its Spec: the XML parameters, their kinds, defaults and checks
  describe(plugin)    a checked <bsdf> element -> BSDFDesc (from_params: the arguments)
  build(...)          a BSDFDesc's parameters -> the BSDF object
  is_delta            every lobe is a Dirac delta (eval and pdf are zero: no light sampling);
                      a BSDF with a smooth and a delta lobe (plastic) is not: its eval and
                      pdf are those of the smooth lobe, and BSDFSample.delta tells which
                      lobe each sample came from (the integrator's MIS reads it per path)
  needs_third_random  sample() reads u3 (besides the two numbers of the direction)
  tint_param          the colour parameter f is linear in, or None: materials differing
                      only by it share one kernel, tinted per path
  shared_param        a number materials may differ by and still share one kernel, which
                      takes it per path (with_param(values): a copy with them), or None
  texturable          the colour parameters a texture may give (those Mitsuba 3 textures)
  texturable_numbers  the scalar parameters a texture may give (a roughness, a weight)
  needs_mean          the textured colours whose mean over the texture it needs (plastic's
                      lobe weights): a texture without a mean (mesh_attribute) cannot give them
  set_colours(...)    the texturable colours, (3, 1) constants or (3, n) one per path, and
                      what derives from them; with_colours(colours): a copy with its colours
                      given per path (a textured material's kernel for the paths at it)
  with_numbers(...)   a copy with textured numbers given per path, (n,) each
  textures            the instance's textured parameters (name -> Texture; make_bsdf sets
                      them, with `constants`, its other texturable colours as described)
  at(where)           the BSDF at the hits of the paths of a group (textures.Where): a copy
                      whose textured parameters take their values there (itself if none);
                      BSDFs holding others apply it to them
  textured            at() changes something (a texture here or in a nested BSDF)
  one_sided           reflects on the front side only (what twosided may wrap)
  linear_in_nested    f is its nested BSDF's f times what takes no colour of it (twosided,
                      the maps): the nested BSDF's textured tint may tint it whole
  perturbs_frame      turns the shading frame (normal and bump maps): the scene then
                      shades in Mitsuba's frame, s along dp/du (vec.tangent_frame)
  needs_dpdv          needs dp/dv at the hits too (bump maps)
"""
from __future__ import annotations

import copy
from typing import Any, NamedTuple

import numpy as np

from ..scene.description import BSDFDesc
from ..scene.specs import Plugin, Spec

REGISTRY: dict[str, type["BSDF"]] = {}

#: Mitsuba's BSDF for a shape that names none (with its default reflectance, 0.5)
DEFAULT_BSDF = "diffuse"


def register(name: str):
    def deco(cls):
        cls.name = name
        REGISTRY[name] = cls
        return cls
    return deco


class BSDFSample(NamedTuple):
    wi: np.ndarray       # (3, N) float32 local direction
    weight: np.ndarray   # (3, N) float32 f·cosθi / pdf (zero where the sample is invalid)
    pdf: np.ndarray      # (N,) float32 solid-angle pdf (for delta lobes: the lobe probability)
    delta: np.ndarray    # (N,) bool: sampled from a delta lobe
    eta: np.ndarray | None = None   # (N,) relative IOR crossed (None: 1 everywhere)


class BSDF:
    name = "?"
    params = Spec({})
    #: every lobe is a Dirac delta: no light sampling, no MIS here
    is_delta = False
    #: sample() uses u3 (to choose a lobe)
    needs_third_random = False
    #: the name of the colour parameter f is linear in (None: none)
    tint_param: str | None = None
    #: a number (a description's parameter) that with_param can give per path, or None
    shared_param: str | None = None
    #: the colour parameters a texture may give
    texturable: tuple[str, ...] = ()
    #: the scalar parameters a texture may give (its luminance: Mitsuba's eval_1)
    texturable_numbers: tuple[str, ...] = ()
    #: the textured colours whose mean the BSDF needs (a texture must have one)
    needs_mean: tuple[str, ...] = ()
    #: this instance's textured parameters (name -> Texture) and its other texturable colours
    textures: dict = {}
    constants: dict = {}
    #: reflects on the front side only (the twosided adapter may wrap it)
    one_sided = True
    #: f is the nested BSDF's times what takes none of its colours (a tint passes through)
    linear_in_nested = True
    #: turns the shading frame (its textures are relative to Mitsuba's, s along dp/du)
    perturbs_frame = False
    #: needs dp/dv at the hits (textures.Where.dpdv)
    needs_dpdv = False

    @classmethod
    def from_params(cls, plugin: Plugin) -> dict[str, Any]:
        """The constructor's keyword arguments from a checked <bsdf> element (by default
        its parameters as read)."""
        return dict(plugin.values)

    @classmethod
    def describe(cls, plugin: Plugin) -> BSDFDesc:
        """The description of a checked <bsdf> element."""
        return BSDFDesc(type=cls.name, params=cls.from_params(plugin), source=plugin.source,
                        id=plugin.node.attrs.get("id"))

    @classmethod
    def build(cls, params: dict[str, Any], nested: list[BSDFDesc], hemisphere: str) -> "BSDF":
        """The BSDF of a description's parameters (`hemisphere`: how diffuse BSDFs sample)."""
        return cls(**params)

    def set_colours(self, **colours):
        """Set the texturable colours (each a constant or one (3, n) column per path) and
        recompute what derives from them."""
        raise NotImplementedError

    def with_colours(self, colours: dict[str, Any]) -> "BSDF":
        """A copy with every texturable colour given in `colours`, (3, n) arrays for n
        paths (or constants); the rest of the BSDF (tables, η, roughness) is shared."""
        new = copy.copy(self)
        new.set_colours(**colours)
        return new

    def with_param(self, values) -> "BSDF":
        """A copy whose shared_param is `values`, one per path (n,)."""
        raise NotImplementedError

    def with_numbers(self, numbers: dict) -> "BSDF":
        """A copy with the texturable numbers in `numbers` given per path, (n,) each."""
        raise NotImplementedError

    @property
    def textured(self) -> bool:
        """at() looks something up (a texture on this BSDF or on one it holds)."""
        return bool(self.textures)

    def at(self, where) -> "BSDF":
        """This BSDF at the hits `where` (textures.Where) of the paths of a group: a copy
        with each textured colour and number taking its value there."""
        if not self.textures:
            return self
        new = self
        if any(name in self.textures for name in self.texturable):
            new = self.with_colours({name: self.textures[name].at(where) if name in self.textures
                                     else self.constants[name] for name in self.texturable})
        numbers = {name: texture.at_1(where) for name, texture in self.textures.items()
                   if name in self.texturable_numbers}
        return new.with_numbers(numbers) if numbers else new

    def sample(self, wo, u1, u2, u3) -> BSDFSample:
        raise NotImplementedError

    def eval(self, wo, wi):
        """f·cosθi; zero for a delta BSDF (no sampled pair lies on a Dirac lobe). A BSDF
        that computes f and pdf together (eval_pdf) gets its eval and pdf from there."""
        if self.is_delta:
            return np.zeros_like(wi)
        if self._pairs:
            return self.eval_pdf(wo, wi)[0]
        raise NotImplementedError

    def pdf(self, wo, wi):
        """pdf_bsdf(wi | wo) in solid angle; zero for a delta BSDF."""
        if self.is_delta:
            return np.zeros(wi.shape[1], np.float32)
        if self._pairs:
            return self.eval_pdf(wo, wi)[1]
        raise NotImplementedError

    def eval_pdf(self, wo, wi):
        """f·cosθi and pdf together (BSDFs override it when they share work)."""
        return self.eval(wo, wi), self.pdf(wo, wi)

    @property
    def _pairs(self) -> bool:
        """The class computes f and pdf together: it overrides eval_pdf."""
        return type(self).eval_pdf is not BSDF.eval_pdf


def rgb(value) -> np.ndarray:
    """A colour as a float32 column that broadcasts against (3, N): a constant (3,) becomes
    (3, 1); per-path colours (3, N) stay as they are."""
    return np.asarray(value, np.float32).reshape(3, -1)


def make_bsdf(desc: BSDFDesc | None, hemisphere: str = "cosine") -> BSDF:
    """Build the BSDF an XML description asks for (None: Mitsuba's default BSDF, every
    parameter at its default)."""
    if desc is None:
        cls = REGISTRY[DEFAULT_BSDF]
        return cls.build(cls.params.defaults(), [], hemisphere)
    cls = REGISTRY[desc.type]
    bsdf = cls.build(desc.params, desc.nested, hemisphere)
    if desc.textures:
        bsdf.textures = dict(desc.textures)
        bsdf.constants = {name: desc.params[name] for name in cls.texturable}
    return bsdf
