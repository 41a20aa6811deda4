"""The speed machinery under the integrator: what makes the estimators run as a few large
numpy steps per bounce, kept apart from their maths (integrator.py).

  Paths         the alive paths as a structure of arrays, and their compaction
  extend        the extension rays of a bounce, in one Embree call (counted and timed)
  arrive        the rays that hit something and their surfaces (the misses dropped)
  Accumulator   per-sample radiance and the optional split buffers
  (materials.py: the BSDF kernels and the groups of paths that share one)
  occluded      the shadow rays of a bounce, in one Embree call
  Counters      rays by kind, paths alive per bounce, time in Embree
  Recorder      what the path tracer tells the path inspector (inspect.py); NO_RECORDER,
                the one a render uses, does nothing

Columns of (3, N) arrays are gathered and scattered with vec.cols and vec.put_cols.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .lights import LightContext
from .settings import MAX_BOUNCE_BUFFERS
from .vec import cols, put_cols

if TYPE_CHECKING:
    from .materials import Smooth

SHADOW_FAR = np.float32(3.0e38)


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

    def __getstate__(self):             # (sent back from worker processes, without the lock)
        state = self.__dict__.copy()
        del state["_lock"]
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._lock = threading.Lock()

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


class Paths:
    """The state of the alive paths, structure of arrays. sid: each path's sample in the wave;
    rand: the wave's random numbers (one object for all its paths: rand.uniform2(sid, dim)).
    Each path's ray leaves a vertex and keeps its light context (ctx), for the pdf of the
    light the ray may find (pbrt's prevIntrCtx): ctx.p is where the ray starts, just off that
    vertex (o); the normal is not carried (ctx.n None), as no selection policy weighs it (one
    that does carries it here)."""
    __slots__ = ("sid", "rand", "ctx", "d", "beta", "pdf_prev", "delta_prev", "eta2")

    def __init__(self, **kw):
        for k, v in kw.items():
            setattr(self, k, v)

    @classmethod
    def start(cls, rand, o, d) -> "Paths":
        """Camera rays from o along d (3, N) of the samples of rand, throughput 1, as after a
        delta bounce."""
        n = rand.n
        return cls(sid=np.arange(n, dtype=np.int32), rand=rand,
                   ctx=LightContext(o, None, None, -1), d=d, beta=np.ones((3, n), np.float32),
                   pdf_prev=np.zeros(n, np.float32), delta_prev=np.ones(n, bool),
                   eta2=np.ones(n, np.float32))

    @property
    def n(self):
        return len(self.sid)

    @property
    def o(self):
        """(3, N) where the rays start."""
        return self.ctx.p

    def take(self, idx):
        """Compaction: keep only the paths idx (one np.take per array)."""
        return Paths(sid=self.sid[idx], rand=self.rand, ctx=self.ctx.cols(idx),
                     d=np.take(self.d, idx, 1), beta=np.take(self.beta, idx, 1),
                     pdf_prev=self.pdf_prev[idx], delta_prev=self.delta_prev[idx],
                     eta2=self.eta2[idx])

    def branch(self, d, beta, bs, ctx) -> "Paths":
        """Rays of the same samples along other directions d (BSDF samples bs), for the
        further BSDF samples of a vertex (the path itself goes on from its first)."""
        return Paths(sid=self.sid, rand=self.rand, ctx=ctx, d=d, beta=beta, pdf_prev=bs.pdf,
                     delta_prev=bs.delta, eta2=self.eta2)

    def keep(self, alive):
        """The paths where alive (N,) bool is True (compacted only if some died)."""
        idx = np.flatnonzero(alive)
        return self if len(idx) == self.n else self.take(idx)


def extend(scene, P, counters, camera_tfar=None, bounce=True):
    """Where the rays of the paths P first hit the scene: (prim, u, v, t), prim −1 for a
    miss; one Embree call, counted (camera rays if camera_tfar, their far clip, is given;
    extension rays else) and timed; the paths alive at a bounce are counted if `bounce`
    (not for the further BSDF samples of a vertex)."""
    if bounce:
        counters.paths_alive.append(P.n)
    if camera_tfar is not None:
        counters.camera_rays += P.n
    else:
        counters.extension_rays += P.n
    t0 = time.perf_counter()
    hits = scene.intersect(P.o, P.d, camera_tfar)
    counters.embree_seconds += time.perf_counter() - t0
    return hits


def arrive(scene, P, hits, compact_always=False):
    """The paths whose rays hit something and the surface records of their hits (misses
    dropped). A few misses are cheaper to carry, dead (β = 0, prim 0, no emitter), to the
    end of the bounce than to compact every array twice, unless compact_always."""
    prim, u, v, t = hits
    hit = prim >= 0
    keep = np.flatnonzero(hit)
    lost = None
    if len(keep) < P.n:
        if not compact_always and 8 * (P.n - len(keep)) < P.n:
            lost = np.flatnonzero(~hit)
            prim[lost] = 0
            put_cols(P.beta, lost, 0)
        else:
            P, hits = P.take(keep), (prim[keep], u[keep], v[keep], t[keep])
    if not P.n:
        return P, None
    surf = scene.surface(*hits, P.o, P.d)
    if lost is not None:
        surf.emitter[lost] = -1
    return P, surf


class Accumulator:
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
        scatter_add(self.L, sid, value)
        if not self.buffers:
            return
        part = "emitted" if length == 1 else "direct" if length == 2 else "indirect"
        if part in self.buffers:
            scatter_add(self.buffers[part], sid, value)
        key = f"bounce{length - 1}"
        if key in self.buffers:
            scatter_add(self.buffers[key], sid, value)
        if strategy and f"strategy_{strategy}" in self.buffers:
            scatter_add(self.buffers[f"strategy_{strategy}"], sid, value)
            if weight is not None:
                # first-vertex MIS weights and how many samples carried one: their ratio is
                # the mean weight of the strategy in each pixel (Veach's figure)
                self.buffers[f"weight_{strategy}"][:, sid] += np.asarray(weight, np.float64)
                self.buffers[f"count_{strategy}"][:, sid] += 1.0


def scatter_add(buf, sid, value):
    """buf[:, sid] += value for unique sid, one row at a time: a 1-D gather, add and
    scatter per channel is several times faster than the 2-D fancy index."""
    sid = np.asarray(sid, np.intp)             # converted once, not at every index
    for row, v in zip(buf, value):
        row[sid] = row[sid] + v


def occluded(scene, spawn, surf, at: "Smooth", ls, wi, live, counters):
    """V = 0 where something lies between the shading points at.sel and their light
    samples ls (wi: the float32 directions), for the samples `live` only; spawn(p, ng, mag,
    wi, inset) gives the shadow rays' origins."""
    sel, n = at.sel, at.n
    inset = surf.inset
    if 2 * len(live) > n:
        # most rays are needed: trace them all and switch the rest off (tfar < 0 makes a
        # ray inactive in Embree, at no cost), which saves gathering every array
        off = np.ones(n, bool)
        off[live] = False
        blocked = shadow_rays(scene, spawn, at.of(surf.p), at.of(surf.ng), at.of(surf.mag), wi,
                              ls.target, ls.wi, ls.finite, n, counters, off,
                              None if inset is None else at.of(inset))[live]
    else:
        on = sel[live] if not isinstance(sel, slice) else live
        finite = ls.finite if ls.finite is True else np.broadcast_to(ls.finite, (n,))[live]
        blocked = shadow_rays(scene, spawn, cols(surf.p, on), cols(surf.ng, on), surf.mag[on],
                              cols(wi, live), cols(ls.target, live), cols(ls.wi, live), finite,
                              len(live), counters,
                              None, None if inset is None else inset[on])
    counters.shadow_rays += len(live)
    return blocked


def shadow_rays(scene, spawn, p, ng, mag, wi, target, wi64, finite, n, counters, off, inset):
    """Occlusion of the segments from p (offset off the surface by spawn) to the light
    samples; rays marked `off` are not traced (reported blocked)."""
    origin = spawn(p, ng, mag, wi, inset)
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
    blocked = scene.occluded(origin, direction, tfar)
    counters.embree_seconds += time.perf_counter() - t0
    return blocked


class Recorder:
    """What the path tracer reports of every step of every path, for the path inspector
    (inspect.PathRecorder records it; this one, NO_RECORDER, does nothing). sids are the
    paths' sample ids; where a step concerns some of them, the indices among sids."""
    #: True: the misses of a bounce leave the wave at once, so that every vertex reported
    #: is a vertex of a path (arrive's compact_always)
    every_vertex = False

    def escaped(self, sids, miss):
        pass

    def sky(self, sids, value, w):
        pass

    def vertex(self, depth, sids, surf, beta):
        pass

    def emitted(self, sids, value, w):
        pass

    def light(self, sids, ls, pdf_bsdf, w, contrib):
        pass

    def shadow(self, sids, live, blocked, contrib):
        pass

    def bsdf(self, sids, d, pdf, delta, weight):
        pass

    def roulette(self, sids, q, survive):
        pass

    def further(self) -> "Recorder":
        """The recorder of a vertex's further samples of a split (light samples 2 .. n_l,
        BSDF samples 2 .. n_b): the inspector adds what they bring to the vertex."""
        return self


NO_RECORDER = Recorder()
