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
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field

import numpy as np

from . import rng, vec
from .bsdfs import make_bsdf
from .lights import LightSampler
from .mis import HEURISTICS
from .settings import MAX_BOUNCE_BUFFERS, Settings

SHADOW_FAR = np.float32(3.0e38)
RR_MIN, RR_MAX = 0.05, 0.95
# random dimensions: 0 = pixel jitter, then four pairs a bounce
DIMS_PER_BOUNCE = 4


@dataclass
class Counters:
    """What a render did: rays by kind, paths alive at each bounce, time in Embree."""
    camera_rays: int = 0
    extension_rays: int = 0
    shadow_rays: int = 0
    paths_alive: list = field(default_factory=list)
    embree_seconds: float = 0.0     # thread-seconds inside Embree calls
    trace_seconds: float = 0.0      # thread-seconds tracing (all threads added up)
    seconds: float = 0.0            # wall-clock seconds of the render
    samples: int = 0
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False, compare=False)

    def merge(self, other: "Counters"):
        with self._lock:
            self.camera_rays += other.camera_rays
            self.extension_rays += other.extension_rays
            self.shadow_rays += other.shadow_rays
            self.embree_seconds += other.embree_seconds
            self.trace_seconds += other.trace_seconds
            self.samples += other.samples
            for i, a in enumerate(other.paths_alive):
                if i < len(self.paths_alive):
                    self.paths_alive[i] += a
                else:
                    self.paths_alive.append(a)

    def to_dict(self) -> dict:
        rays = self.camera_rays + self.extension_rays + self.shadow_rays
        return {"rays": {"camera": self.camera_rays, "extension": self.extension_rays,
                         "shadow": self.shadow_rays, "total": rays},
                "paths_alive": list(self.paths_alive), "samples": self.samples,
                "embree_seconds": self.embree_seconds, "trace_seconds": self.trace_seconds,
                "seconds": self.seconds,
                # the share of the tracing threads' time spent inside Embree
                "embree_share": self.embree_seconds / self.trace_seconds if self.trace_seconds else 0.0}


