"""Light selection by importance at the shading point: a light BVH (Conty Estevez & Kulla
2018, "Importance Sampling of Many Lights with Adaptive Tree Splitting"; pbrt-v4's
BVHLightSampler and LightBounds::Importance).

Power alone ignores where the shading point is: a large dim light far away gets as many
samples as its power asks for, though it adds little here. The tree bounds groups of lights
by their intensity I (the most W/sr any of them sends any way: L·A for a triangle, L·πr² for
a sphere, I for a point or a spot), a box around them and a cone of the directions they emit
into, and walks from the root to one light; at each node it goes left or right in
proportion to the importance of each child at the shading point p with normal n,

    imp(p) = I · cos θ' / d² · cos θ'n · g,    θ' = max(0, θw − θo − θb),  0 if θ' ≥ θe,
                                                θ'n = max(0, θn − θb),

a bound of the irradiance the node's lights can bring to p (W/m²; the kinds infinitely far
are weighed in the same units, lights/selection.py): d the distance from p to the box's
centre (no less than half its diagonal), θw the angle between the cone's axis and the
direction to p, θo the cone's spread, θb the half-angle the box subtends from p, θe how far
past θo the lights still emit (π/2 for surfaces that emit by cosθ; a spot's cutoff beyond its
beam: its falloff). The receiver's terms (receiver_term, lobe_term): θn the angle between n
(turned to the side the ray came from) and the direction to the box, cos θ'n ≥ 0 for a
surface that only reflects (diffuse, plastics, conductors), |cos| of the nearer of n and −n
for one that transmits (rough glass), 1 where nothing is known; g the GGX lobe of a rough
conductor around its mirror direction. The bounds are conservative: a light that can light
p (f · cos θ > 0 there) never has imp = 0. The walk starts with one choice among the nodes
of a cut three levels down (up to 8 nodes, the same for every shading point; the lights
themselves in a tree of up to 8), and the lights outside the tree whose importance the
caller gives (`extra`), in proportion to their importance: the top of the tree, where the
boxes are largest and the bounds loosest, is one choice, not three. The probability of a
light is its cut node's share of that choice's importance times the branch probabilities on
its path below, so pdf(light | p) is exact and is recomputed the same way for the lights
that BSDF-sampled rays hit (the MIS weight). Below a twig (a node of two lights, as a rule
the two triangles of one small lamp) the branch is by intensity. A coarse walk (what deep
vertices of a path use, lights/__init__.py) stops at the cut and picks among its node's
lights by intensity: pdf = the node's share of the cut's importance · I / I_node.
Orientation cones: an emitting triangle emits into the hemisphere of its normal (θo = 0,
θe = π/2); spheres and point lights into every direction (θo = π).

Both walks are vectorised over the wave: each level of the tree is one numpy step for every
path at once, both children's importance in one batch, the cone's term only where a node has
one (spheres and points have none: imp = I / d² · cos θ'n · g), and a path leaves the walk's
arrays once it reaches its light; the cut's importance needs no gathers at all; BLOCK paths
walk at a time, so that a level's arrays stay in the cache. The importance is float32 and
without trigonometry (cos and sin of sums and differences of angles by the addition
formulas, as pbrt-v4 does). The tree is split at the median light along the widest axis of
the lights' centres, so its depth is ⌈log₂ n⌉ and a sample costs O(log n).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .. import vec

TINY = np.float32(1e-30)
CUT_DEPTH = 3          # the walk starts with one choice among the (up to 8) nodes this deep
ONE_MINUS = np.float32(1 - 2 ** -24)     # the float32 below 1
BLOCK = 16384          # paths per walk: the arrays of one level then stay in the CPU's cache


class LightBounds(NamedTuple):
    """What the tree knows of each light (n lights): a box, its power, its emission cone."""
    lo: np.ndarray        # (3, n) box corners
    hi: np.ndarray
    intensity: np.ndarray # (n,) I, the most radiant intensity the light sends any way (W/sr)
    w: np.ndarray         # (3, n) unit axis of the cone of emission directions
    cos_o: np.ndarray     # (n,) cos θo, the cone's spread (−1: every direction)
    cos_e: np.ndarray     # (n,) cos θe, how far beyond θo light still leaves (0: π/2)

    @classmethod
    def omnidirectional(cls, lo, hi, intensity) -> "LightBounds":
        """Lights that emit into every direction (θo = π): spheres and points."""
        n = len(intensity)
        return cls(lo, hi, intensity, np.tile([[0.0], [0.0], [1.0]], (1, n)), -np.ones(n), np.zeros(n))


class FarBounds(NamedTuple):
    """What the tree's first choice weighs of the lights infinitely far (n of them), which
    have no place in its boxes: the irradiance E each brings to a surface facing it, from
    the direction wi (3, n) (directional lights), or, where wi is None, their mean radiance
    L̄ over the sphere of directions (the environment), in E; and p̄, the mean density of
    the light's own sampling at its samples, ∫ p(ω)² dω (1/sr: 1 / 4π for a uniform sky),
    which tells how much of the light BSDF sampling finds as well (None: a delta direction,
    which no BSDF-sampled ray finds)."""
    E: np.ndarray         # (n,)
    wi: np.ndarray | None
    p_mean: np.ndarray | None = None


class TreeSample(NamedTuple):
    light: np.ndarray     # (N,) int: the light picked (its index in the bounds given)
    pmf: np.ndarray       # (N,) float64: the probability of having picked it at p (0: none)
    levels: int           # how many levels the walk took (its numpy steps)


def bounding_cone(w, cos_o, intensity):
    """A cone (axis, cos of its spread) holding the cones (w, θo) of a set of lights: the axis
    is their intensity-weighted mean direction, the spread the widest angle from it plus θo."""
    lit = intensity > 0
    if not lit.any():
        lit = np.ones(len(intensity), bool)
    w, cos_o = w[:, lit], cos_o[lit]
    axis = (w * np.where(intensity[lit] > 0, intensity[lit], 1)).sum(axis=1)
    norm = np.linalg.norm(axis)
    if norm < 1e-9 or (cos_o <= -1).any():
        return np.array([0.0, 0.0, 1.0]), -1.0
    axis = axis / norm
    spread = np.arccos(np.clip(axis @ w, -1, 1)) + np.arccos(np.clip(cos_o, -1, 1))
    return axis, float(np.cos(min(spread.max(), np.pi)))


class LightTree:
    """A binary tree over n lights; node 0 is the root, leaves hold one light each."""

    def __init__(self, b: LightBounds):
        n = len(b.intensity)
        if n == 0:
            raise ValueError("a light tree needs at least one light")
        size = 2 * n - 1
        self.lo, self.hi = np.zeros((3, size)), np.zeros((3, size))
        self.intensity, self.w = np.zeros(size), np.zeros((3, size))
        self.cos_o, self.cos_e = np.zeros(size), np.zeros(size)
        self.left = np.full(size, -1, np.int64)
        self.right = np.full(size, -1, np.int64)
        self.light = np.full(size, -1, np.int64)       # the light of a leaf
        centre = (b.lo + b.hi) / 2
        self.next = 0
        self.parent = np.full(size, -1, np.int64)
        self.build(b, centre, np.arange(n))
        # each light's path from the root: the interior nodes it passes and the side it takes
        self.leaf_of = np.empty(n, np.int64)
        self.leaf_of[self.light[self.light >= 0]] = np.flatnonzero(self.light >= 0)
        depth_of = np.zeros(size, np.int64)
        for node in range(1, size):               # parents are made before their children
            depth_of[node] = depth_of[self.parent[node]] + 1
        self.depth = int(depth_of.max())
        self.trail = np.full((n, max(self.depth, 1)), -1, np.int64)
        self.went_right = np.zeros((n, max(self.depth, 1)), bool)
        for j in range(n):
            node, d = self.leaf_of[j], depth_of[self.leaf_of[j]]
            while node != 0:
                up = self.parent[node]
                d -= 1
                self.trail[j, d], self.went_right[j, d] = up, self.right[up] == node
                node = up
        # the cut: every node at depth k and every leaf above it (at most 2^k nodes, all the
        # lights of a small tree), and each light's node in it
        k = self.cut_depth = min(CUT_DEPTH, self.depth)
        leaf_depth = depth_of[self.leaf_of]
        self.cut = np.flatnonzero((depth_of == k) | ((depth_of < k) & (self.light >= 0)))
        on_path = np.where(leaf_depth <= k, self.leaf_of, self.trail[:, min(k, self.trail.shape[1] - 1)])
        self.cut_of = np.searchsorted(self.cut, on_path)
        self.pack()

    def build(self, b, centre, ids):
        """Make the node of lights `ids` and, below it, their subtree; returns its index."""
        node = self.next
        self.next += 1
        if len(ids) == 1:
            i = ids[0]
            self.lo[:, node], self.hi[:, node] = b.lo[:, i], b.hi[:, i]
            self.intensity[node], self.w[:, node] = b.intensity[i], b.w[:, i]
            self.cos_o[node], self.cos_e[node] = b.cos_o[i], b.cos_e[i]
            self.light[node] = i
            return node
        order, half = self.split(centre, ids)
        l = self.build(b, centre, order[:half])
        r = self.build(b, centre, order[half:])
        self.left[node], self.right[node] = l, r
        self.parent[l] = self.parent[r] = node
        self.lo[:, node], self.hi[:, node] = b.lo[:, ids].min(axis=1), b.hi[:, ids].max(axis=1)
        self.intensity[node] = self.intensity[l] + self.intensity[r]
        self.w[:, node], self.cos_o[node] = bounding_cone(b.w[:, ids], b.cos_o[ids], b.intensity[ids])
        self.cos_e[node] = b.cos_e[ids].min()
        return node

    @staticmethod
    def split(centre, ids):
        """The lights sorted along the widest axis of their centres, and where the halves
        part: the median, which keeps the depth at ⌈log₂ n⌉."""
        c = centre[:, ids]
        axis = int(np.argmax(c.max(axis=1) - c.min(axis=1)))
        return ids[np.argsort(c[axis], kind="stable")], len(ids) // 2

    # -- the importance of nodes at shading points ------------------------------------------
    def pack(self):
        """What importance() reads of each node, one column per node of one table (one
        gather): `near`, its first 5 rows, box centre, I and the squared half diagonal; then
        the cone's 6 rows, axis, cos θo, sin θo and cos θe, read if some node is aimed (its
        lights do not all emit every way). `kids`: the two children of each node. The cut's
        columns once more, as (5, K, 1) and (6, A, 1) arrays that broadcast over the paths
        (A: the cut's aimed nodes)."""
        c = (self.lo + self.hi) / 2
        r2 = vec.dot(self.hi - c, self.hi - c)
        sin_o = np.sqrt(np.maximum(1 - self.cos_o ** 2, 0))
        # float32, the precision of the shading points: the walk is twice as fast as in float64
        #: the scale of the table's intensities (the root's I = 1): importance() · unit is
        #: the importance in the units of the scene (W/m²: what the lights outside are given in)
        self.unit = max(float(self.intensity[0]), 1e-300)
        rel = self.intensity / self.unit
        self.table = np.concatenate([c, rel[None], r2[None], self.w, self.cos_o[None],
                                     sin_o[None], self.cos_e[None]]).astype(np.float32)
        self.near = self.table[:5]
        # the same, one row per node: a gather of whole rows is several times faster
        self.rows = np.ascontiguousarray((self.table if self.any_aimed_of() else self.near).T)
        self.kids = np.stack((self.left, self.right))
        # twigs, the nodes of two lights: their branch is by power alone (fixed), the lights
        # of one small emitter as a rule (a lamp's two triangles), which no bound tells apart
        self.twig = np.zeros(len(self.left), bool)
        inner = np.flatnonzero(self.left >= 0)
        self.twig[inner] = (self.light[self.left[inner]] >= 0) & (self.light[self.right[inner]] >= 0)
        self.fixed = np.zeros((2, len(self.left)), np.float32)
        t = np.flatnonzero(self.twig)
        both = self.intensity[self.left[t]] + self.intensity[self.right[t]]
        safe = np.where(both > 0, both, 1)
        self.fixed[0, t] = np.where(both > 0, self.intensity[self.left[t]] / safe, 0.5)
        self.fixed[1, t] = np.where(both > 0, self.intensity[self.right[t]] / safe, 0.5)
        self.cut_near = self.near[:, self.cut, None]
        aimed = np.flatnonzero(self.cos_o[self.cut] > -1)
        self.cut_cone = self.table[5:, self.cut[aimed], None] if len(aimed) else None
        # the cut's rows that have a cone (a slice for all: views, no copies)
        self.cut_aimed = slice(None) if len(aimed) == len(self.cut) else aimed
        self.any_aimed = bool((self.cos_o > -1).any())
        # the coarse choice below the cut: the lights of each cut node by power, one key per
        # light in (j, j + 1] for cut node j (the running share of its node's power)
        group = self.cut_of
        self.coarse_light = np.argsort(group, kind="stable")
        own = self.intensity[self.leaf_of]
        node_sum = np.bincount(group, weights=own, minlength=len(self.cut))
        self.coarse_share = own / np.where(node_sum > 0, node_sum, 1)[group]     # I / I_node
        g = group[self.coarse_light]
        first = np.searchsorted(g, np.arange(len(self.cut)))
        run = np.cumsum(self.coarse_share[self.coarse_light])
        self.coarse_key = g + run - np.concatenate([[0], run])[first][g]
        last = np.r_[g[1:] != g[:-1], True]
        self.coarse_key[last] = g[last] + 1                   # exactly the next node's start

    def any_aimed_of(self):
        """Whether some node has a cone (its lights do not all emit every way)."""
        return bool((self.cos_o > -1).any())

    def importance(self, node, p, lobe=None, recv=None):
        """imp(p) of the nodes (N,) or (2, N) at the points p (3, N) float32 (in units of
        the root's intensity); lobe: the receivers' lobes (lobe_term), recv: their normals
        (receiver_term), None: no such term."""
        shape = np.shape(node)
        flat = np.ravel(node)
        cols = np.take(self.rows, flat, axis=0).T
        cols = cols.reshape((len(cols),) + shape)
        return self.weigh(cols[:5], cols[5:] if self.any_aimed else None, slice(None), p, lobe, recv)

    def choose_in_cut(self, p, lobe=None, recv=None, extra=None):
        """The importance of the cut's nodes at every point p (K, N), no gathers (the same
        K nodes for every path; the cone's term only in the rows of the nodes that have
        one), then the rows of `extra` (F, N), the importance (W/m²) of lights outside the
        tree, and its running sum (K + F, N)."""
        imp = self.weigh(self.cut_near, self.cut_cone, self.cut_aimed, p, lobe, recv)
        if extra is not None:
            imp = np.concatenate([imp, np.asarray(extra, np.float32) / np.float32(self.unit)])
        return imp, np.cumsum(imp, axis=0)

    def weigh(self, near, cone, aimed, p, lobe, recv=None):
        """imp(p) of nodes given by their `near` columns (5, ...) at the points p. A node
        whose lights emit every way (θo = π: spheres, points) has cos θ' = 1, so
        imp = I / d² · cos θ'n · g; the cone's term is computed in the rows `aimed` (those of
        the cut whose nodes have a cone; all the nodes of a walk, of which `cone` holds the
        columns, or None)."""
        cx, cy, cz, intensity, r2 = near
        to_p = (p[0] - cx, p[1] - cy, p[2] - cz)
        # (in place where it saves a temporary: the speed of the walk is that of these lines)
        d2 = to_p[0] * to_p[0]
        d2 += to_p[1] * to_p[1]
        d2 += to_p[2] * to_p[2]
        np.maximum(d2, TINY, out=d2)
        imp = intensity / np.maximum(d2, r2)
        if cone is None and lobe is None and recv is None:
            return imp
        inv_d = np.sqrt(d2)
        np.divide(1, inv_d, out=inv_d)
        sin2_b = r2 / d2                          # sin²θb = r² / d²: the sphere around the box
        inside = sin2_b >= 1                      # p in that sphere: θb = π
        np.minimum(sin2_b, 1, out=sin2_b)
        cos_b = 1 - sin2_b
        sin_b = np.sqrt(sin2_b, out=sin2_b)
        np.sqrt(cos_b, out=cos_b)
        if cone is not None:
            a = aimed
            imp[a] *= cone_term(cone, [t[a] for t in to_p], inv_d[a], sin_b[a], cos_b[a], inside[a])
        if recv is not None:
            imp *= receiver_term(recv, to_p, inv_d, sin_b, cos_b, inside)
        if lobe is not None:
            imp *= lobe_term(lobe, to_p, inv_d, sin_b, cos_b, inside)
        return imp

    def branch(self, node, p, lobe=None, recv=None):
        """The children (2, N) of the interior nodes (N,), and the probabilities of going
        left and right for p (float32): both children's importance in one batch; at twigs
        the fixed probabilities by intensity (products with 0 and 1: exact)."""
        kids = np.take(self.kids, node, axis=1)
        twig = np.take(self.twig, node)
        if twig.all():
            fixed = np.take(self.fixed, node, axis=1)
            return kids, fixed[0], fixed[1]
        il, ir = self.importance(kids, p, lobe, recv)
        inv = 1 / np.maximum(il + ir, TINY)            # both 0: both probabilities 0
        p_left, p_right = il * inv, ir * inv
        if twig.any():
            fixed = np.take(self.fixed, node, axis=1)
            p_left = p_left * ~twig + fixed[0] * twig
            p_right = p_right * ~twig + fixed[1] * twig
        return kids, p_left, p_right

    # -- the two walks ------------------------------------------------------------------------
    def sample(self, p, u, lobe=None, coarse=False, recv=None, extra=None) -> TreeSample:
        """The walk (walk()) of every point p (3, N) with its uniform u, BLOCK points at a
        time; coarse: stop at the cut and pick among its node's lights by intensity."""
        if p.shape[1] <= BLOCK:
            return self.walk(p, u, lobe, coarse, recv, extra)
        parts = [self.walk(p[:, b:b + BLOCK], u[b:b + BLOCK], cols(lobe, b), coarse,
                           cols(recv, b), cols(extra, b))
                 for b in range(0, p.shape[1], BLOCK)]
        return TreeSample(np.concatenate([t.light for t in parts]),
                          np.concatenate([t.pmf for t in parts]), max(t.levels for t in parts))

    def walk(self, p, u, lobe=None, coarse=False, recv=None, extra=None) -> TreeSample:
        """Walk from the root to a light for each point p (3, N) with one uniform u: first one
        of the cut's nodes or of the lights outside (extra: their importance (F, N), or None)
        in proportion to its importance, then down the tree, left with probability P_left; u
        is rescaled to [0, 1) within each choice. A light outside is light n + f of the
        sample (n: the tree's lights). The walk carries only the paths still walking: a path
        that reaches its leaf (or a node no light below which can light p) leaves the
        arrays, once. lobe, recv: the receivers' lobes and normals (lobe_term,
        receiver_term) or None. coarse: after the cut, the light by its share of its cut
        node's intensity (coarse_key), a walk of one level."""
        count = p.shape[1]
        p = np.asarray(p, np.float32)
        u = np.array(u, np.float64)
        light = np.full(count, self.light[0] if self.left[0] < 0 else 0, np.int64)
        pmf = np.ones(count)
        if self.left[0] < 0 and extra is None:
            return TreeSample(light, pmf, 0)
        imp, cdf = self.choose_in_cut(p, lobe, recv, extra)
        total = cdf[-1]
        ut = u * total
        j = (cdf[:-1] <= ut).sum(axis=0)
        ij = np.take_along_axis(imp, j[None], 0)[0]
        below = np.where(j > 0, np.take_along_axis(cdf, np.maximum(j - 1, 0)[None], 0)[0], 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            path_pmf = pmf * np.where(total > 0, ij / total, 0)
            # below the cut u is float32, as the branch probabilities are
            u = np.minimum((ut - below) / ij, ONE_MINUS)
        dead = total <= 0                             # no light can light p
        k = len(self.cut)
        out = j >= k                                  # a light outside the tree
        n = len(self.leaf_of)
        if out.any():                                 # (cut node 0 stands in while they leave)
            light = np.where(out, n + j - k, light)
            pmf = np.where(out, path_pmf, pmf)        # (path_pmf is 0 where no light can)
            j = np.where(out, 0, j)
            dead = dead | out
        if coarse:
            key = np.minimum(np.searchsorted(self.coarse_key, j + u, side="right"),
                             len(self.coarse_key) - 1)
            inner = np.take(self.coarse_light, key)
            share = np.take(self.coarse_share, inner)
            return TreeSample(np.where(out, light, np.where(dead, 0, inner)),
                              np.where(out, pmf, np.where(dead, 0, path_pmf * share)), 1)
        u = u.astype(np.float32)
        node = np.take(self.cut, j)
        ar = np.arange(count)
        walking = None                  # None: every path of the wave, in its own arrays
        levels = 1
        while True:
            done = dead | (np.take(self.left, node) < 0)
            if done.any():
                end = np.flatnonzero(done)
                at = end if walking is None else walking[end]
                stop = dead[end] & ~out[end]          # the walk found no light (not outside)
                pmf[at] = np.where(stop, 0, np.where(out[end], pmf[at], path_pmf[end]))
                light[at] = np.where(stop, 0, np.where(out[end], light[at],
                                                       np.take(self.light, node[end])))
                go_on = np.flatnonzero(~done)
                if len(go_on) == 0:
                    return TreeSample(light, pmf, levels)
                walking = go_on if walking is None else walking[go_on]
                node, u, p, path_pmf = node[go_on], u[go_on], p[:, go_on], path_pmf[go_on]
                out = out[go_on]
                lobe = None if lobe is None else lobe[:, go_on]
                recv = None if recv is None else recv[:, go_on]
            levels += 1
            kids, p_left, p_right = self.branch(node, p, lobe, recv)
            go_left = u < p_left
            go_right = ~go_left
            # the side taken, by products with 0 and 1 (exact, and cheaper than np.where)
            p_taken = p_left * go_left + p_right * go_right
            path_pmf = path_pmf * p_taken
            with np.errstate(divide="ignore", invalid="ignore"):
                u = np.minimum((u - p_left * go_right) / p_taken, ONE_MINUS)
            node = np.take(kids.reshape(-1), ar[:len(node)] + len(node) * go_right)
            dead = p_taken <= 0                       # nothing below this node can light p

    def pmf(self, light, p, lobe=None, coarse=False, recv=None, extra=None):
        """The probability that sample() picks `light` (N,) at the points p (3, N), BLOCK
        points at a time (pmf_block)."""
        if len(light) <= BLOCK:
            return self.pmf_block(light, p, lobe, coarse, recv, extra)
        return np.concatenate([self.pmf_block(light[b:b + BLOCK], p[:, b:b + BLOCK],
                                              cols(lobe, b), coarse, cols(recv, b),
                                              cols(extra, b))
                               for b in range(0, len(light), BLOCK)])

    def pmf_block(self, light, p, lobe=None, coarse=False, recv=None, extra=None):
        """The probability that sample() picks `light` (N,) at the points p (3, N): its
        node's (or, for a light n + f outside the tree, its own) share of the first
        choice's importance times the branch probabilities below, computed as sample()
        computes them."""
        light = np.asarray(light, np.int64)
        p = np.asarray(p, np.float32)
        if self.left[0] < 0 and extra is None:
            return np.ones(len(light))
        imp, cdf = self.choose_in_cut(p, lobe, recv, extra)
        total = cdf[-1]
        n = len(self.leaf_of)
        out = light >= n
        inner = np.where(out, 0, light)               # (light 0 stands in for those outside)
        row = np.where(out, len(self.cut) + light - n, np.take(self.cut_of, inner))
        ij = np.take_along_axis(imp, row[None], 0)[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            pmf = np.ones(len(light)) * np.where(total > 0, ij / total, 0)
        if coarse:
            return np.where(out, pmf, pmf * np.take(self.coarse_share, inner))
        for level in range(self.cut_depth, self.depth):
            nodes = np.where(out, -1, self.trail[inner, level])
            if (nodes >= 0).all():                  # most levels: no gathers of the points
                _, p_left, p_right = self.branch(nodes, p, lobe, recv)
                right = self.went_right[inner, level]
                pmf *= p_left * ~right + p_right * right      # as sample() takes its side
                continue
            on = np.flatnonzero(nodes >= 0)
            if len(on) == 0:
                break
            _, p_left, p_right = self.branch(nodes[on], p[:, on], cols_of(lobe, on),
                                             cols_of(recv, on))
            right = self.went_right[inner[on], level]
            pmf[on] *= p_left * ~right + p_right * right
        return pmf


def cols(a, b):
    """The BLOCK columns of a (rows, N) array from column b (None stays None)."""
    return None if a is None else a[:, b:b + BLOCK]


def cols_of(a, idx):
    """The columns idx of a (rows, N) array (None stays None)."""
    return None if a is None else a[:, idx]


def cone_term(cone, to_p, inv_d, sin_b, cos_b, inside):
    """cos θ' (0 where θ' ≥ θe) of nodes with the `cone` columns (axis, cos θo, sin θo, cos θe)
    at the offsets to_p from their box centres (1 for the nodes that emit every way).

    cos θ' = cos max(0, θw − α), α = θo + θb, without the angles themselves: cos and sin of
    α by the sum formulas, and cos(θw − α) = cos θw cos α + sin θw sin α when θw > α (else
    θ' = 0). `inside`: p is in the sphere around the box (θb = π)."""
    wx, wy, wz, cos_o, sin_o, cos_e = cone
    cos_w = wx * to_p[0]
    cos_w += wy * to_p[1]
    cos_w += wz * to_p[2]
    cos_w *= inv_d
    sin_w = 1 - cos_w * cos_w                 # (cos θw may pass ±1 by a rounding: clamped)
    np.sqrt(np.maximum(sin_w, 0, out=sin_w), out=sin_w)
    cos_a = cos_o * cos_b - sin_o * sin_b
    sin_a = sin_o * cos_b + cos_o * sin_b
    # θw ≤ α, α > π, or p in the sphere: θ' = 0, cos θ' = 1
    within = (cos_w >= cos_a) | (sin_a < 0) | inside
    cos_t = cos_w * cos_a
    cos_t += sin_w * sin_a
    np.maximum(cos_t, within, out=cos_t)      # cos θ' (≤ 1 up to a rounding)
    cos_t *= cos_t > cos_e
    return cos_t


def receiver_term(recv, to_p, inv_d, sin_b, cos_b, inside):
    """cos θ'n, the most of the receiver's cosine a node's directions can have: the rows of
    `recv` (4, N) float32 are the normal n (turned to the side the ray came from) and the
    sides the surface takes light from (receiver_sides: ONE_SIDE the side of n, BOTH_SIDES,
    or ANY_SIDE and REFLECTS, of which the normal is not known: no term).

    θ'n = max(0, θn − θb), θn the angle between n and the direction to the box's centre
    (cos by the difference formula, as in cone_term); both sides: the larger of the bounds
    about n and about −n (|cos θ| at its most). pbrt-v4's LightBounds::Importance takes
    |cos θ'n| for every surface; a surface that only reflects gets 0 for a node wholly
    below it, whose light its BSDF would not reflect."""
    nx, ny, nz, sides = recv
    cos_n = nx * to_p[0]
    cos_n += ny * to_p[1]
    cos_n += nz * to_p[2]
    cos_n *= -inv_d
    np.clip(cos_n, -1, 1, out=cos_n)
    sin_n = 1 - cos_n * cos_n
    np.sqrt(sin_n, out=sin_n)
    sin_n *= sin_b
    # θn ≤ θb or p in the sphere: cos θ'n = 1 (cos(θn − θb) ≤ 1 otherwise: the larger)
    front = cos_n * cos_b
    front += sin_n
    np.maximum(front, (cos_n >= cos_b) | inside, out=front)
    np.maximum(front, (sides == ANY_SIDE) | (sides == REFLECTS), out=front)   # no term: 1
    both = sides == BOTH_SIDES
    if both.any():
        back = sin_n - cos_n * cos_b
        np.maximum(back, (-cos_n >= cos_b) | inside, out=back)
        np.maximum(front, back * both, out=front)
    return np.maximum(front, 0, out=front)


def lobe_term(lobe, to_p, inv_d, sin_b, cos_b, inside):
    """g, how much of a glossy receiver's lobe a node can fill: the rows of `lobe` (4, N)
    float32 are the mirror direction r of the view direction about the shading normal and
    α² of the receiver's microfacet roughness.

    θr = max(0, ∠(r, direction to the box's centre) − θb) is the least angle between r and
    the node's directions (cos θr by the difference formula, as in cone_term); a half vector
    at θh = θr / 2 from the normal reaches the node, and g is the GGX distribution there
    relative to its peak, D(θh) / D(0) = (α² / (α² cos²θh + sin²θh))², with cos²θh =
    (1 + cos θr) / 2, sin²θh = (1 − cos θr) / 2. g > 0 everywhere: every light keeps a
    chance; sample() and pmf() use the same g, so the pmf stays exact."""
    rx, ry, rz, a2 = lobe
    cos_r = np.minimum(np.maximum(-(rx * to_p[0] + ry * to_p[1] + rz * to_p[2]) * inv_d, -1), 1)
    sin_r = np.sqrt(1 - cos_r * cos_r)
    # θr ≤ θb or p in the sphere: cos θr = 1
    c = np.minimum(np.maximum(cos_r * cos_b + sin_r * sin_b, (cos_r >= cos_b) | inside), 1)
    g = (a2 + a2) / ((1 + a2) - c * (1 - a2))
    return g * g


#: lobe_alpha2 of a material without a lobe term
NO_LOBE = 1.0


def lobe_alpha2(desc) -> float:
    """α² of the lobe that lobe_term gives a material (a BSDF description): a rough
    conductor's roughness (the larger of an anisotropic pair; Beckmann's α · √2, whose peak
    the GGX shape then covers); the wider of a two-sided material's sides; NO_LOBE for
    every other material, whose light may come from anywhere above (or below) it."""
    if desc is None:
        return NO_LOBE
    if desc.type == "twosided":
        return max(lobe_alpha2(m) for m in desc.nested)
    if desc.type != "roughconductor":
        return NO_LOBE
    alpha = max(desc.params["alpha"], desc.params.get("alpha_v") or 0)
    if desc.params.get("distribution", "ggx") == "beckmann":      # Mitsuba's default: GGX
        alpha *= np.sqrt(2)
    return float(min(max(alpha, 1e-3), 0.999) ** 2)


#: receiver_sides: a surface that takes light from the side of its normal (ONE_SIDE), from
#: both (BOTH_SIDES), one that only reflects but about a normal the context does not hold
#: (REFLECTS: normal and bump maps over such a BSDF), and one of which nothing is known
#: (ANY_SIDE); the last two have no cosine term
ANY_SIDE, ONE_SIDE, BOTH_SIDES, REFLECTS = 0, 1, 2, 3
REFLECTORS = ("diffuse", "plastic", "roughplastic", "roughconductor", "conductor")
TRANSMITTERS = ("roughdielectric", "dielectric", "thindielectric")


def receiver_sides(desc) -> int:
    """The sides a material (a BSDF description) takes light from, for receiver_term and
    the sky's importance: ONE_SIDE for those that only reflect (on the side the ray came
    from: a two-sided one's too, and a blend of such), BOTH_SIDES for glass (and blends
    with it), REFLECTS for a normal or bump map over a reflector, ANY_SIDE for the rest
    (masks): no receiver term, which is always safe."""
    if desc is None:
        return ANY_SIDE
    if desc.type in REFLECTORS:
        return ONE_SIDE
    if desc.type in TRANSMITTERS:
        return BOTH_SIDES
    nested = {receiver_sides(m) for m in desc.nested}
    if desc.type in ("twosided", "blendbsdf") and nested and ANY_SIDE not in nested:
        if REFLECTS in nested:
            return REFLECTS if nested <= {ONE_SIDE, REFLECTS} else ANY_SIDE
        return BOTH_SIDES if BOTH_SIDES in nested else ONE_SIDE
    if desc.type in ("normalmap", "bumpmap") and nested and nested <= {ONE_SIDE, REFLECTS}:
        return REFLECTS
    return ANY_SIDE
