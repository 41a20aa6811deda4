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
  'mis'   one light sample and one BSDF sample per vertex, each weighted by the heuristic
          (balance: w_i = p_i / (p_light + p_bsdf)).

max_depth counts segments (Mitsuba): 1 shows emitters only, 2 adds direct light, ...
Russian roulette from rr_depth survives with q = clamp(max(β)·η², 0.05, 0.95) and divides
the survivors' throughput by q: unbiased, and no path is certain to die or to survive.

Settings.mistake switches on one deliberate mistake (settings.MISTAKES): each is a few lines
beside the correct ones, flagged by a MISTAKE comment that names it, and changes nothing
when it is off.

The methods below are the estimator's equations, one each (emitted, direct, indirect,
russian_roulette); the machinery that makes them fast (compaction, material groups, shadow
ray batching, the accumulator) is in wavefront.py. Random dimensions: rng.py's table; the
numbers in them come from the sampler (samplers/: independent, stratified, sobol).
"""
from __future__ import annotations

import time

import numpy as np

from . import rng, vec
from .bsdfs import make_bsdf
from .lights import LightSampler
from .mis import BSDF, HEURISTICS, LIGHT
from .samplers import make_sampler
from .settings import Settings
from .materials import Materials
from .wavefront import Accumulator, Counters, Paths, drop_misses, occluded

RR_MIN, RR_MAX = 0.05, 0.95
TWO_PI = 2 * np.pi


class PathTracer:
    """Everything an estimator needs that does not change from pass to pass."""

    def __init__(self, scene, settings: Settings):
        self.scene = scene
        self.s = settings
        eff = settings.resolved(scene)
        self.max_depth, self.rr_depth, self.hide_emitters = eff.max_depth, eff.rr_depth, eff.hide_emitters
        self.camera = scene.camera(settings.width, settings.height)
        self.tangent_frames = scene.tangent_frames     # anisotropic BSDFs: s along dp/du
        self.bsdfs = [make_bsdf(d, settings.hemisphere) for d in scene.materials]
        self.materials = Materials(scene.materials, self.bsdfs, scene.used_materials,
                                   settings.hemisphere)
        self.estimator = settings.estimator
        self.heuristic = HEURISTICS[settings.heuristic]
        # the light sampler of direct illumination: every light for nee / mis; for plain path
        # tracing only the point lights, which no BSDF sample can ever hit
        self.lights = LightSampler(scene.lights, settings.light_selection,
                                   delta_only=self.estimator == "bsdf", materials=scene.materials)
        # pdf_light of lights hit by BSDF samples, needed by mis only
        self.mis = self.estimator == "mis"
        self.emitter_radiance = np.array(scene.emitter_radiance, np.float32).reshape(-1, 3).T.copy()
        self.has_emitters = len(scene.emitter_radiance) > 0
        self.buffers = set(settings.buffers)
        self.mistake = settings.mistake
        self.sampler = make_sampler(eff.sampler)      # where the random numbers come from
        self.rec = None

    # -- one chunk of samples -----------------------------------------------------------
    def trace(self, rand, pixel, counters: Counters, recorder=None):
        """Radiance of one sample per (sample, pixel): (3, n) float64, and the named buffers.
        rand: the samples' random numbers (self.sampler.samples(...)); a path draws the pair
        of dimension dim as rand.uniform2(its sid, dim). A recorder (inspect.PathRecorder)
        is told every step of every path, for the path inspector; it is meant for a handful
        of paths."""
        self.rec = recorder
        n0 = rand.n
        acc = Accumulator(n0, self.buffers)
        jx, jy = rand.uniform2(None, rng.PIXEL)
        lens = rand.uniform2(None, rng.LENS) if self.camera.needs_lens else None
        o, d, tfar = self.camera.generate_rays(pixel, jx, jy, lens)
        counters.camera_rays += n0
        P = Paths(sid=np.arange(n0, dtype=np.int32), rand=rand, o=o, d=d,
                  beta=np.ones((3, n0), np.float32), pdf_prev=np.zeros(n0, np.float32),
                  delta_prev=np.ones(n0, bool), eta2=np.ones(n0, np.float32), lobe=None)
        depth = 0
        while P.n:
            counters.paths_alive.append(P.n)
            t0 = time.perf_counter()
            hits = self.scene.intersect(P.o, P.d, tfar if depth == 0 else None)
            counters.embree_seconds += time.perf_counter() - t0
            if depth:
                counters.extension_rays += P.n
            if self.rec or self.lights.environment is not None:
                miss = np.flatnonzero(hits[0] < 0)
                if self.rec:
                    self.rec.escaped(P.sid[miss])
                if self.lights.environment is not None:
                    self.escaped(P, miss, depth, acc)
            P, hits, lost = drop_misses(P, hits, compact_always=self.rec is not None)
            if not P.n:
                break
            surf = self.scene.surface(*hits, P.o, P.d)
            if lost is not None:
                surf.emitter[lost] = -1
            if self.rec:
                self.rec.vertex(depth, P.sid, surf, P.beta)
            if self.has_emitters:
                self.emitted(P, surf, depth, acc)
            if self.max_depth != -1 and depth + 1 >= self.max_depth:
                break
            frame = (vec.tangent_frame(surf.ns, surf.dpdu) if self.tangent_frames
                     else vec.onb(surf.ns))
            wo = vec.to_local(-P.d, *frame, surf.ns)
            where = surf.where(frame)                   # what textures look up (or None)
            groups = self.materials.groups(surf.material, where)
            if self.materials.any_tinted:
                surf.tint = self.materials.tint_at(surf.material, where)
            lobe = self.lights.lobes(P.d, surf.ns, surf.material)    # the light tree's, or None
            if self.lights.count:
                self.direct(P, surf, frame, wo, groups, depth, acc, counters, lobe)
            self.indirect(P, surf, frame, wo, groups, depth)
            P.lobe = lobe
            alive = vec.max_component(P.beta) > 0
            if self.s.russian_roulette and depth + 1 >= self.rr_depth:
                alive &= self.russian_roulette(P, depth)
            keep = np.flatnonzero(alive)
            if len(keep) < P.n:
                P = P.take(keep)
            depth += 1
        return acc

    # -- Le: emission where a ray arrives --------------------------------------------------
    def escaped(self, P, miss, depth, acc):
        """Rays that leave the scene see the environment: β · Le(d) · w."""
        if len(miss) == 0 or (depth == 0 and self.hide_emitters):
            return
        d = P.d[:, miss]
        w = self.emission_weight(P.delta_prev[miss], P.pdf_prev[miss],
                                 lambda: self.lights.pdf_light_escaped(len(miss), d))
        Le = self.lights.environment.Le(d)
        value = P.beta[:, miss] * Le * w.astype(np.float32, copy=False)
        acc.deposit(P.sid[miss], value, depth + 1, "bsdf" if depth else None)
        if self.rec:
            self.rec.sky(P.sid[miss], value, w)

    def emitted(self, P, surf, depth, acc):
        """β · Le(x → −d) · w of the lights that the rays hit (front side only)."""
        if depth == 0 and self.hide_emitters:
            return
        on = np.flatnonzero(surf.emitter >= 0)
        cos_on = -vec.dot(vec.cols(P.d, on), vec.cols(surf.ng, on))   # emitting on the front only
        lit = on[cos_on > 0]
        if len(lit) == 0:
            return
        sphere = None if surf.sphere is None else surf.sphere[lit]
        w = self.emission_weight(P.delta_prev[lit], P.pdf_prev[lit], lambda: self.lights.pdf_light(
            surf.prim[lit], sphere, vec.cols(P.o, lit), surf.t[lit], cos_on[cos_on > 0],
            None if P.lobe is None else vec.cols(P.lobe, lit), depth - 1))
        Le = np.take(self.emitter_radiance, surf.emitter[lit], axis=1)
        value = vec.cols(P.beta, lit) * Le * w.astype(np.float32, copy=False)
        acc.deposit(P.sid[lit], value, depth + 1, "bsdf" if depth else None,
                    w if depth == 1 else None)
        if self.rec:
            self.rec.emitted(P.sid[lit], value, w)

    def emission_weight(self, delta_prev, pdf_prev, pdf_light):
        """How much of the emission a BSDF-sampled ray finds counts (no double counting):
        bsdf 1; nee 1 only where light sampling could not have found it (camera rays and
        after delta bounces: delta_prev), else 0 — it was counted as direct; mis the BSDF
        strategy's weight w_bsdf = h(pdf_bsdf, pdf_light), 1 after delta bounces."""
        if self.estimator == "bsdf":
            return np.ones(len(delta_prev))
        if self.mistake in ("double-count", "no-mis-weights"):
            # MISTAKE (double-count, no-mis-weights): the emission counts in full, though the
            # light sample already counted (nee) or weighted (mis) the same light
            return np.ones(len(delta_prev))
        if self.estimator == "nee":
            return delta_prev.astype(np.float64, copy=False)
        if delta_prev.all():
            return np.ones(len(delta_prev))
        w = self.heuristic(BSDF, (pdf_light(), pdf_prev.astype(np.float64, copy=False)))
        return np.where(delta_prev, 1.0, w)

    # -- Ld: direct illumination by light sampling -----------------------------------------
    def direct(self, P, surf, frame, wo, groups, depth, acc, counters, lobe=None):
        """Ld = f · Le · cosθ · w / p, one light sample and one shadow ray per vertex;
        p = p_light in solid angle, the light's selection probability folded in (area
        formulation: p = P(light) · p_A · r² / cosθy); w = 1 (nee, and point lights) or the
        MIS weight w_light = h(p_light, p_bsdf). Skipped at delta BSDFs, for lights facing
        away, and where the BSDF is zero."""
        at = self.materials.smooth(groups, P.n)        # the paths at non-delta BSDFs
        if at is None:
            return
        sid = at.of(P.sid)
        ls = self.lights.sample(at.of(surf.p),
                                P.rand.uniform2(sid, rng.bounce_dim(depth, rng.LIGHT_SELECT)),
                                P.rand.uniform2(sid, rng.bounce_dim(depth, rng.LIGHT_POINT)),
                                None if lobe is None else at.of(lobe), depth)
        s, t = frame
        wi_world = np.asarray(ls.wi, np.float32)
        wi = vec.to_local(wi_world, at.of(s), at.of(t), at.of(surf.ns))
        f, pdf_bsdf = self.materials.eval(at, wo, wi, surf.tint, with_pdf=self.mis)  # f·cosθ
        if self.mistake == "no-cosine":
            f = self.without_cosine(f, wi)       # MISTAKE (no-cosine): f instead of f·cosθ
        w = None
        with np.errstate(divide="ignore", invalid="ignore"):
            pdf_light = ls.pdf
            if self.mistake == "no-selection-pdf":
                pdf_light = ls.pdf / ls.select   # MISTAKE (no-selection-pdf): P(light) left out
            if self.mis:
                w = np.where(ls.delta, 1.0, self.heuristic(LIGHT, (pdf_light, pdf_bsdf.astype(np.float64))))
            if self.mistake == "no-mis-weights":
                w = np.ones(at.n)             # MISTAKE (no-mis-weights): w_light = 1 as well
            scale = np.where(ls.valid, (1 if w is None else w) / pdf_light, 0).astype(np.float32)
        Ld = at.of(P.beta) * f * ls.Le * scale          # β · Ld = β · f·cosθ · Le · w / p
        if self.rec:
            self.rec.light(P.sid[at.sel], ls, pdf_bsdf, w, Ld)
        live = np.flatnonzero(vec.max_component(Ld) > 0)   # shadow rays where light may arrive
        if len(live) == 0:
            return
        blocked = occluded(self.scene, self.spawn, surf, at, ls, wi_world, live, counters)  # V = 0
        sids = at.of(P.sid)
        if self.rec:
            self.rec.shadow(sids[live], blocked, Ld[:, live])
        free = live[~blocked]
        acc.deposit(sids[free], vec.cols(Ld, free), depth + 2, "light",
                    w[free] if depth == 0 and w is not None else None)

    # -- Li: the indirect estimator continues the path by sampling the BSDF ----------------
    def indirect(self, P, surf, frame, wo, groups, depth):
        """Sample wi from the BSDF: β ← β · f·cosθ / p, and spawn the next ray."""
        u1, u2 = P.rand.uniform2(P.sid, rng.bounce_dim(depth, rng.BSDF_DIR))
        # the third number only chooses between reflection and refraction
        u3 = (P.rand.uniform2(P.sid, rng.bounce_dim(depth, rng.BSDF_LOBE_RR))[0]
              if self.materials.needs_third_random else u1)
        bs = self.materials.sample(groups, wo, u1, u2, u3, surf.tint)
        weight = bs.weight                           # weight = f·cosθ / p
        if self.mistake == "no-cosine":
            weight = np.where(bs.delta, weight, self.without_cosine(weight, bs.wi))
        if self.mistake == "wrong-pdf":
            # MISTAKE (wrong-pdf): f·cosθ / (1/2π), as if the direction were uniform
            weight = np.where(bs.delta, weight, weight * (bs.pdf * TWO_PI)).astype(np.float32)
        P.beta *= weight
        P.pdf_prev, P.delta_prev = bs.pdf, bs.delta
        if bs.eta is not None:
            P.eta2 = P.eta2 * (bs.eta * bs.eta)
        s, t = frame
        P.d = vec.normalize(vec.to_world(bs.wi, s, t, surf.ns)).astype(np.float32, copy=False)
        if self.rec:
            self.rec.bsdf(P.sid, P.d, P.pdf_prev, P.delta_prev, bs.weight)
        P.o = self.spawn(surf.p, surf.ng, surf.mag, P.d, surf.inset)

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
        if self.rec:
            self.rec.roulette(P.sid, q, survive)
        return survive
