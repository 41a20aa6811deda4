"""The wavefront path tracer: L(x→Θ) = Le + Lr,  Lr = Ld (direct) + Li (indirect).

All paths of a wave advance one bounce at a time. Each bounce is one Embree call for the
extension rays, a handful of vectorised numpy steps per material, one Embree call for the
shadow rays, then Russian roulette and the compaction of dead paths. The three estimators
differ only in who may collect light:

  'bsdf'  plain path tracing: a ray that hits a light collects its emission (weight 1).
          Point lights cannot be hit, so they alone are still sampled directly.
  'nee'   Ld by sampling a point on a light (one shadow ray); an indirect ray that hits a
          light adds nothing there — that energy was counted as direct — except right after
          a delta (mirror, glass) bounce or from the camera, which light sampling cannot reach.
  'mis'   light samples and BSDF samples at each vertex, each weighted by the heuristic
          (mis.py; balance: w_i = c_i p_i / Σ_j c_j p_j).

The split (settings.light_samples, bsdf_samples): n_l light samples at every vertex, each
its own light pick and shadow ray, and n_b BSDF samples at the first vertex, of which one
continues the path and the others only collect the emission they find (deeper vertices
take one BSDF sample, or none for direct light if n_b = 0). Strategy i takes n_i = c_i·N of
the N samples (c_i = n_i / Σ_j n_j): their combined density is p̄ = Σ_j c_j p_j (eq. 16.3),
and the estimator Σ_i (1/n_i) Σ_k w_i f / p_i with the weights of the counts (eq. 16.4;
balance: w_i f / (n_i p_i) = f / (N p̄)). 0 samples turn a strategy off: (1, 0) is 'nee'
and (0, 1) is 'bsdf'. The path tracer stays unbiased at every split: with n_l = 0 it still
samples the lights that no ray can find (points, spots, the sun), with n_b = 0 it still
collects the emission found after a delta bounce, which light sampling cannot reach.

The scene's `direct` integrator (Mitsuba's) is the same estimator at the first vertex only:
the emitters the camera sees, then n_l light and n_b BSDF samples, no roulette, and a
strategy with no samples is off for every light and every BSDF (Mitsuba's image: with
emitter_samples = 0 a point light is black, with bsdf_samples = 0 a mirror).

max_depth counts segments (Mitsuba): 1 shows emitters only, 2 adds direct light, ...
Russian roulette from rr_depth survives with q = clamp(max(β)·η², 0.05, 0.95) and divides
the survivors' throughput by q: unbiased, and no path is certain to die or to survive.

Settings.mistake switches on one deliberate mistake (settings.MISTAKES): each is a few lines
beside the correct ones, flagged by a MISTAKE comment that names it, and changes nothing
when it is off.

trace() is the bounce; the methods below it are the estimator's equations, one each
(escaped and emitted: Le; direct: Ld; indirect: Li; russian_roulette). The machinery that
makes them fast (compaction, the Embree calls and their timing, material groups, shadow ray
batching, the accumulator, the inspector's recorder) is in wavefront.py. Random dimensions:
rng.py's table; the numbers in them come from the sampler (samplers/: independent,
stratified, sobol).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import rng, vec
from .bsdfs import make_bsdf
from .lights import LightContext, LightSampler
from .mis import BSDF, HEURISTICS, LIGHT
from .samplers import make_sampler
from .settings import Settings
from .materials import Materials
from .wavefront import NO_RECORDER, Accumulator, Counters, Paths, arrive, extend, occluded

RR_MIN, RR_MAX = 0.05, 0.95
TWO_PI = 2 * np.pi


class Vertex(NamedTuple):
    """The shading points x of the paths at one bounce."""
    surf: object          # the scene's record of the hits: p, ns, ng, material, ...
    frame: tuple          # (s, t): the BSDF's tangent frame around ns
    wo: np.ndarray        # (3, N) ωo = −d in that frame
    groups: list          # the BSDF kernels and the paths at each (materials.py)
    ctx: LightContext     # what light selection knows of x


class PathTracer:
    """Everything an estimator needs that does not change from pass to pass."""

    def __init__(self, scene, settings: Settings):
        self.scene = scene
        self.s = settings
        eff = settings.resolved(scene)
        self.max_depth, self.rr_depth, self.hide_emitters = eff.max_depth, eff.rr_depth, eff.hide_emitters
        # Mitsuba's direct integrator: the first vertex only (unless a max_depth is asked for)
        self.direct_only = scene.integrator.type == "direct" and settings.max_depth is None
        if self.direct_only:
            self.max_depth = 2
        # the split: n_l light samples per vertex, n_b BSDF samples at the first vertex
        self.n_light, self.n_bsdf = eff.split()
        self.camera = scene.camera(settings.width, settings.height, settings.look_at)
        self.tangent_frames = scene.tangent_frames     # anisotropic BSDFs: s along dp/du
        self.bsdfs = [make_bsdf(d, settings.hemisphere) for d in scene.materials]
        self.materials = Materials(scene.materials, self.bsdfs, scene.used_materials,
                                   settings.hemisphere)
        self.estimator = settings.estimator
        self.heuristic = HEURISTICS[settings.heuristic]
        # the light sampler of direct illumination: every light for nee / mis; with no light
        # samples (plain path tracing) only the point lights, which no BSDF sample can hit,
        # with one sample each vertex (none in the direct integrator: they stay black)
        self.lights = LightSampler(scene.lights, settings.light_selection,
                                   delta_only=self.n_light == 0, materials=scene.materials)
        self.light_draws = self.n_light or (0 if self.direct_only else 1)
        # pdf_light of lights hit by BSDF samples, needed by mis only
        self.mis = self.estimator == "mis"
        self.buffers = set(settings.buffers)
        self.mistake = settings.mistake
        self.sampler = make_sampler(eff.sampler)      # where the random numbers come from
        self.rec = NO_RECORDER

    # -- one chunk of samples: the bounce -------------------------------------------------
    def trace(self, rand, pixel, counters: Counters, recorder=NO_RECORDER):
        """Radiance of one sample per (sample, pixel): (3, n) float64, and the named buffers.
        rand: the samples' random numbers (self.sampler.samples(...)); a path draws the pair
        of dimension dim as rand.uniform2(its sid, dim). A recorder (inspect.PathRecorder)
        is told every step of every path, for the path inspector; it is meant for a handful
        of paths."""
        self.rec = recorder
        acc = Accumulator(rand.n, self.buffers)
        jx, jy = rand.uniform2(None, rng.PIXEL)
        lens = rand.uniform2(None, rng.LENS) if self.camera.needs_lens else None
        o, d, tfar = self.camera.generate_rays(pixel, jx, jy, lens)
        P = Paths.start(rand, o, d)
        depth = 0
        while P.n:
            hits = extend(self.scene, P, counters, tfar if depth == 0 else None)
            self.escaped(P, hits, depth, acc)               # Le of the sky the misses see
            P, surf = arrive(self.scene, P, hits, recorder.every_vertex)
            if not P.n:
                break
            recorder.vertex(depth, P.sid, surf, P.beta)
            self.emitted(P, surf, depth, acc)               # Le of the lights the rays hit
            if self.max_depth != -1 and depth + 1 >= self.max_depth:
                break
            x = self.shading_points(P, surf, depth)
            self.direct(P, x, acc, counters)                # Ld: n_l light samples
            if depth == 0 and self.n_bsdf > 1:
                self.more_bsdf_samples(P, x, acc, counters)   # Ld: BSDF samples 2 .. n_b
            if self.direct_only and self.n_bsdf == 0:
                break                                       # no BSDF sample leaves x
            self.indirect(P, x)                             # Li: the BSDF samples the next ray
            alive = vec.max_component(P.beta) > 0
            if self.s.russian_roulette and not self.direct_only and depth + 1 >= self.rr_depth:
                alive &= self.russian_roulette(P, depth)
            P = P.keep(alive)
            depth += 1
        return acc

    def shading_points(self, P, surf, depth) -> Vertex:
        """The BSDF's frame at the hits, ωo in it, the paths' BSDF kernels (and tints), and
        the light context."""
        frame = (vec.tangent_frame(surf.ns, surf.dpdu) if self.tangent_frames
                 else vec.onb(surf.ns))
        wo = vec.to_local(-P.d, *frame, surf.ns)
        where = surf.where(frame)                   # what textures look up (or None)
        groups = self.materials.groups(surf.material, where)
        if self.materials.any_tinted:
            surf.tint = self.materials.tint_at(surf.material, where)
        ctx = self.lights.context(surf.p, surf.ns, P.d, surf.material, depth)
        return Vertex(surf, frame, wo, groups, ctx)

    # -- Le: emission where a ray arrives --------------------------------------------------
    def escaped(self, P, hits, depth, acc, rec=None):
        """Rays that leave the scene see the environment: β · Le(d) · w (/ n_b for the rays
        of the first vertex's BSDF samples)."""
        rec = rec or self.rec
        miss = np.flatnonzero(hits[0] < 0)
        rec.escaped(P.sid, miss)
        if self.lights.environment is None or len(miss) == 0 or (depth == 0 and self.hide_emitters):
            return
        sky = self.lights.escaped(vec.cols(P.o, miss), vec.cols(P.d, miss))
        w = self.emission_weight(P.delta_prev[miss], P.pdf_prev[miss],
                                 lambda: self.lights.pdf(sky, P.ctx, len(miss), rays=miss), depth)
        value = vec.cols(P.beta, miss) * self.lights.Le(sky, len(miss)) * self.share(w, depth)
        sids = P.sid[miss]
        acc.deposit(sids, value, depth + 1, "bsdf" if depth else None)
        rec.sky(sids, value, w)

    def emitted(self, P, surf, depth, acc, rec=None):
        """β · Le(x → −d) · w of the lights that the rays hit (front side only), / n_b for
        the rays of the first vertex's BSDF samples."""
        rec = rec or self.rec
        if not self.lights.on_surfaces or (depth == 0 and self.hide_emitters):
            return
        on = np.flatnonzero(surf.emitter >= 0)
        cos_on = -vec.dot(vec.cols(P.d, on), vec.cols(surf.ng, on))   # emitting on the front only
        lit = on[cos_on > 0]
        if len(lit) == 0:
            return
        found = self.lights.found(surf.prim[lit], None if surf.sphere is None else surf.sphere[lit],
                                  vec.cols(P.o, lit), vec.cols(P.d, lit), surf.t[lit],
                                  cos_on[cos_on > 0])
        w = self.emission_weight(P.delta_prev[lit], P.pdf_prev[lit],
                                 lambda: self.lights.pdf(found, P.ctx, len(lit), rays=lit), depth)
        value = vec.cols(P.beta, lit) * self.lights.Le(found, len(lit)) * self.share(w, depth)
        sids = P.sid[lit]
        acc.deposit(sids, value, depth + 1, "bsdf" if depth else None, w if depth == 1 else None)
        rec.emitted(sids, value, w)

    def split_at(self, depth):
        """(n_l, n_b) at the vertex of that depth: n_b BSDF samples at the first, one after."""
        return self.n_light, self.n_bsdf if depth == 0 else min(self.n_bsdf, 1)

    def share(self, w, depth):
        """w / n_b for what the first vertex's n_b BSDF samples find (the 1/n_i of eq. 16.4),
        as float32; w after that."""
        if depth == 1 and self.n_bsdf > 1:
            return (w / self.n_bsdf).astype(np.float32)
        return w.astype(np.float32, copy=False)

    def emission_weight(self, delta_prev, pdf_prev, pdf_light, depth):
        """How much of the emission a BSDF-sampled ray arriving at `depth` finds counts (no
        double counting): bsdf (no light samples) 1; nee (no BSDF samples) 1 only where
        light sampling could not have found it (camera rays and after delta bounces:
        delta_prev), else 0 — it was counted as direct; mis the BSDF strategy's weight
        w_bsdf = h(p_light, p_bsdf) with the counts of the vertex the ray left, 1 after delta
        bounces. pdf_light(): p = P(light) · p(y) of the lights found, had light sampling
        drawn them."""
        n_l, n_b = self.split_at(depth - 1)
        if self.estimator == "bsdf" or n_l == 0:
            return np.ones(len(delta_prev))
        if self.mistake in ("double-count", "no-mis-weights"):
            # MISTAKE (double-count, no-mis-weights): the emission counts in full, though the
            # light sample already counted (nee) or weighted (mis) the same light
            return np.ones(len(delta_prev))
        if self.estimator == "nee" or n_b == 0:
            return delta_prev.astype(np.float64, copy=False)
        if delta_prev.all():
            return np.ones(len(delta_prev))
        w = self.heuristic(BSDF, (pdf_light(), pdf_prev.astype(np.float64, copy=False)), (n_l, n_b))
        return np.where(delta_prev, 1.0, w)

    # -- Ld: direct illumination by light sampling -----------------------------------------
    def direct(self, P, x: Vertex, acc, counters):
        """Ld = (1/n_l) Σ_j f · Le · cosθ · w / p over n_l light samples, each one light pick
        and one shadow ray; p = P(light) · p(y), p(y) in solid angle (area formulation:
        p_A · r² / cosθy); w = 1 (nee, and delta lights) or the MIS weight
        w_light = h(p_light, p_bsdf) with the vertex's counts (eq. 16.4). Skipped at delta
        BSDFs, for lights facing away, and where the BSDF is zero."""
        if not self.lights.count or not self.light_draws:
            return
        at = self.materials.smooth(x.groups, P.n)      # the paths at non-delta BSDFs
        if at is None:
            return
        for j in range(self.light_draws):
            self.light_sample(P, x, at, j, acc, counters)

    def light_sample(self, P, x: Vertex, at, j, acc, counters):
        """The j-th light sample of the paths `at`: f · Le · cosθ · w / (n_l p) where the
        shadow ray finds the light."""
        sids = at.of(P.sid)
        ctx = x.ctx.cols(at.sel)
        n = self.light_draws
        ls = self.lights.sample(ctx, P.rand.uniform2(sids, rng.bounce_dim(ctx.depth, rng.LIGHT_SELECT, j)),
                                P.rand.uniform2(sids, rng.bounce_dim(ctx.depth, rng.LIGHT_POINT, j)))
        s, t = x.frame
        wi_world = np.asarray(ls.wi, np.float32)
        wi = vec.to_local(wi_world, at.of(s), at.of(t), ctx.n)
        f, pdf_bsdf = self.materials.eval(at, x.wo, wi, x.surf.tint, with_pdf=self.mis)  # f·cosθ
        if self.mistake == "no-cosine":
            f = self.without_cosine(f, wi)       # MISTAKE (no-cosine): f instead of f·cosθ
        w = None
        with np.errstate(divide="ignore", invalid="ignore"):
            pdf_light = ls.pdf_light             # p = P(light) · p(y)
            if self.mistake == "no-selection-pdf":
                pdf_light = ls.pdf               # MISTAKE (no-selection-pdf): p(y), P(light) left out
            if self.mis:
                w = self.light_weight(ls.delta, pdf_light, pdf_bsdf, ctx.depth)
            if self.mistake == "no-mis-weights":
                w = np.ones(at.n)             # MISTAKE (no-mis-weights): w_light = 1 as well
            scale = np.where(ls.valid, (1 if w is None else w) / (pdf_light if n == 1 else n * pdf_light),
                             0).astype(np.float32)
        Ld = at.of(P.beta) * f * ls.Le * scale          # β · Ld = β · f·cosθ · Le · w / (n_l p)
        rec = self.rec.further() if j else self.rec     # the inspector shows the first in full
        rec.light(sids, ls, pdf_bsdf, w, Ld)
        live = np.flatnonzero(vec.max_component(Ld) > 0)   # shadow rays where light may arrive
        if len(live) == 0:
            return
        blocked = occluded(self.scene, self.spawn, x.surf, at, ls, wi_world, live, counters)  # V = 0
        rec.shadow(sids, live, blocked, Ld)
        free = live[~blocked]
        acc.deposit(sids[free], vec.cols(Ld, free), ctx.depth + 2, "light",
                    w[free] if ctx.depth == 0 and w is not None else None)

    def light_weight(self, delta, pdf_light, pdf_bsdf, depth):
        """w_light = h(p_light, p_bsdf) with the counts of the vertex at `depth` (balance:
        c_l p_light / (c_l p_light + c_b p_bsdf)); 1 for delta lights, which BSDF samples
        cannot find. With emission_weight's w_bsdf of the same point, the two sum to one."""
        return np.where(delta, 1.0, self.heuristic(LIGHT, (pdf_light, np.asarray(pdf_bsdf, np.float64)),
                                                   self.split_at(depth)))

    # -- Li: the indirect estimator continues the path by sampling the BSDF ----------------
    def indirect(self, P, x: Vertex):
        """Sample wi from the BSDF: β ← β · f·cosθ / p, and spawn the next ray, which keeps
        x's light context for the pdf of the light it may find."""
        surf = x.surf
        bs, weight = self.sample_bsdf(P, x, 0)
        P.beta *= weight
        P.pdf_prev, P.delta_prev = bs.pdf, bs.delta
        if bs.eta is not None:
            P.eta2 = P.eta2 * (bs.eta * bs.eta)
        s, t = x.frame
        P.d = vec.normalize(vec.to_world(bs.wi, s, t, surf.ns)).astype(np.float32, copy=False)
        self.rec.bsdf(P.sid, P.d, P.pdf_prev, P.delta_prev, bs.weight)
        P.ctx = x.ctx._replace(p=self.spawn(surf.p, surf.ng, surf.mag, P.d, surf.inset), n=None)

    def sample_bsdf(self, P, x: Vertex, j):
        """The j-th BSDF sample of the paths P at x: the sample and its weight f·cosθ / p."""
        depth = x.ctx.depth
        u1, u2 = P.rand.uniform2(P.sid, rng.bounce_dim(depth, rng.BSDF_DIR, j))
        # the third number only chooses between reflection and refraction
        u3 = (P.rand.uniform2(P.sid, rng.bounce_dim(depth, rng.BSDF_LOBE_RR, j))[0]
              if self.materials.needs_third_random else u1)
        bs = self.materials.sample(x.groups, x.wo, u1, u2, u3, x.surf.tint)
        weight = bs.weight                           # weight = f·cosθ / p
        if self.mistake == "no-cosine":
            weight = np.where(bs.delta, weight, self.without_cosine(weight, bs.wi))
        if self.mistake == "wrong-pdf":
            # MISTAKE (wrong-pdf): f·cosθ / (1/2π), as if the direction were uniform
            weight = np.where(bs.delta, weight, weight * (bs.pdf * TWO_PI)).astype(np.float32)
        return bs, weight

    def more_bsdf_samples(self, P, x: Vertex, acc, counters):
        """BSDF samples 2 .. n_b of the first vertex: each ray collects the emission it
        finds, β · f·cosθ / p · Le · w_bsdf / n_b (escaped and emitted at depth 1), and
        goes no further."""
        surf = x.surf
        rec = self.rec.further()
        for j in range(1, self.n_bsdf):
            bs, weight = self.sample_bsdf(P, x, j)
            d = vec.normalize(vec.to_world(bs.wi, *x.frame, surf.ns)).astype(np.float32, copy=False)
            Q = P.branch(d, P.beta * weight, bs,
                         x.ctx._replace(p=self.spawn(surf.p, surf.ng, surf.mag, d, surf.inset), n=None))
            Q = Q.keep(vec.max_component(Q.beta) > 0)
            hits = extend(self.scene, Q, counters, bounce=False)
            self.escaped(Q, hits, 1, acc, rec)
            Q, found = arrive(self.scene, Q, hits)
            if Q.n:
                self.emitted(Q, found, 1, acc, rec)

    def spawn(self, p, ng, mag, d, inset):
        """Origins of rays leaving the surface at p along d: just off it (scene.spawn), so
        that the ray cannot find the surface it starts on."""
        if self.mistake == "no-offset":
            return p          # MISTAKE (no-offset): the ray starts on the surface it leaves
        return self.scene.spawn(p, ng, mag, d, inset)

    @staticmethod
    def without_cosine(f_cos, wi):
        """MISTAKE (no-cosine): f·cosθ / cosθ, the cosine of the rendering equation left out."""
        cos = np.abs(wi[2])
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(cos > 0, f_cos / cos, 0).astype(np.float32, copy=False)

    def russian_roulette(self, P, depth):
        """Survive with q = clamp(max(β)·η², 0.05, 0.95); survivors carry β/q (unbiased)."""
        _, u = P.rand.uniform2(P.sid, rng.bounce_dim(depth, rng.BSDF_LOBE_RR))
        q = np.clip(vec.max_component(P.beta) * P.eta2, RR_MIN, RR_MAX).astype(np.float32, copy=False)
        survive = u < q
        if self.mistake != "rr-no-compensation":   # MISTAKE (rr-no-compensation): β left as it is
            P.beta /= q
        self.rec.roulette(P.sid, q, survive)
        return survive
