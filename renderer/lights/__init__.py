"""Lights: emitting triangles, emitting spheres, point and spot lights, directional lights
and the environment (constant or an image), one module per kind behind one contract
(base.Light), and the choice among them (selection.py), which the light sampler puts
together.

Direct light is estimated in the area formulation (chapter eq. for Ld):
    Ld ≈ f · Le · G · V / p_A,   G = cosθx cosθy / r²,
which we carry out in solid angle, p_ω = p_A · r² / cosθy, so that the same density serves
the MIS weights of BSDF-sampled rays that hit a light. A light sample is two choices, and
its pdf their product, written once (pdf_light) for every kind and every policy:

    p = P(light) · p(y)

P(light | x) is the selection policy's (uniform, power or the light tree: selection.py), p(y)
the density with which the light's kind drew the point y on it (its own module). A
BSDF-sampled ray that finds a light gets the same product (LightSampler.pdf) for its MIS
weight, and the light's radiance from the light itself (LightSampler.Le). Which light a ray
found, and its p(y) and Le, each kind says (base.Light's found, pdf, Le).
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import NamedTuple

import numpy as np

from .. import vec
from .area import AreaLights
from .base import KIND_FIELDS, Light, LightHit, LightSample
from .directional import DirectionalLights
from .envmap import EnvMapLight
from .environment import EnvironmentLight
from .point import PointLights
from .projector import ProjectorLights
from .selection import WALK_DEPTH, LightContext, make_selection
from .sphere import SphereLights
from .spot import SpotLights

__all__ = ["AreaLights", "DirectionalLights", "EnvMapLight", "EnvironmentLight", "Light",
           "LightContext", "LightHit", "LightSample", "LightSampler", "PointLights",
           "ProjectorLights", "SceneLights", "SphereLights", "SpotLights", "WALK_DEPTH"]


@dataclass
class SceneLights:
    """What the compiled scene knows of its emitters, one object per kind, in the order of
    the light sampler's entries (a new kind: a field at the end)."""
    area: AreaLights
    spheres: SphereLights
    environment: EnvironmentLight | EnvMapLight | None
    points: PointLights
    spots: SpotLights | None = None
    directionals: DirectionalLights | None = None
    projectors: ProjectorLights | None = None

    def kinds(self) -> list[Light]:
        """The kinds that have lights, in order."""
        return [k for k in (getattr(self, f.name) for f in fields(self)) if k is not None and k.count]


class Found(NamedTuple):
    """Rays that found lights of one kind: the kind, which rays (indices, or a slice for
    all), the kind's first entry in light selection (None: light sampling never picks
    these lights) and the LightHit."""
    kind: Light
    rays: np.ndarray | slice
    start: int | None
    hit: LightHit


