"""Choosing which light to sample (the many-light problem): P(light | x), one policy a class.

A policy numbers the lights of the light sampler's kinds one after another (its entries)
and gives, as pbrt-v4's light samplers do,

    select(ctx, u1, u2)   the entry picked at each shading point and its probability
    pmf(entry, ctx)       P(entry | ctx) of given entries, as select() would have picked them

  UniformSelection   every emitter alike, a mesh's triangles by their share of its area
  PowerSelection     in proportion to power Φ (every light black: uniform)
  TreeSelection      by importance at the shading point: the light tree (tree.py), the
                     lights infinitely far by the irradiance they can bring there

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
from .tree import (ANY_SIDE, BOTH_SIDES, NO_LOBE, LightBounds, LightTree, bounding_cone,
                   lobe_alpha2, lobe_term, receiver_sides, receiver_term)

#: the vertices of a path (0: where the camera ray lands) whose light the tree's full walk
#: picks; at deeper ones, whose light is a smaller part of the image, the walk stops at the
#: cut and picks among its node's lights by power (tree.sample coarse): one level, not ⌈log₂ n⌉
WALK_DEPTH = 2
#: a scene of at most this many lights (the tree's and those outside it) has no walk to
#: save: each of its emitters is weighed at once (FewLights), and a lamp's triangles share
#: its box. At the deep vertices (WALK_DEPTH on) it picks uniformly, which costs nothing: a
#: deep vertex's light is a small part of the image, and the few lights' importance there
#: costs about as much time as it saves noise (bench/light_selection.md)
FEW_LIGHTS = 8


class LightContext(NamedTuple):
    """What light selection knows of the shading points: p (3, N), the shading normal n
    (3, N), the lobe (4, N) float32 of a glossy surface for the light tree (TreeSelection.lobe;
    None: no lobe term), the depth of the vertex (WALK_DEPTH) and the receiver (4, N)
    float32 of the tree's cosine term (TreeSelection.receiver; None: no such term)."""
    p: np.ndarray
    n: np.ndarray | None
    lobe: np.ndarray | None
    depth: int
    receiver: np.ndarray | None = None

    def cols(self, sel) -> "LightContext":
        """The context of the points sel (an index array, or a slice)."""
        if isinstance(sel, slice) and sel == slice(None):
            return self
        return LightContext(vec.cols(self.p, sel), None if self.n is None else vec.cols(self.n, sel),
                            None if self.lobe is None else vec.cols(self.lobe, sel), self.depth,
                            None if self.receiver is None else vec.cols(self.receiver, sel))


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

    def weighs_at(self, depth) -> bool:
        """Whether P(light | ctx) at vertices of that depth weighs the surface (lobe(),
        receiver()): what the context need not carry where it does not."""
        return self.weighs_context

    def lobe(self, d, ns, material):
        """What the context carries of the surface for this policy: None (see TreeSelection)."""
        return None

    def receiver(self, d, ns, material):
        """What the context carries of the surface's cosine for this policy: None."""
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
    """P(light | x) by importance at x: the light tree's (tree.py) for the lights in it, and
    for those infinitely far (Light.infinite: the sky, directional lights), which have no
    place in its boxes, the irradiance they can bring to x (far_importance), in the same
    units (W/m²). The first choice of the walk is among the tree's cut and these lights:

        P(far light k | x) = imp_k(x) / (Σ_cut imp(x) + Σ_far imp(x)),

    and the tree's lights share the rest by its walk. At glossy surfaces (rough conductors)
    the importance also weighs how much of the surface's microfacet lobe each node can fill
    (tree.lobe_term), and at every surface whose BSDF only reflects or transmits, the most
    of its cosine that the node's directions can have (tree.receiver_term): the lobe and the
    receiver of a shading point (lobe(), receiver()) go with its context, and are kept with
    the path for the pmf of the light its BSDF-sampled ray hits.

    A scene of few lights (FEW_LIGHTS) weighs its emitters at once, without the walk
    (FewLights). The tree's pmf of a BSDF-sampled hit is taken at the ray's origin, which lies within the
    spawn offset (2⁻¹⁹ of the scene's scale) of the shading point that light sampling used,
    as the sphere lights' cone pdf already is. From the third vertex of a path on
    (WALK_DEPTH) the walk stops at its cut: a deep vertex's light is a small part of the
    image, and the full walk would cost there what it costs at the first; in a scene of few
    lights (FEW_LIGHTS), which has no walk below its cut to save, the deep vertices pick
    uniformly. The pmf of a BSDF hit uses the policy of the vertex the ray left."""
    weighs_context = True

    def __init__(self, kinds, materials=()):
        super().__init__(kinds)
        start = np.cumsum([0] + self.counts)
        entries = [start[j] + np.arange(k.count) for j, k in enumerate(kinds)]
        far = [j for j, k in enumerate(kinds) if k.infinite]
        near = [j for j, k in enumerate(kinds) if not k.infinite]
        # the lights outside the tree: their entries and what far_importance weighs of them
        self.outside_entry = (np.concatenate([entries[j] for j in far]).astype(np.int64)
                              if far else np.zeros(0, np.int64))
        fb = [kinds[j].far_bounds() for j in far]
        self.far_E = np.concatenate([b.E for b in fb]) if fb else np.zeros(0)
        self.far_wi = np.concatenate([b.wi if b.wi is not None else np.full((3, len(b.E)), np.nan)
                                      for b in fb], axis=1) if fb else np.zeros((3, 0))
        self.far_p = np.concatenate([b.p_mean if b.p_mean is not None else np.full(len(b.E), np.inf)
                                     for b in fb]) if fb else np.zeros(0)
        self.tree = None
        n_tree = 0
        if near:
            parts = [kinds[j].bounds() for j in near]
            bounds = LightBounds(*(np.concatenate(f, axis=-1) for f in zip(*parts)))
            if bounds.intensity.sum() <= 0:     # every light black: keep the sampler harmless
                bounds = bounds._replace(intensity=np.ones_like(bounds.intensity))
            self.tree = LightTree(bounds)
            n_tree = len(bounds.intensity)
        #: the entry of each light of the walk (the tree's, then those outside), and the
        #: walk's light of each entry
        self.walk_entry = np.concatenate([entries[j] for j in near] + [self.outside_entry]
                                         ).astype(np.int64)
        self.walk_light = np.empty(self.count, np.int64)
        self.walk_light[self.walk_entry] = np.arange(len(self.walk_entry))
        self.n_tree = n_tree
        #: α² of the lobe of each material (materials: the scene's BSDF descriptions), if
        #: some material has a lobe (else None: no lobe term anywhere); the sides each
        #: material takes light from (tree.receiver_sides)
        a2 = np.array([lobe_alpha2(m) for m in materials], np.float32)
        self.lobe_a2 = a2 if (a2 < NO_LOBE).any() else None
        self.sides = np.array([receiver_sides(m) for m in materials] or [ANY_SIDE], np.float32)
        #: the policy of the deep vertices of a scene of few lights (FEW_LIGHTS), or None
        self.deep = UniformSelection(kinds) if self.count <= FEW_LIGHTS else None
        #: a scene of few lights weighs each emitter at once, without the walk (FewLights)
        self.few = None
        if self.count <= FEW_LIGHTS:
            group = np.concatenate([k.emitter * len(kinds) + j for j, k in enumerate(kinds)
                                    if not k.infinite] or [np.zeros(0, np.int64)])
            self.few = FewLights(bounds if near else None, group, len(self.outside_entry),
                                 self.walk_entry)

    def weighs_at(self, depth) -> bool:
        """The deep vertices of a scene of few lights pick uniformly: no lobe, no receiver."""
        return self.deep is None or depth < WALK_DEPTH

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

    def receiver(self, d, ns, material):
        """The receivers (4, N) float32 of the shading points where rays d arrive, for the
        tree's cosine term (tree.receiver_term): the normal ns turned to the side the ray
        came from, and the sides the material takes light from."""
        if ns is None or len(self.sides) == 0 or (self.sides == ANY_SIDE).all():
            return None
        recv = np.empty((4, ns.shape[1]), np.float32)
        recv[:3] = ns * np.where(vec.dot(d, ns) > 0, -1, 1)
        recv[3] = np.take(self.sides, material)
        return recv

    def far_importance(self, n, lobe, recv):
        """imp (F, n) float32 of the lights outside the tree at n points: a
        directional light's E · cos θ'n · g toward it (θb = 0: the bounds are exact), the
        environment's L̄ · ∫ |cos θ| dω over the sides the receiver takes light from, the
        irradiance of a uniform sky (π for one side whatever the normal, 2π for both and
        where nothing is known). At a glossy lobe, whose g is relative to its peak D(0) =
        1 / πα², the sky's is scaled to the lobe's share of it, min(1, 4α²): what the lobe
        takes from a uniform sky, ∫ f cos dω ≤ 1, against f at the peak, D(0) / 4 (at normal
        view). None: no such lights."""
        if len(self.far_E) == 0:
            return None
        imp = np.empty((len(self.far_E), n), np.float32)
        one, zero, no = np.float32(1), np.float32(0), np.zeros(n, bool)
        for k, (E, wi, p_l) in enumerate(zip(self.far_E, self.far_wi.T, self.far_p)):
            if np.isnan(wi[0]):                          # the environment
                if recv is None:
                    imp[k] = E * 2 * np.pi
                else:
                    reflects = (recv[3] != ANY_SIDE) & (recv[3] != BOTH_SIDES)
                    imp[k] = E * np.pi * np.where(reflects, 1, 2)
                if lobe is not None:          # a glossy lobe takes a sky's light from πα²·4
                    imp[k] *= np.minimum(4 * lobe[3], 1)
                imp[k] *= mis_share(p_l, lobe)
                continue
            to_p = tuple(np.float32(-c) for c in wi)      # p − "centre": against wi
            term = np.full(n, E, np.float32)
            if recv is not None:
                term *= receiver_term(recv, to_p, one, zero, one, no)
            if lobe is not None:
                term *= lobe_term(lobe, to_p, one, zero, one, no)
            imp[k] = term
        return imp

    def groups(self, ctx, n):
        """The points (index arrays, or a slice for all n) with a lobe and those without,
        each with its lobes, receivers and the far lights' importance (None: no such term,
        whose cost the tree then saves)."""
        lobe, recv = ctx.lobe, ctx.receiver
        parts = [(slice(None), lobe)]
        if lobe is not None:
            glossy = lobe[3] < NO_LOBE
            idx = np.flatnonzero(glossy)
            if len(idx) < n:
                rest = np.flatnonzero(~glossy)
                parts = (([(idx, np.take(lobe, idx, 1))] if len(idx) else [])
                         + ([(rest, None)] if len(rest) else []))
        out = []
        for sel, lb in parts:
            rc = None if recv is None else vec.cols(recv, sel)
            m = n if isinstance(sel, slice) else len(sel)
            out.append((sel, lb, rc, self.far_importance(m, lb, rc)))
        return out

    def select(self, ctx, u1, u2):
        """The walk of the tree (with the lights outside in its first choice) with u1."""
        if self.deep is not None and ctx.depth >= WALK_DEPTH:
            return self.deep.select(ctx, u1, u2)
        if self.few is not None:
            far = self.far_importance(ctx.p.shape[1], ctx.lobe, ctx.receiver)
            return self.few.select(ctx, far, u1, u2)
        n = ctx.p.shape[1]
        pick, select = np.zeros(n, np.int64), np.zeros(n)
        for sel, lb, rc, far in self.groups(ctx, n):
            p, u = vec.cols(ctx.p, sel), u1[sel]
            if self.tree is None:
                light, pmf = choose(far, u)
            else:
                t = self.tree.sample(p, u, lb, ctx.depth >= WALK_DEPTH, rc, far)
                light, pmf = t.light, t.pmf
            pick[sel], select[sel] = np.take(self.walk_entry, light), pmf
        return pick, select

    def pmf(self, entry, ctx):
        """P(entry | ctx), computed as select() computed it."""
        if self.deep is not None and ctx.depth >= WALK_DEPTH:
            return self.deep.pmf(entry, ctx)
        if self.few is not None:
            far = self.far_importance(len(entry), ctx.lobe, ctx.receiver)
            return self.few.pmf(np.take(self.walk_light, entry), ctx, far)
        light = np.take(self.walk_light, entry)
        pmf = np.zeros(len(light))
        for sel, lb, rc, far in self.groups(ctx, len(light)):
            if self.tree is None:
                pmf[sel] = share(far, light[sel])
            else:
                pmf[sel] = self.tree.pmf(light[sel], vec.cols(ctx.p, sel), lb,
                                         ctx.depth >= WALK_DEPTH, rc, far)
        return pmf


