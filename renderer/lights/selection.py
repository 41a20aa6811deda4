"""Choosing which light to sample (the many-light problem): P(light | x), one policy a class.

A policy numbers the lights of the light sampler's kinds one after another (its entries)
and gives, as pbrt-v4's light samplers do,

    select(ctx, u1, u2)   the entry picked at each shading point and its probability
    pmf(entry, ctx)       P(entry | ctx) of given entries, as select() would have picked them

  UniformSelection   every emitter alike, a mesh's triangles by their share of its area
  PowerSelection     in proportion to power Φ (every light black: uniform)
  TreeSelection      by importance at the shading point: the light tree (tree.py), the
                     lights infinitely far picked first by their share of the power

The first two draw from an alias table (Walker 1977, Vose's construction), which draws from
any discrete distribution in O(1): one uniform picks a column, a second one decides between
the column and its alias. ctx is the shading point's LightContext (pbrt's
LightSampleContext): what the tree weighs; the table policies ignore it.
"""
from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np

from .. import vec
from .tree import NO_LOBE, LightBounds, LightTree, lobe_alpha2

#: the vertices of a path (0: where the camera ray lands) whose light the tree's full walk
#: picks; at deeper ones, whose light is a smaller part of the image, the walk stops at the
#: cut and picks among its node's lights by power (tree.sample coarse): one level, not ⌈log₂ n⌉
WALK_DEPTH = 2


class LightContext(NamedTuple):
    """What light selection knows of the shading points: p (3, N), the shading normal n
    (3, N), the lobe (4, N) float32 of a glossy surface for the light tree (TreeSelection.lobe;
    None: no lobe term) and the depth of the vertex (WALK_DEPTH)."""
    p: np.ndarray
    n: np.ndarray | None
    lobe: np.ndarray | None
    depth: int

    def cols(self, sel) -> "LightContext":
        """The context of the points sel (an index array, or a slice)."""
        if isinstance(sel, slice) and sel == slice(None):
            return self
        return LightContext(vec.cols(self.p, sel), None if self.n is None else vec.cols(self.n, sel),
                            None if self.lobe is None else vec.cols(self.lobe, sel), self.depth)


class AliasTable:
    def __init__(self, weights):
        w = np.asarray(weights, np.float64)
        if w.ndim != 1 or len(w) == 0 or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
            raise ValueError("alias table needs finite, non-negative weights with a positive sum")
        n = len(w)
        self.pmf = w / w.sum()
        scaled = self.pmf * n
        prob = np.ones(n)
        alias = np.arange(n)
        small = [i for i in range(n) if scaled[i] < 1]
        large = [i for i in range(n) if scaled[i] >= 1]
        while small and large:
            s, g = small.pop(), large.pop()
            prob[s] = scaled[s]
            alias[s] = g
            scaled[g] -= 1 - scaled[s]
            (small if scaled[g] < 1 else large).append(g)
        # what is left is 1 up to rounding
        self.prob = prob.astype(np.float32)
        self.alias = alias.astype(np.int32)
        self.n = n

    def sample(self, u1, u2):
        """Index i with probability pmf[i], from two uniforms in [0, 1)."""
        col = np.minimum((u1 * self.n).astype(np.int64), self.n - 1)
        keep = u2 < np.take(self.prob, col)
        return np.where(keep, col, np.take(self.alias, col)).astype(np.int32)


def selection_weights(power, emitter_id, area_share, policy: str):
    """Per light primitive, the weight of picking it.

    power:      Φ of each primitive (radiance × area × π, or intensity × 4π)
    emitter_id: which scene emitter each primitive belongs to (a mesh emitter has many)
    area_share: the primitive's share of its emitter's area (1 for spheres, points, the sky)
    'uniform':  each emitter equally likely, then its triangles by area
    'power':    proportional to Φ
    """
    power = np.asarray(power, np.float64)
    if policy == "power":
        if power.sum() > 0:
            return power
        policy = "uniform"
    if policy == "uniform":
        n_emitters = len(np.unique(emitter_id))
        return np.asarray(area_share, np.float64) / n_emitters
    raise ValueError(f"unknown light selection {policy!r}")