class LightSampler:
    """Picks a light (the selection policy), then a point on it (the light's kind): one light
    sample per shading point, p = P(light) · p(y); and the same p and the radiance of the
    lights that BSDF-sampled rays find."""

    def __init__(self, lights: SceneLights, policy: str = "power", delta_only: bool = False,
                 materials=()):
        every = lights.kinds()
        #: the kinds light sampling picks from (delta_only: those no ray can find)
        self.kinds = [k for k in every if k.delta or not delta_only]
        self.start = {id(k): s for k, s in zip(self.kinds, np.cumsum([0] + [k.count for k in self.kinds]))}
        self.count = sum(k.count for k in self.kinds)
        self.selection = make_selection(policy, self.kinds, materials) if self.count else None
        #: the kinds whose lights rays find on surfaces, and the sky that escaping rays find
        self.on_surfaces = [k for k in every if not k.delta and not k.infinite]
        self.environment = next((k for k in every if k is lights.environment), None)
        counts = [k.count for k in self.kinds]
        #: for each entry: its kind and its index among the lights of the kind
        self.kind_of = np.repeat(np.arange(len(self.kinds)), counts).astype(np.int8)
        self.index_in_kind = (np.arange(self.count)
                              - np.cumsum([0] + counts)[self.kind_of]).astype(np.int32)

    # -- light sampling ------------------------------------------------------------------
    def context(self, p, ns, d, material, depth) -> LightContext:
        """What light selection knows of shading points p (3, N) with shading normals ns,
        where rays d arrive on materials `material`, at vertex depth `depth`."""
        if self.selection is None or not self.selection.weighs_at(depth):
            return LightContext(p, ns, None, depth)
        return LightContext(p, ns, self.selection.lobe(d, ns, material), depth,
                            self.selection.receiver(d, ns, material))

    def sample(self, ctx: LightContext, us, ul) -> LightSample:
        """One light sample for each shading point of ctx; us, ul: uniform pairs for the
        choice of the light and for the point on it."""
        entry, select = self.selection.select(ctx, *us)     # the light, P(light | x)
        ls = self.sample_point(ctx.p, entry, ul)            # y on it, p(y)
        if self.selection.weighs_context:     # (the tree: 0 where no light can reach x)
            picked = select > 0
            if not picked.all():
                valid = ls.valid & picked
                ls = ls._replace(valid=valid, Le=ls.Le * valid)
        return ls._replace(select=select, pdf_light=pdf_light(select, ls.pdf))

    def sample_point(self, p, entry, ul) -> LightSample:
        """A point on the light of each entry, drawn by its kind."""
        if len(self.kinds) == 1:      # one kind of light: the entry is the light's index
            return self.kinds[0].sample(p, entry, *ul)
        n = p.shape[1]
        kind = np.take(self.kind_of, entry)
        index = np.take(self.index_in_kind, entry)
        parts = []
        for k, light in enumerate(self.kinds):
            sel = np.flatnonzero(kind == k)
            if len(sel):
                parts.append((sel, light.sample(vec.cols(p, sel), index[sel], ul[0][sel],
                                                ul[1][sel])))
        return merge(parts, n)

    # -- the lights that rays find -----------------------------------------------------
    def found(self, prim, sphere, origin, d, dist, cos_l) -> list[Found]:
        """The lights on the surfaces that rays from `origin` along d hit (triangles prim;
        sphere: their sphere or −1, None: no spheres) at distance dist, cosθy = cos_l."""
        out = []
        for kind in self.on_surfaces:
            i = kind.found(prim, sphere)
            if i is None:
                continue
            rays = np.flatnonzero(i >= 0)
            if len(rays) == len(i):           # every ray found this kind: nothing to gather
                out.append(Found(kind, slice(None), self.start.get(id(kind)),
                                 LightHit(i, origin, d, dist, cos_l)))
            elif len(rays):
                out.append(Found(kind, rays, self.start.get(id(kind)),
                                 LightHit(i[rays], vec.cols(origin, rays), vec.cols(d, rays),
                                          dist[rays], cos_l[rays])))
        return out

    def escaped(self, origin, d) -> list[Found]:
        """The sky that rays from `origin` along d find when they leave the scene."""
        env = self.environment
        return [Found(env, slice(None), self.start.get(id(env)), env.escaping(origin, d))]

    def Le(self, found: list[Found], n):
        """The radiance (3, n) float32 that the lights found send back along the n rays."""
        if len(found) == 1 and isinstance(found[0].rays, slice):
            return found[0].kind.Le(found[0].hit)
        Le = np.zeros((3, n), np.float32)
        for f in found:
            vec.put_cols(Le, f.rays, f.kind.Le(f.hit))
        return Le

    def pdf(self, found: list[Found], ctx: LightContext, n, rays=None):
        """p = P(light | x) · p(y) of what the n rays found, x the vertex each ray left
        (ctx: their context, at the rays' origins; with `rays`, the context of the paths
        whose rays these are): the light sample's pdf had light sampling drawn the same
        point. A policy that weighs no context (the tables) is given it ungathered."""
        weighs = self.selection is not None and self.selection.weighs_context
        if rays is not None and weighs:
            ctx = ctx.cols(rays)
        if len(found) == 1 and isinstance(found[0].rays, slice):
            return self.pdf_of(found[0], ctx)
        p = np.zeros(n)
        for f in found:
            p[f.rays] = self.pdf_of(f, ctx.cols(f.rays) if weighs else ctx)
        return p

    def pdf_of(self, f: Found, ctx):
        p_y = f.kind.pdf(f.hit)
        if f.start is None:           # never picked by light sampling: P(light) = 0
            return np.zeros_like(p_y)
        return pdf_light(self.selection.pmf(f.start + f.hit.i, ctx), p_y)


def pdf_light(select, p_y):
    """p = P(light) · p(y): the probability of having picked the light times the density
    of the point y on it (in solid angle), for every kind and every policy."""
    return select * p_y


def merge(parts, n) -> LightSample:
    """The samples of several kinds of light, each at its points (index arrays), in one
    LightSample; a flag that every kind gives as the same plain bool (`finite`, `delta`)
    stays that bool."""
    empty = LightSample(np.zeros((3, n)), np.zeros((3, n)), np.ones(n, bool),
                        np.zeros((3, n), np.float32), np.zeros(n), np.zeros(n, bool),
                        np.zeros(n, bool))
    out = {}
    for i, field in enumerate(KIND_FIELDS):
        values = [r[i] for _, r in parts]
        if all(isinstance(v, (bool, np.bool_)) for v in values) and len(set(values)) == 1:
            out[field] = values[0]
            continue
        out[field] = getattr(empty, field)
        for (sel, _), value in zip(parts, values):
            vec.put_cols(out[field], sel, value)
    return LightSample(**out)
