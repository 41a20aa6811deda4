"""Lights: emitting triangles, emitting spheres, point and spot lights, directional lights
and the environment (constant or an image), one module per kind behind one contract
(base.py), and the choice among them (selection.py).

Direct light is estimated in the area formulation (chapter eq. for Ld):
    Ld ≈ f · Le · G · V / p_A,   G = cosθx cosθy / r²,
which we carry out in solid angle, p_ω = p_A · r² / cosθy, so that the same pdf_light serves
the MIS weights of BSDF-sampled rays that hit a light. Every pdf_light includes the
probability of picking that light.

Three ways to pick the light: 'uniform' and 'power' draw from one alias table (selection.py),
the same for every shading point; 'tree' walks a light BVH by the importance of its nodes at
the shading point (tree.py). Under 'tree' the kinds are told P(select) = 1 and the sampler
multiplies in the tree's probability of the light at p. The environment stays outside the
tree: it is picked first, with its share of the power (as 'power' would pick it), and the
tree gets the rest, so p_light(sky) = P(sky) · p_ω(sky) wherever the shading point is;
directional lights, infinitely far too, stay outside with the sky, picked by power. The tree's
p_light of a BSDF-sampled hit is taken at the ray's origin, which lies within the spawn
offset (2⁻¹⁹ of the scene's scale) of the shading point that light sampling used, as the
sphere lights' cone pdf already is. At glossy surfaces (rough conductors) the tree's
importance also weighs how much of the surface's microfacet lobe each node can fill
(tree.lobe_term): the lobe of a shading point (its mirror direction and α²) goes with
select(), and is kept with the path for the p_light of the light its BSDF-sampled ray hits.
From the third vertex of a path on (WALK_DEPTH) the tree's walk stops at its cut: a deep
vertex's light is a small part of the image, and the full walk would cost there what it
costs at the first; the p_light of a BSDF hit uses the walk of the vertex the ray left.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import vec
from .area import AreaLights
from .base import LightSample
from .directional import DirectionalLights
from .envmap import EnvMapLight
from .environment import EnvironmentLight
from .point import PointLights
from .selection import AliasTable, selection_weights
from .sphere import SphereLights
from .spot import SpotLights
from .tree import NO_LOBE, LightBounds, LightTree, lobe_alpha2

__all__ = ["AreaLights", "DirectionalLights", "EnvMapLight", "EnvironmentLight", "LightSample",
           "LightSampler", "PointLights", "SceneLights", "SphereLights", "SpotLights", "WALK_DEPTH"]

#: the kinds the light tree leaves out: infinitely far, they have no place in its boxes
OUTSIDE_TREE = ("environment", "directionals")
#: the vertices of a path (0: where the camera ray lands) whose light the tree's full walk
#: picks; at deeper ones, whose light is a smaller part of the image, the walk stops at the
#: cut and picks among its node's lights by power (tree.sample coarse): one level, not ⌈log₂ n⌉
WALK_DEPTH = 2


@dataclass
class SceneLights:
    """What the compiled scene knows of its emitters, one object per kind."""
    area: AreaLights
    spheres: SphereLights
    points: PointLights
    environment: EnvironmentLight | EnvMapLight | None
    spots: SpotLights | None = None
    directionals: DirectionalLights | None = None


class LightSampler:
    """Picks a light (an alias table over every light of every kind, or the light tree), then
    a point on it; and pdf_light, selection included, of the lights that BSDF-sampled rays hit."""

    def __init__(self, lights: SceneLights, policy: str = "power", delta_only: bool = False,
                 materials=()):
        # the order of the selection table: triangles, spheres, the sky, point, spot and
        # directional lights
        kinds = {"area": lights.area, "spheres": lights.spheres,
                 "environment": lights.environment, "points": lights.points,
                 "spots": lights.spots, "directionals": lights.directionals}
        in_table = [name for name, k in kinds.items()
                    if k is not None and k.count and (k.delta or not delta_only)]
        counts = [kinds[name].count for name in in_table]
        self.count = sum(counts)
        self.tree = None
        pmf = {}
        if policy == "tree" and any(name not in OUTSIDE_TREE for name in in_table):
            pmf = self.build_tree(kinds, in_table, counts)
        elif self.count:
            # emitter ids are unique within a kind; (id, kind) pairs are unique across kinds
            weights = selection_weights(np.concatenate([kinds[name].power for name in in_table]),
                                        np.concatenate([kinds[name].emitter * len(in_table) + j
                                                        for j, name in enumerate(in_table)]),
                                        np.concatenate([kinds[name].share for name in in_table]),
                                        "power" if policy == "tree" else policy)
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
        self.spots, self.directionals = selected("spots"), selected("directionals")
        self.kinds = [getattr(self, name) for name in in_table]
        #: α² of the lobe of each material (materials: the scene's BSDF descriptions), under
        #: the tree and if some material has a lobe (else None: no lobe term anywhere)
        a2 = np.array([lobe_alpha2(m) for m in materials], np.float32)
        self.lobe_a2 = a2 if self.tree is not None and (a2 < NO_LOBE).any() else None

    def build_tree(self, kinds, in_table, counts):
        """The light tree over every light of the table but the sky and the directional
        lights, which keep their share of the power; returns the kinds' P(select) (1: the
        tree's pmf is multiplied in)."""
        start = np.cumsum([0] + counts)
        self.kind_of = np.repeat(np.arange(len(in_table)), counts).astype(np.int8)
        self.index_in_kind = (np.arange(self.count) - start[self.kind_of]).astype(np.int32)
        self.start = dict(zip(in_table, start))
        in_tree = [name for name in in_table if name not in OUTSIDE_TREE]
        power = {name: kinds[name].power for name in in_table}
        total = sum(float(v.sum()) for v in power.values())
        self.p_sky = 0.0
        if "environment" in in_table:
            self.p_sky = float(power["environment"][0]) / total if total > 0 else 1 / self.count
        # the lights outside the tree: the table entry and P(select) of each, and P(outside)
        outside = [name for name in in_table if name in OUTSIDE_TREE]
        self.outside_entry = np.concatenate([start[in_table.index(name)] + np.arange(kinds[name].count)
                                             for name in outside]).astype(np.int64) \
            if outside else np.zeros(0, np.int64)
        self.outside_pmf = np.concatenate([power[name] / total if total > 0 else
                                           np.full(kinds[name].count, 1 / self.count)
                                           for name in outside]) if outside else np.zeros(0)
        self.p_out = self.p_sky if outside == ["environment"] else float(self.outside_pmf.sum())
        if len(self.outside_entry) > 1:
            self.outside_table = AliasTable(self.outside_pmf if self.p_out > 0
                                            else np.ones(len(self.outside_pmf)))
        parts = [kinds[name].bounds() for name in in_tree]
        bounds = LightBounds(*(np.concatenate(f, axis=-1) for f in zip(*parts)))
        if bounds.phi.sum() <= 0:        # every light is black: keep the sampler harmless
            bounds = bounds._replace(phi=np.ones_like(bounds.phi))
        self.tree = LightTree(bounds)
        #: the table entry of each light of the tree, and the tree's light of each entry
        self.tree_entry = np.concatenate([start[in_table.index(name)] + np.arange(kinds[name].count)
                                          for name in in_tree])
        self.tree_light = np.full(self.count, -1, np.int64)
        self.tree_light[self.tree_entry] = np.arange(len(self.tree_entry))
        return {name: np.ones(kinds[name].count) for name in in_table}

    def lobes(self, d, ns, material):
        """The lobes (4, N) float32 of the shading points where rays d arrive, for the
        tree's importance (tree.lobe_term): the mirror direction r = d − 2 (d · ns) ns and
        α² of the material (NO_LOBE: none); None where there is no lobe term (no tree, or no
        glossy surface among the points)."""
        if self.lobe_a2 is None:
            return None
        a2 = np.take(self.lobe_a2, material)
        if (a2 == NO_LOBE).all():
            return None
        lobe = np.empty((4, len(a2)), np.float32)
        lobe[:3] = d - 2 * vec.dot(d, ns) * ns
        lobe[3] = a2
        return lobe

    @staticmethod
    def lobe_groups(lobe, n):
        """The points (index arrays, or a slice for all n) with a lobe and those without,
        each with its lobes (None: no lobe term, whose cost the tree then saves)."""
        if lobe is None:
            return [(slice(None), None)]
        glossy = lobe[3] < NO_LOBE
        idx = np.flatnonzero(glossy)
        if len(idx) == n:
            return [(slice(None), lobe)]
        rest = np.flatnonzero(~glossy)
        return (([(idx, np.take(lobe, idx, 1))] if len(idx) else [])
                + ([(rest, None)] if len(rest) else []))

    def select(self, p, us, lobe=None, depth=0):
        """The table entry picked for each shading point and its probability P(select | p);
        lobe: the points' lobes (lobes()) or None; depth: the vertex's (WALK_DEPTH)."""
        if self.tree is None:
            pick = self.table.sample(*us)
            return pick, np.take(self.table.pmf, pick)
        out = us[0] < self.p_out
        first = len(self.outside_entry) > 0
        pick = np.full(p.shape[1], self.outside_entry[0] if first else 0, np.int64)
        select = np.full(p.shape[1], self.outside_pmf[0] if first else 0.0)
        if len(self.outside_entry) > 1:      # several lights outside the tree: by power
            far = np.flatnonzero(out)
            k = self.outside_table.sample(us[0][far] / self.p_out, us[1][far])
            pick[far] = np.take(self.outside_entry, k)
            select[far] = np.take(self.outside_pmf, k)
        ground = np.flatnonzero(~out)
        if len(ground) == 0:
            return pick, select
        if len(ground) < p.shape[1]:
            p, us, lobe = p[:, ground], us[1][ground], None if lobe is None else lobe[:, ground]
        else:
            us = us[1]
        t_pick, t_pmf = np.zeros(len(ground), np.int64), np.zeros(len(ground))
        for sel, lb in self.lobe_groups(lobe, len(ground)):
            t = self.tree.sample(vec.cols(p, sel), us[sel], lb, depth >= WALK_DEPTH)
            t_pick[sel], t_pmf[sel] = t.light, t.pmf
        pick[ground] = np.take(self.tree_entry, t_pick)
        select[ground] = (1 - self.p_out) * t_pmf
        return pick, select

    def pdf_select(self, entry, origin, lobe=None, depth=0):
        """The tree's P(select | origin) of the table entries (N,) at the ray origins (3, N)
        with the lobes and the depth of the vertices they left, computed as select() computed
        it."""
        light = np.take(self.tree_light, entry)
        pmf = np.zeros(len(light))
        for sel, lb in self.lobe_groups(lobe, len(light)):
            pmf[sel] = self.tree.pmf(light[sel], vec.cols(origin, sel), lb, depth >= WALK_DEPTH)
        return (1 - self.p_out) * pmf

    def sample(self, p, us, ul, lobe=None, depth=0) -> LightSample:
        """One light sample for each shading point p (3, N) float64; us, ul: uniform pairs
        for the selection and for the point on the light; lobe: the points' lobes (lobes());
        depth: the vertex's (WALK_DEPTH)."""
        n = p.shape[1]
        pick, select = self.select(p, us, lobe, depth)
        if self.tree is not None:
            return self.sample_picked(p, pick, ul, n, select)
        if len(self.kinds) == 1:      # one kind of light: pick is its index
            return self.kinds[0].sample(p, pick, *ul)._replace(select=select)
        return self.sample_picked(p, pick, ul, n, select)

    def sample_picked(self, p, pick, ul, n, select):
        """A point on each picked light; under the tree, P(select | p) is multiplied in."""
        if len(self.kinds) == 1:      # one kind of light: pick is its index, nothing to merge
            out = self.kinds[0].sample(p, pick, *ul)
        else:
            out = self.merged(p, pick, ul, n)
        if self.tree is not None:
            valid = out.valid & (select > 0)
            out = out._replace(pdf=np.where(valid, out.pdf * select, 0), valid=valid,
                               Le=out.Le * valid)
        return out._replace(select=select)

    def merged(self, p, pick, ul, n) -> LightSample:
        """The samples of every kind of light, each at its paths, in one LightSample; a flag
        that every kind gives as the same plain bool (`finite`, `delta`) stays that bool."""
        kind = np.take(self.kind_of, pick)
        index = np.take(self.index_in_kind, pick)
        parts = []
        for k, light in enumerate(self.kinds):
            sel = np.flatnonzero(kind == k)
            if len(sel):
                parts.append((sel, light.sample(vec.cols(p, sel), index[sel], ul[0][sel],
                                                ul[1][sel])))
        empty = LightSample(np.zeros((3, n)), np.zeros((3, n)), np.ones(n, bool),
                            np.zeros((3, n), np.float32), np.zeros(n), np.zeros(n, bool),
                            np.zeros(n, bool))
        fields = {}
        for i, field in enumerate(LightSample._fields[:-1]):
            values = [r[i] for _, r in parts]
            if all(isinstance(v, (bool, np.bool_)) for v in values) and len(set(values)) == 1:
                fields[field] = values[0]
                continue
            fields[field] = getattr(empty, field)
            for (sel, _), value in zip(parts, values):
                vec.put_cols(fields[field], sel, value)
        return LightSample(**fields)

    def pdf_light(self, prim, sphere, origin, dist, cos_l, lobe=None, depth=0):
        """pdf_light of the points that rays from `origin` hit on emitters (triangle prim,
        sphere or −1; None: no spheres in the scene), at distance dist, cosθy = cos_l; lobe
        and depth: the lobes (lobes()) or None and the depth of the vertex the rays left."""
        p = np.zeros(len(prim))
        tri = np.take(self.area.of_triangle, prim)
        on_tri = np.flatnonzero(tri >= 0)
        if len(on_tri):
            i = tri[on_tri]
            p[on_tri] = self.area.pdf_light(i, None, dist[on_tri], cos_l[on_tri])
            if self.tree is not None:
                p[on_tri] *= self.pdf_select(self.start["area"] + i, origin[:, on_tri],
                                             None if lobe is None else lobe[:, on_tri], depth)
        on_sph = np.flatnonzero(sphere >= 0) if sphere is not None else ()
        if len(on_sph):
            i = self.spheres.of_sphere[sphere[on_sph]]
            p[on_sph] = self.spheres.pdf_light(i, origin[:, on_sph].astype(np.float64, copy=False),
                                               dist[on_sph], cos_l[on_sph])
            if self.tree is not None:
                p[on_sph] *= self.pdf_select(self.start["spheres"] + i, origin[:, on_sph],
                                             None if lobe is None else lobe[:, on_sph], depth)
        return p

    def pdf_light_escaped(self, n, direction=None):
        """pdf_light of n rays that leave the scene along `direction` (3, n): the
        environment's (the constant one needs only n)."""
        p = self.environment.pdf_escaped(n, direction)
        return p * self.p_sky if self.tree is not None else p