class PathTracer:
    """Everything an estimator needs that does not change from pass to pass."""

    def __init__(self, scene, settings: Settings):
        self.scene = scene
        self.s = settings
        integ = scene.integrator
        self.max_depth = settings.max_depth if settings.max_depth is not None else integ.max_depth
        self.rr_depth = settings.rr_depth if settings.rr_depth is not None else integ.rr_depth
        self.hide_emitters = (settings.hide_emitters if settings.hide_emitters is not None
                              else integ.hide_emitters)
        self.camera = scene.camera(settings.width, settings.height)
        self.bsdfs = [make_bsdf(d, settings.hemisphere) for d in scene.materials]
        self._build_kernels(scene.materials, settings.hemisphere)
        self.estimator = settings.estimator
        self.heuristic = HEURISTICS[settings.heuristic]
        # the light sampler of direct illumination: every light for nee / mis; for plain path
        # tracing only the point lights, which no BSDF sample can ever hit
        self.lights = LightSampler(scene.light_data, settings.light_selection,
                                   delta_only=self.estimator == "bsdf")
        # pdf_light of lights hit by BSDF samples, needed by mis only
        self.mis = self.estimator == "mis"
        self.emitter_radiance = np.array(scene.emitter_radiance, np.float32).reshape(-1, 3).T.copy()
        self.has_emitters = len(scene.emitter_radiance) > 0
        self.buffers = set(settings.buffers)
        self.rec = None

    # -- one chunk of samples -----------------------------------------------------------
    def trace(self, keys, pixel, counters: Counters, recorder=None):
        """Radiance of one sample per (key, pixel): (3, n) float64, and the named buffers.
        A recorder (inspect.PathRecorder) is told every step of every path, for the path
        inspector; it is meant for a handful of paths."""
        self.rec = recorder
        n0 = len(keys)
        acc = _Accumulator(n0, self.buffers)
        jx, jy = rng.uniform2(keys, 0)
        o, d, tfar = self.camera.generate_rays(pixel, jx, jy)
        counters.camera_rays += n0
        P = _Paths(sid=np.arange(n0, dtype=np.int32), key=keys, o=o, d=d,
                   beta=np.ones((3, n0), np.float32), pdf_prev=np.zeros(n0, np.float32),
                   delta_prev=np.ones(n0, bool), eta2=np.ones(n0, np.float32))
        depth = 0
        while P.n:
            counters.paths_alive.append(P.n)
            t0 = time.perf_counter()
            prim, u, v, tt = self.scene.intersect(P.o, P.d, tfar if depth == 0 else None)
            counters.embree_seconds += time.perf_counter() - t0
            if depth:
                counters.extension_rays += P.n
            hit = prim >= 0
            if self.rec:
                self.rec.escaped(P.sid[~hit])
            if self.scene.env_radiance is not None:
                self.escaped(P, np.flatnonzero(~hit), depth, acc)
            keep = np.flatnonzero(hit)
            lost = None
            if len(keep) < P.n:
                if self.rec is None and 8 * (P.n - len(keep)) < P.n:
                    # a few misses: cheaper to carry them, dead (β = 0), to the end of the
                    # bounce than to compact every array twice
                    lost = np.flatnonzero(~hit)
                    prim[lost] = 0
                    P.beta[:, lost] = 0
                else:
                    P = P.take(keep)
                    prim, u, v, tt = prim[keep], u[keep], v[keep], tt[keep]
            if not P.n:
                break
            surf = self.scene.surface(prim, u, v, tt, P.o, P.d)
            if lost is not None:
                surf.emitter[lost] = -1
            if self.rec:
                self.rec.vertex(depth, P.sid, surf, P.beta)
            if self.has_emitters:
                self.emitted(P, surf, depth, acc)
            if self.max_depth != -1 and depth + 1 >= self.max_depth:
                break
            frame = vec.onb(surf.ns)
            wo = vec.to_local(-P.d, *frame, surf.ns)
            groups = self._material_groups(surf.material)
            if self.any_tinted:
                surf.tint = np.take(self.tint, surf.material, axis=1)
            if self.lights.count:
                self.direct(P, surf, frame, wo, groups, depth, acc, counters)
            self.indirect(P, surf, frame, wo, groups, depth)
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
        """Rays that leave the scene see the constant environment (if any)."""
        if self.scene.env_radiance is None or len(miss) == 0:
            return
        if depth == 0 and self.hide_emitters:
            return
        delta_prev = P.delta_prev[miss]
        w = self.emission_weight(delta_prev, P.pdf_prev[miss],
                                 lambda: np.full(len(miss), self.lights.pdf_env()))
        Le = self.scene.env_radiance.astype(np.float32, copy=False).reshape(3, 1)
        value = P.beta[:, miss] * Le * w.astype(np.float32, copy=False)
        acc.deposit(P.sid[miss], value, depth + 1, "bsdf" if depth else None)
        if self.rec:
            self.rec.sky(P.sid[miss], value, w)

    def emitted(self, P, surf, depth, acc):
        """Le(x → −d) of the lights that the rays hit, weighted by the estimator's rule."""
        if depth == 0 and self.hide_emitters:
            return
        on = np.flatnonzero(surf.emitter >= 0)
        if len(on) == 0:
            return
        cos_on = -vec.dot(P.d[:, on], surf.ng[:, on])    # lights emit on the front side only
        front = cos_on > 0
        lit = on[front]
        if len(lit) == 0:
            return
        em = surf.emitter
        cos_l = np.zeros(P.n, np.float32)
        cos_l[lit] = cos_on[front]

        def pdf_light():
            # pdf_light of the point hit, had light sampling chosen it (incl. selection)
            p = np.zeros(len(lit))
            tri = np.take(self.scene.tri_light, surf.prim[lit])
            on_tri = tri >= 0
            if on_tri.any():
                p[on_tri] = self.lights.pdf_triangle(tri[on_tri], surf.t[lit][on_tri], cos_l[lit][on_tri])
            sph = surf.sphere[lit] if surf.sphere is not None else np.full(len(lit), -1)
            on_sph = np.flatnonzero(sph >= 0)
            if len(on_sph):
                ref = P.o[:, lit[on_sph]].astype(np.float64, copy=False)
                at = lit[on_sph]
                p[on_sph] = self.lights.pdf_sphere(self.scene.sphere_light[sph[on_sph]], ref,
                                                   surf.t[at], cos_l[at])
            return p

        w = self.emission_weight(P.delta_prev[lit], P.pdf_prev[lit], pdf_light)
        Le = np.take(self.emitter_radiance, em[lit], axis=1)
        value = P.beta[:, lit] * Le * w.astype(np.float32, copy=False)
        acc.deposit(P.sid[lit], value, depth + 1, "bsdf" if depth else None,
                    w if depth == 1 else None)
        if self.rec:
            self.rec.emitted(P.sid[lit], value, w)

    def emission_weight(self, delta_prev, pdf_prev, pdf_light):
        """How much of the emission a BSDF-sampled ray finds counts, per estimator.
        delta_prev is True for camera rays and after delta bounces (light sampling cannot
        produce those paths, so they always count fully)."""
        if self.estimator == "bsdf":
            return np.ones(len(delta_prev))
        if self.estimator == "nee":
            return delta_prev.astype(np.float64, copy=False)      # otherwise it was counted as direct
        if delta_prev.all():
            return np.ones(len(delta_prev))
        # mis: the BSDF strategy's weight, w_bsdf = h(pdf_bsdf, pdf_light)
        w = self.heuristic(pdf_prev.astype(np.float64, copy=False), pdf_light())
        return np.where(delta_prev, 1.0, w)

    # -- Ld: direct illumination by light sampling -----------------------------------------
    def direct(self, P, surf, frame, wo, groups, depth, acc, counters):
        """Ld ≈ f · Le · cosθ / p_ω, one light sample and one shadow ray per vertex
        (area formulation: p_ω = P(light) · p_A · r² / cosθy). Skipped at delta BSDFs, for
        lights facing away, and where the BSDF is zero."""
        smooth = [(k, idx) for k, idx in groups if not self.kernels[k].is_delta]
        if not smooth:
            return
        if len(smooth) == len(groups):          # every path is at a smooth BSDF
            sel, n = slice(None), P.n
            parts = [idx for _, idx in smooth]
        else:
            sel = np.concatenate([np.arange(P.n)[idx] for _, idx in smooth])
            n, parts, start = len(sel), [], 0
            for _, idx in smooth:
                k = len(np.arange(P.n)[idx])
                parts.append(slice(start, start + k))
                start += k
        base = 1 + DIMS_PER_BOUNCE * depth
        keys = P.key[sel]
        ls = self.lights.sample(surf.p[:, sel], rng.uniform2(keys, base),
                                rng.uniform2(keys, base + 1))
        s, t = frame
        wi_world = np.asarray(ls.wi, np.float32)
        wi = vec.to_local(wi_world, s[:, sel], t[:, sel], surf.ns[:, sel])
        # f·cosθ at the light sample, and pdf_bsdf of the same direction for the MIS weight
        f = np.empty((3, n), np.float32)
        pdf_bsdf = np.empty(n, np.float32) if self.mis else None
        for (k, idx), part in zip(smooth, parts):
            if self.mis:
                f[:, part], pdf_bsdf[part] = self.kernels[k].eval_pdf(wo[:, idx], wi[:, part])
            else:
                f[:, part] = self.kernels[k].eval(wo[:, idx], wi[:, part])
            if self.kernel_tinted[k]:
                f[:, part] *= surf.tint[:, idx]
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.mis:   # w_light = h(pdf_light, pdf_bsdf); 1 for point lights
                w = np.where(ls.delta, 1.0, self.heuristic(ls.pdf, pdf_bsdf.astype(np.float64, copy=False)))
                scale = np.where(ls.valid, w / ls.pdf, 0).astype(np.float32, copy=False)
            else:
                w = None
                scale = np.where(ls.valid, 1 / ls.pdf, 0).astype(np.float32, copy=False)
        contrib = P.beta[:, sel] * f * ls.Le * scale
        # shadow rays only where something could arrive
        live_mask = vec.max_component(contrib) > 0
        if self.rec:
            self.rec.light(P.sid[sel], ls, pdf_bsdf, w, contrib)
        live = np.flatnonzero(live_mask)
        if len(live) == 0:
            return
        if 2 * len(live) > n:
            # most rays are needed: trace them all and switch the rest off (tfar < 0 makes a
            # ray inactive in Embree, at no cost), which saves gathering every array
            blocked = self._shadow(surf.p[:, sel], surf.ng[:, sel], surf.mag[sel], wi_world,
                                   ls.target, ls.wi, ls.finite, n, counters, ~live_mask,
                                   None if surf.inset is None else surf.inset[sel])
            blocked = blocked[live]
        else:
            at = sel[live] if not isinstance(sel, slice) else live
            blocked = self._shadow(surf.p[:, at], surf.ng[:, at], surf.mag[at], wi_world[:, live],
                                   ls.target[:, live], ls.wi[:, live],
                                   ls.finite if ls.finite is True else np.broadcast_to(ls.finite, (n,))[live],
                                   len(live), counters, None,
                                   None if surf.inset is None else surf.inset[at])
        counters.shadow_rays += len(live)
        free = live[~blocked]
        sids = P.sid[sel]
        if self.rec:
            self.rec.shadow(sids[live], blocked, contrib[:, live])
        acc.deposit(sids[free], contrib[:, free], depth + 2, "light",
                    w[free] if depth == 0 and w is not None else None)

    def _shadow(self, p, ng, mag, wi, target, wi64, finite, n, counters, off, inset):
        """Occlusion of the segments from p (offset off the surface) to the light samples;
        rays marked `off` are not traced (reported blocked)."""
        origin = self.scene.spawn(p, ng, mag, wi, inset)
        if finite is True:
            direction = np.asarray(target - origin, np.float32)
            tfar = np.ones(n, np.float32)
        else:
            finite = np.broadcast_to(finite, (n,))
            direction = np.where(finite, target - origin, wi64).astype(np.float32, copy=False)
            tfar = np.where(finite, np.float32(1.0), SHADOW_FAR).astype(np.float32, copy=False)
        if off is not None:
            tfar[off] = -1.0
        t0 = time.perf_counter()
        blocked = self.scene.occluded(origin, direction, tfar)
        counters.embree_seconds += time.perf_counter() - t0
        return blocked

    # -- Li: the indirect estimator continues the path by sampling the BSDF ----------------
    def indirect(self, P, surf, frame, wo, groups, depth):
        """Sample wi from the BSDF: β ← β · f·cosθ / p, and spawn the next ray."""
        base = 1 + DIMS_PER_BOUNCE * depth
        u1, u2 = rng.uniform2(P.key, base + 2)
        # the third dimension only chooses between reflection and refraction
        u3 = rng.uniform2(P.key, base + 3)[0] if self.needs_u3 else u1
        if len(groups) == 1 and isinstance(groups[0][1], slice):     # one kernel: no scatter
            k = groups[0][0]
            bs = self.kernels[k].sample(wo, u1, u2, u3)
            wi, weight = bs.wi, bs.weight
            if self.kernel_tinted[k]:
                weight = weight * surf.tint
            P.pdf_prev, P.delta_prev = bs.pdf, bs.delta
            if bs.eta is not None:
                P.eta2 = P.eta2 * (bs.eta * bs.eta)
        else:
            wi = np.empty_like(wo)
            weight = np.empty_like(P.beta)
            for k, idx in groups:
                bs = self.kernels[k].sample(wo[:, idx], u1[idx], u2[idx], u3[idx])
                wi[:, idx] = bs.wi
                weight[:, idx] = bs.weight
                if self.kernel_tinted[k]:
                    weight[:, idx] *= surf.tint[:, idx]
                P.pdf_prev[idx] = bs.pdf
                P.delta_prev[idx] = bs.delta
                if bs.eta is not None:
                    P.eta2[idx] *= bs.eta * bs.eta
        s, t = frame
        d = vec.normalize(vec.to_world(wi, s, t, surf.ns)).astype(np.float32, copy=False)
        P.beta *= weight
        if self.rec:
            self.rec.bsdf(P.sid, d, P.pdf_prev, P.delta_prev, weight)
        P.d = d
        P.o = self.scene.spawn(surf.p, surf.ng, surf.mag, d, surf.inset)

    def russian_roulette(self, P, depth):
        """Survive with q = clamp(max(β)·η², 0.05, 0.95); survivors carry β/q (unbiased)."""
        _, u = rng.uniform2(P.key, 1 + DIMS_PER_BOUNCE * depth + 3)
        q = np.clip(vec.max_component(P.beta) * P.eta2, RR_MIN, RR_MAX).astype(np.float32, copy=False)
        survive = u < q
        P.beta /= q
        if self.rec:
            self.rec.roulette(P.sid, q, survive)
        return survive

    def _build_kernels(self, materials, hemisphere):
        """Materials that differ only by a colour share one BSDF kernel: every diffuse
        material is the white diffuse BSDF tinted by its reflectance (f is linear in ρ), so
        a Cornell box is one group of paths, not three."""
        kernels, tints, of_material = {}, [], []
        for m, desc in enumerate(materials):
            if desc is not None and desc.type == "diffuse":
                key = "diffuse"
                tint = np.asarray(desc.params["reflectance"], np.float32)
                if key not in kernels:
                    kernels[key] = make_bsdf(desc.__class__("diffuse", {"reflectance": np.ones(3)},
                                                            desc.source), hemisphere)
            else:
                key = m
                tint = np.ones(3, np.float32)
                kernels[key] = self.bsdfs[m]
            of_material.append(list(kernels).index(key))
            tints.append(tint)
        self.kernels = list(kernels.values())
        self.kernel_of_material = np.array(of_material or [0], np.int32)
        self.tint = np.array(tints or [np.ones(3)], np.float32).T.copy()       # (3, M)
        #: per kernel: None when every material of it has the same tint (then it is folded
        #: into the kernel's own colour), else True: gather the tint per path
        self.kernel_tinted = []
        for k in range(len(self.kernels)):
            ms = np.flatnonzero(self.kernel_of_material == k)
            t = self.tint[:, ms]
            same = np.allclose(t, t[:, :1])
            if same and len(ms) and materials[ms[0]] is not None and materials[ms[0]].type == "diffuse":
                self.kernels[k] = self.bsdfs[ms[0]]                  # one colour: no gather
            self.kernel_tinted.append(not same)
        used = np.unique(self.kernel_of_material[self.scene.used_materials]) \
            if self.scene.used_materials else np.zeros(0, int)
        self.used_kernels = [int(k) for k in used]
        self.any_tinted = any(self.kernel_tinted[k] for k in self.used_kernels)
        self.needs_u3 = any(self.kernels[k].name == "dielectric" for k in self.used_kernels)

    def _material_groups(self, material):
        """[(kernel, paths)] for the BSDF kernels present: a slice when one kernel serves
        every path (no gathers at all)."""
        used = self.used_kernels
        if len(used) == 1:
            return [(used[0], slice(None))]
        kernel = np.take(self.kernel_of_material, material)
        groups = []
        for k in used:
            idx = np.flatnonzero(kernel == k)
            if len(idx):
                groups.append((k, idx if len(idx) < len(material) else slice(None)))
        return groups


