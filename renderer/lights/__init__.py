"""Lights: emitting triangles, emitting spheres, point lights and the constant environment,
one module per kind behind one contract (base.py), and the choice among them (selection.py).

Direct light is estimated in the area formulation (chapter eq. for Ld):
    Ld ≈ f · Le · G · V / p_A,   G = cosθx cosθy / r²,
which we carry out in solid angle, p_ω = p_A · r² / cosθy, so that the same pdf_light serves
the MIS weights of BSDF-sampled rays that hit a light. Every pdf_light includes the
probability of picking that light.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .area import AreaLights
from .base import LightSample
from .environment import EnvironmentLight
from .point import PointLights
from .selection import AliasTable, selection_weights
from .sphere import SphereLights

__all__ = ["AreaLights", "EnvironmentLight", "LightSample", "LightSampler", "PointLights",
           "SceneLights", "SphereLights"]


@dataclass
class SceneLights:
    """What the compiled scene knows of its emitters, one object per kind."""
    area: AreaLights
    spheres: SphereLights
    points: PointLights
    environment: EnvironmentLight | None


class LightSampler:
    """Picks a light (alias table over every light of every kind), then a point on it; and
    pdf_light, selection included, of the lights that BSDF-sampled rays hit."""

    def __init__(self, lights: SceneLights, policy: str = "power", delta_only: bool = False):
        # the order of the selection table: triangles, spheres, the sky, point lights
        kinds = {"area": lights.area, "spheres": lights.spheres,
                 "environment": lights.environment, "points": lights.points}
        in_table = [name for name, k in kinds.items()
                    if k is not None and k.count and (k.delta or not delta_only)]
        counts = [kinds[name].count for name in in_table]
        self.count = sum(counts)
        pmf = {}
        if self.count:
            weights = selection_weights(np.concatenate([kinds[name].power for name in in_table]),
                                        np.concatenate([kinds[name].emitter for name in in_table]),
                                        np.concatenate([kinds[name].share for name in in_table]),
                                        policy)
            if weights.sum() <= 0:       # every light is black: keep the sampler harmless
                weights = np.ones_like(weights)
            self.table = AliasTable(weights)
            start = np.cumsum([0] + counts)
            pmf = {name: self.table.pmf[a:b] for name, a, b in zip(in_table, start, start[1:])}
            #: for each entry of the table: its kind and its index among the lights of the kind
            self.kind_of = np.repeat(np.arange(len(in_table)), counts).astype(np.int8)
            self.index_in_kind = (np.arange(self.count) - start[self.kind_of]).astype(np.int32)

        def selected(name):       # a kind left out of the table is never picked: P(select) = 0
            k = kinds[name]
            return None if k is None else k.selected(pmf.get(name, np.zeros(k.count)))
        self.area, self.spheres = selected("area"), selected("spheres")
        self.environment, self.points = selected("environment"), selected("points")
        self.kinds = [getattr(self, name) for name in in_table]

    def sample(self, p, us, ul) -> LightSample:
        """One light sample for each shading point p (3, N) float64; us, ul: uniform pairs
        for the selection and for the point on the light."""
        n = p.shape[1]
        pick = self.table.sample(*us)
        select = np.take(self.table.pmf, pick)
        if len(self.kinds) == 1:      # one kind of light: pick is its index
            return self.kinds[0].sample(p, pick, *ul)._replace(select=select)
        kind = np.take(self.kind_of, pick)
        index = np.take(self.index_in_kind, pick)
        out = LightSample(np.zeros((3, n)), np.zeros((3, n)), np.ones(n, bool),
                          np.zeros((3, n), np.float32), np.zeros(n), np.zeros(n, bool),
                          np.zeros(n, bool))
        for k, light in enumerate(self.kinds):
            sel = np.flatnonzero(kind == k)
            if len(sel) == 0:
                continue
            r = light.sample(p[:, sel], index[sel], ul[0][sel], ul[1][sel])
            for field, value in zip(LightSample._fields, r[:-1]):
                getattr(out, field)[..., sel] = value
        return out._replace(select=select)

    def pdf_light(self, prim, sphere, origin, dist, cos_l):
        """pdf_light of the points that rays from `origin` hit on emitters (triangle prim,
        sphere or −1; None: no spheres in the scene), at distance dist, cosθy = cos_l."""
        p = np.zeros(len(prim))
        tri = np.take(self.area.of_triangle, prim)
        on_tri = tri >= 0
        if on_tri.any():
            p[on_tri] = self.area.pdf_light(tri[on_tri], None, dist[on_tri], cos_l[on_tri])
        on_sph = np.flatnonzero(sphere >= 0) if sphere is not None else ()
        if len(on_sph):
            p[on_sph] = self.spheres.pdf_light(self.spheres.of_sphere[sphere[on_sph]],
                                               origin[:, on_sph].astype(np.float64, copy=False),
                                               dist[on_sph], cos_l[on_sph])
        return p

    def pdf_light_escaped(self, n):
        """pdf_light of n rays that leave the scene: the environment's."""
        return self.environment.pdf_light(np.zeros(n, np.int32))

