"""The BSDF interface and the registry that maps XML names to classes."""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..scene.description import BSDFDesc

REGISTRY: dict[str, type["BSDF"]] = {}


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
    #: every lobe is a Dirac delta: no light sampling, no MIS here
    is_delta = False

    def sample(self, wo, u1, u2, u3) -> BSDFSample:
        raise NotImplementedError

    def eval(self, wo, wi):
        raise NotImplementedError

    def pdf(self, wo, wi):
        raise NotImplementedError

    def eval_pdf(self, wo, wi):
        """f·cosθi and pdf together (BSDFs override it when they share work)."""
        return self.eval(wo, wi), self.pdf(wo, wi)


def rgb(value) -> np.ndarray:
    """A constant colour as a (3, 1) float32 column that broadcasts against (3, N)."""
    return np.asarray(value, np.float32).reshape(3, 1)


def make_bsdf(desc: BSDFDesc | None, hemisphere: str = "cosine") -> BSDF:
    """Build the BSDF an XML description asks for (None: Mitsuba's default diffuse 0.5)."""
    if desc is None:
        return REGISTRY["diffuse"](reflectance=np.full(3, 0.5), hemisphere=hemisphere)
    cls = REGISTRY[desc.type]
    if desc.type == "twosided":
        nested = [make_bsdf(d, hemisphere) for d in desc.nested]
        return cls(*nested)
    if desc.type == "diffuse":
        return cls(hemisphere=hemisphere, **desc.params)
    return cls(**desc.params)