class _Paths:
    """The state of the alive paths, structure of arrays."""
    __slots__ = ("sid", "key", "o", "d", "beta", "pdf_prev", "delta_prev", "eta2")

    def __init__(self, **kw):
        for k, v in kw.items():
            setattr(self, k, v)

    @property
    def n(self):
        return len(self.sid)

    def take(self, idx):
        """Compaction: keep only the paths idx (one np.take per array)."""
        return _Paths(sid=self.sid[idx], key=self.key[idx], o=np.take(self.o, idx, 1),
                      d=np.take(self.d, idx, 1), beta=np.take(self.beta, idx, 1),
                      pdf_prev=self.pdf_prev[idx], delta_prev=self.delta_prev[idx],
                      eta2=self.eta2[idx])


class _Accumulator:
    """Per-sample radiance of a chunk, plus the optional split buffers."""

    def __init__(self, n, buffers):
        self.L = np.zeros((3, n))
        self.buffers = {}
        for b in ("emitted", "direct", "indirect"):
            if b in buffers:
                self.buffers[b] = np.zeros((3, n))
        if "bounces" in buffers:
            for k in range(MAX_BOUNCE_BUFFERS):
                self.buffers[f"bounce{k}"] = np.zeros((3, n))
        if "strategies" in buffers:
            for b in ("strategy_light", "strategy_bsdf", "weight_light", "weight_bsdf",
                      "count_light", "count_bsdf"):
                self.buffers[b] = np.zeros((3, n))

    def deposit(self, sid, value, length, strategy=None, weight=None):
        """Add contributions of paths with `length` segments (sid unique within a call)."""
        self.L[:, sid] += value
        if not self.buffers:
            return
        part = "emitted" if length == 1 else "direct" if length == 2 else "indirect"
        if part in self.buffers:
            self.buffers[part][:, sid] += value
        key = f"bounce{length - 1}"
        if key in self.buffers:
            self.buffers[key][:, sid] += value
        if strategy and f"strategy_{strategy}" in self.buffers:
            self.buffers[f"strategy_{strategy}"][:, sid] += value
            if weight is not None:
                # first-vertex MIS weights and how many samples carried one: their ratio is
                # the mean weight of the strategy in each pixel (Veach's figure)
                self.buffers[f"weight_{strategy}"][:, sid] += np.asarray(weight, np.float64)
                self.buffers[f"count_{strategy}"][:, sid] += 1.0