class LightSelection(ABC):
    """A policy of light selection over the lights of `kinds` (a list of Light), entry by
    entry: the lights of the first kind, then those of the next, ..."""
    #: whether P(light | ctx) depends on the context (False: the same at every point)
    weighs_context = False

    def __init__(self, kinds):
        self.counts = [k.count for k in kinds]
        self.count = sum(self.counts)

    @abstractmethod
    def select(self, ctx: LightContext, u1, u2):
        """The entry (N,) picked at each shading point of ctx, and P(entry | ctx) (N,)."""

    @abstractmethod
    def pmf(self, entry, ctx: LightContext):
        """P(entry | ctx) of the entries (N,) at the points of ctx."""

    def lobe(self, d, ns, material):
        """What the context carries of the surface for this policy: None (see TreeSelection)."""
        return None


class TableSelection(LightSelection):
    """A fixed distribution over the lights, the same at every shading point: an alias table
    of the weights that policy gives (selection_weights)."""
    policy = ""

    def __init__(self, kinds):
        super().__init__(kinds)
        # emitter ids are unique within a kind; (id, kind) pairs are unique across kinds
        weights = selection_weights(np.concatenate([k.power for k in kinds]),
                                    np.concatenate([k.emitter * len(kinds) + j
                                                    for j, k in enumerate(kinds)]),
                                    np.concatenate([k.share for k in kinds]), self.policy)
        if weights.sum() <= 0:       # every light is black: keep the sampler harmless
            weights = np.ones_like(weights)
        self.table = AliasTable(weights)

    def select(self, ctx, u1, u2):
        pick = self.table.sample(u1, u2)
        return pick, np.take(self.table.pmf, pick)

    def pmf(self, entry, ctx):
        return np.take(self.table.pmf, entry)


class UniformSelection(TableSelection):
    """P(light) = 1 / (number of emitters) · the light's share of its emitter's area."""
    policy = "uniform"


class PowerSelection(TableSelection):
    """P(light) = Φ_light / Σ Φ."""
    policy = "power"