class FewLights:
    """The tree's importance in a scene of few lights (FEW_LIGHTS), without its walk: each
    emitter (the lights of one emitter, a lamp's triangles, in one box) and each light
    outside the tree weighed at once at every point, one choice among them with u1 in
    proportion to imp (the tree's cut, tree.choose_in_cut, of the emitters' bounds), then
    the emitter's light by its share of the emitter's intensity with u2 (a lamp's
    triangles by area):

        P(light | x) = imp_e(x) / Σ imp(x) · I_light / I_e.

    bounds: the tree's lights (None: none), group: the emitter of each, n_far: the lights
    outside, walk_entry: the entry of each light (the tree's, then those outside)."""

    def __init__(self, bounds, group, n_far, walk_entry):
        n_tree = 0 if bounds is None else len(bounds.intensity)
        rows = np.zeros(n_tree + n_far, np.int64)          # each light's row of the choice
        share = np.ones(n_tree + n_far)
        self.emitters = None
        k = 0
        if n_tree:
            ids, item = np.unique(group, return_inverse=True)
            lo = np.stack([bounds.lo[:, item == e].min(axis=1) for e in range(len(ids))], 1)
            hi = np.stack([bounds.hi[:, item == e].max(axis=1) for e in range(len(ids))], 1)
            I = np.bincount(item, weights=bounds.intensity, minlength=len(ids))
            cones = [bounding_cone(bounds.w[:, item == e], bounds.cos_o[item == e],
                                   bounds.intensity[item == e]) for e in range(len(ids))]
            cos_e = np.array([bounds.cos_e[item == e].min() for e in range(len(ids))])
            self.emitters = LightTree(LightBounds(lo, hi, I, np.stack([c[0] for c in cones], 1),
                                                  np.array([c[1] for c in cones]), cos_e))
            k = len(self.emitters.cut)
            row_of_item = np.empty(len(ids), np.int64)
            row_of_item[self.emitters.light[self.emitters.cut]] = np.arange(k)
            rows[:n_tree] = row_of_item[item]
            share[:n_tree] = bounds.intensity / np.where(I > 0, I, 1)[item]
            share[:n_tree] = np.where(I[item] > 0, share[:n_tree], 1 / np.bincount(item)[item])
        rows[n_tree:] = k + np.arange(n_far)
        self.rows, self.share = rows, share
        # the second choice: key row + (the running share within the row), one per light
        order = np.argsort(rows, kind="stable")
        run = np.cumsum(share[order])
        first = np.searchsorted(rows[order], rows[order])
        self.key = rows[order] + run - np.concatenate([[0], run])[first]
        last = np.r_[rows[order][1:] != rows[order][:-1], True]
        self.key[last] = rows[order][last] + 1
        self.entry_by_key = np.asarray(walk_entry, np.int64)[order]
        self.share_by_key = share[order]
        self.n_rows = k + n_far

    def importance(self, ctx, far):
        """imp (rows, N) of the emitters and the lights outside at the points of ctx."""
        if self.emitters is None:
            return far
        imp, _ = self.emitters.choose_in_cut(np.asarray(ctx.p, np.float32), ctx.lobe,
                                             ctx.receiver, far)
        return imp

    def select(self, ctx, far, u1, u2):
        imp = self.importance(ctx, far)
        cdf = np.cumsum(imp, axis=0, dtype=np.float64)
        total = cdf[-1]
        j = (cdf[:-1] <= u1 * total).sum(axis=0)
        key = np.searchsorted(self.key, j + np.minimum(u2, ONE_MINUS), side="right")
        key = np.minimum(key, len(self.key) - 1)
        ij = np.take_along_axis(imp, j[None], 0)[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            pmf = np.where(total > 0, ij / total, 0) * np.take(self.share_by_key, key)
        return np.take(self.entry_by_key, key), pmf

    def pmf(self, light, ctx, far):
        imp = self.importance(ctx, far)
        total = imp.sum(axis=0, dtype=np.float64)
        ij = np.take_along_axis(imp, np.take(self.rows, light)[None], 0)[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(total > 0, ij / total, 0) * np.take(self.share, light)


ONE_MINUS = 1 - 2 ** -40       # the largest u2 the second choice takes (j + u2 < j + 1)

#: ∫ p² dω of cosine sampling, (1/π²) ∫ cos² dω = 2 / 3π: the mean density of a diffuse
#: surface's BSDF samples at themselves
P_COSINE = 2 / (3 * np.pi)


def bsdf_density(lobe):
    """p̄_b, the mean density of the BSDF's samples at themselves (1/sr): cosine sampling's
    2 / 3π, or at a glossy lobe of GGX's α² (normal view), ∫ p² dω = (α⁴ + α² + 1) / 12πα²
    with p = D / 4 (the larger of the two)."""
    if lobe is None:
        return np.float32(P_COSINE)
    a2 = lobe[3]
    return np.maximum((a2 * a2 + a2 + 1) / (12 * np.pi * a2), np.float32(P_COSINE))


def mis_share(p_l, lobe):
    """q = p̄_l / (p̄_l + p̄_b): the share of the light's own samples in the balance
    heuristic against the BSDF's (mis.py, at their mean densities). A sky that BSDF sampling
    finds as well as light sampling does (p̄_l = 1 / 4π against a diffuse surface's 2 / 3π:
    q = 0.27) needs fewer light samples than its irradiance asks for, as MIS gives most of
    its light to the BSDF's samples; a sun in an image (p̄_l large) keeps q near 1. (Any q
    > 0 keeps the estimator unbiased: it only moves samples between lights.)"""
    if not np.isfinite(p_l):
        return np.float32(1)
    p_b = bsdf_density(lobe)
    return (np.float32(p_l) / (np.float32(p_l) + p_b)).astype(np.float32)


def choose(imp, u):
    """Row j of imp (F, N) with probability imp_j / Σ imp for each point, from u, and that
    probability (0 where every row is 0)."""
    cdf = np.cumsum(imp, axis=0, dtype=np.float64)
    total = cdf[-1]
    j = (cdf[:-1] <= u * total).sum(axis=0)
    return j, share(imp, j)


def share(imp, j):
    """imp_j / Σ imp of rows j (N,) of imp (F, N) (0 where every row is 0)."""
    total = imp.sum(axis=0, dtype=np.float64)
    ij = np.take_along_axis(imp, j[None], 0)[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(total > 0, ij / total, 0)


#: the policies by name (Settings.light_selection)
POLICIES = {"uniform": UniformSelection, "power": PowerSelection, "tree": TreeSelection}


def make_selection(policy: str, kinds, materials=()) -> LightSelection:
    """The policy over the lights of kinds."""
    if policy not in POLICIES:
        raise ValueError(f"unknown light selection {policy!r}")
    if policy == "tree":
        return TreeSelection(kinds, materials)
    return POLICIES[policy](kinds)
