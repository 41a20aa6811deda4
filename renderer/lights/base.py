"""The contract every kind of light keeps, and the sample it returns.

One object holds all the lights of one kind as arrays with named fields (structure of
arrays); light i of the kind is entry i of each array. Every kind provides

  count                          how many lights of the kind
  delta                          True when no BSDF sample can hit them (point lights)
  power, emitter, share          Φ of each light, its scene emitter and its share of that
                                 emitter's area: what light selection weighs (selection.py)
  selected(pmf)                  the same lights, told the probability of picking each
  bounds()                       a box, the power and the cone of emission directions of
                                 each light: what the light tree (tree.py) weighs
  sample(p, i, u1, u2)           a point on light i for each shading point p: a LightSample
                                 whose pdf is in solid angle and includes P(select)

and the kinds a ray can hit (delta False) also

  pdf_light(i, origin, dist, cos_l)   the pdf with which sample() would have produced the
                                      point that a BSDF-sampled ray from `origin` hit on
                                      light i (distance dist, cosθy = cos_l): the MIS weight's
  radiance                            the emitted radiance Le
"""
from __future__ import annotations

from dataclasses import replace
from typing import NamedTuple

import numpy as np


class LightSample(NamedTuple):
    """One light sample per shading point. `finite`, `delta` and `valid` may be plain bools
    where every sample shares the value (one kind of light): they broadcast like arrays."""
    wi: np.ndarray        # (3, N) unit direction from the shading point to the light
    target: np.ndarray    # (3, N) end of the shadow ray (already off the light's surface)
    finite: np.ndarray    # (N,) bool: False for the environment (shadow ray to infinity)
    Le: np.ndarray        # (3, N) float32 radiance arriving (point lights: I / r²)
    pdf: np.ndarray       # (N,) float64 solid-angle pdf incl. selection (delta: selection only)
    delta: np.ndarray     # (N,) bool: a point light (no BSDF sample can reach it)
    valid: np.ndarray     # (N,) bool: the sample can contribute (front side, pdf > 0)
    select: np.ndarray | None = None   # (N,) P(picking this light), the part of pdf it is


def mean_rgb(rgb):
    """The mean of the three channels of (3, n) colours: the scalar that power weighs."""
    return np.asarray(rgb, np.float64).mean(axis=0)


class Lights:
    """What the kinds share: selected(pmf) is the same lights told the probability of
    picking each; each light is all of its emitter (share 1) unless the kind says otherwise."""

    def selected(self, pmf):
        return replace(self, pmf=pmf)

    @property
    def share(self):
        return np.ones(self.count)


class LightsWithoutShape(Lights):
    """Lights that are no shape of the scene (point, spot, directional): each is its own
    emitter, numbered −2, −3, ... apart from the shapes' emitters."""

    @property
    def emitter(self):
        return -2 - np.arange(self.count)