class TreeSelection(LightSelection):
    """P(light | x) by the light tree's importance at x (tree.py), for every light but those
    infinitely far (Light.infinite: the sky, directional lights), which have no place in its
    boxes. They are picked first, each with its share of the power (as PowerSelection would
    pick it), and the tree gets the rest: P(sky) = Φ_sky / Σ Φ wherever x is, P(light in the
    tree) = (1 − P(outside)) · P_tree(light | x).

    The tree's pmf of a BSDF-sampled hit is taken at the ray's origin, which lies within the
    spawn offset (2⁻¹⁹ of the scene's scale) of the shading point that light sampling used,
    as the sphere lights' cone pdf already is. At glossy surfaces (rough conductors) the
    importance also weighs how much of the surface's microfacet lobe each node can fill
    (tree.lobe_term): the lobe of a shading point (its mirror direction and α², lobe())
    goes with its context, and is kept with the path for the pmf of the light its
    BSDF-sampled ray hits. From the third vertex of a path on (WALK_DEPTH) the walk stops at
    its cut: a deep vertex's light is a small part of the image, and the full walk would
    cost there what it costs at the first; the pmf of a BSDF hit uses the walk of the vertex
    the ray left."""
    weighs_context = True

    def __init__(self, kinds, materials=()):
        super().__init__(kinds)
        start = np.cumsum([0] + self.counts)
        power = [k.power for k in kinds]
        total = sum(float(v.sum()) for v in power)
        entries = [start[j] + np.arange(k.count) for j, k in enumerate(kinds)]
        far = [j for j, k in enumerate(kinds) if k.infinite]
        near = [j for j, k in enumerate(kinds) if not k.infinite]
        # the lights outside the tree: the entry and P(select) of each, and P(outside)
        self.outside_entry = (np.concatenate([entries[j] for j in far]).astype(np.int64)
                              if far else np.zeros(0, np.int64))
        self.outside_pmf = (np.concatenate([power[j] / total if total > 0 else
                                            np.full(kinds[j].count, 1 / self.count) for j in far])
                            if far else np.zeros(0))
        self.p_out = float(self.outside_pmf.sum())
        if len(self.outside_entry) > 1:
            self.outside_table = AliasTable(self.outside_pmf if self.p_out > 0
                                            else np.ones(len(self.outside_pmf)))
        #: P(select) of each entry outside the tree (0 for the others)
        self.far_pmf = np.zeros(self.count)
        self.far_pmf[self.outside_entry] = self.outside_pmf
        parts = [kinds[j].bounds() for j in near]
        bounds = LightBounds(*(np.concatenate(f, axis=-1) for f in zip(*parts)))
        if bounds.phi.sum() <= 0:        # every light is black: keep the sampler harmless
            bounds = bounds._replace(phi=np.ones_like(bounds.phi))
        self.tree = LightTree(bounds)
        #: the entry of each light of the tree, and the tree's light of each entry (−1: none)
        self.tree_entry = np.concatenate([entries[j] for j in near])
        self.tree_light = np.full(self.count, -1, np.int64)
        self.tree_light[self.tree_entry] = np.arange(len(self.tree_entry))
        #: α² of the lobe of each material (materials: the scene's BSDF descriptions), if
        #: some material has a lobe (else None: no lobe term anywhere)
        a2 = np.array([lobe_alpha2(m) for m in materials], np.float32)
        self.lobe_a2 = a2 if (a2 < NO_LOBE).any() else None

    def lobe(self, d, ns, material):
        """The lobes (4, N) float32 of the shading points where rays d arrive, for the
        tree's importance (tree.lobe_term): the mirror direction r = d − 2 (d · ns) ns and
        α² of the material (NO_LOBE: none); None where there is no lobe term (no glossy
        surface among the points)."""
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

    def select(self, ctx, u1, u2):
        """u1 < P(outside): a light outside the tree, by power; else the tree's walk with u2."""
        p, lobe = ctx.p, ctx.lobe
        out = u1 < self.p_out
        first = len(self.outside_entry) > 0
        pick = np.full(p.shape[1], self.outside_entry[0] if first else 0, np.int64)
        select = np.full(p.shape[1], self.outside_pmf[0] if first else 0.0)
        if len(self.outside_entry) > 1:      # several lights outside the tree: by power
            far = np.flatnonzero(out)
            k = self.outside_table.sample(u1[far] / self.p_out, u2[far])
            pick[far] = np.take(self.outside_entry, k)
            select[far] = np.take(self.outside_pmf, k)
        ground = np.flatnonzero(~out)
        if len(ground) == 0:
            return pick, select
        if len(ground) < p.shape[1]:
            p, u2, lobe = p[:, ground], u2[ground], None if lobe is None else lobe[:, ground]
        t_pick, t_pmf = np.zeros(len(ground), np.int64), np.zeros(len(ground))
        for sel, lb in self.lobe_groups(lobe, len(ground)):
            t = self.tree.sample(vec.cols(p, sel), u2[sel], lb, ctx.depth >= WALK_DEPTH)
            t_pick[sel], t_pmf[sel] = t.light, t.pmf
        pick[ground] = np.take(self.tree_entry, t_pick)
        select[ground] = (1 - self.p_out) * t_pmf
        return pick, select

    def pmf(self, entry, ctx):
        """P(entry | ctx), computed as select() computed it: the share of the power of a
        light outside the tree, (1 − P(outside)) · the tree's pmf at ctx of one in it."""
        light = np.take(self.tree_light, entry)
        far = light < 0
        if far.all():
            return np.take(self.far_pmf, entry)
        pmf = np.zeros(len(light))
        for sel, lb in self.lobe_groups(ctx.lobe, len(light)):
            pmf[sel] = self.tree.pmf(light[sel], vec.cols(ctx.p, sel), lb, ctx.depth >= WALK_DEPTH)
        pmf = (1 - self.p_out) * pmf
        return np.where(far, np.take(self.far_pmf, entry), pmf) if far.any() else pmf


#: the policies by name (Settings.light_selection)
POLICIES = {"uniform": UniformSelection, "power": PowerSelection, "tree": TreeSelection}


def make_selection(policy: str, kinds, materials=()) -> LightSelection:
    """The policy over the lights of kinds; 'tree' where some light has a place in the tree
    (else by power, as the tree would pick the lights outside it)."""
    if policy not in POLICIES:
        raise ValueError(f"unknown light selection {policy!r}")
    if policy == "tree":
        if any(not k.infinite for k in kinds):
            return TreeSelection(kinds, materials)
        policy = "power"
    return POLICIES[policy](kinds)
