"""The speed machinery under the integrator: what makes the estimators run as a few large
numpy steps per bounce, kept apart from their maths (integrator.py).

  Paths         the alive paths as a structure of arrays, and their compaction
  Accumulator   per-sample radiance and the optional split buffers
  Materials     BSDF kernels per material and the groups of paths that share one
  occluded      the shadow rays of a bounce, in one Embree call
  Counters      rays by kind, paths alive per bounce, time in Embree

Columns of (3, N) arrays are gathered and scattered with vec.cols and vec.put_cols.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np

from .bsdfs import REGISTRY, BSDFSample, make_bsdf
from .settings import MAX_BOUNCE_BUFFERS
from .vec import cols, put_cols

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
        return Paths(sid=self.sid[idx], key=self.key[idx], o=np.take(self.o, idx, 1),
                     d=np.take(self.d, idx, 1), beta=np.take(self.beta, idx, 1),
                     pdf_prev=self.pdf_prev[idx], delta_prev=self.delta_prev[idx],
                     eta2=self.eta2[idx])


def drop_misses(P, hits, compact_always):
    """The paths whose rays hit something, and hits (prim, u, v, t) to match. A few misses
    are cheaper to carry, dead (β = 0, prim 0), to the end of the bounce than to compact
    every array twice: those come back as `lost` (else None)."""
    prim, u, v, t = hits
    hit = prim >= 0
    keep = np.flatnonzero(hit)
    if len(keep) == P.n:
        return P, hits, None
    if not compact_always and 8 * (P.n - len(keep)) < P.n:
        lost = np.flatnonzero(~hit)
        prim[lost] = 0
        put_cols(P.beta, lost, 0)
        return P, hits, lost
    return P.take(keep), (prim[keep], u[keep], v[keep], t[keep]), None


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


class Smooth(NamedTuple):
    """The paths at non-delta BSDFs (where light sampling applies), gathered by kernel."""
    sel: slice | np.ndarray     # which paths (a slice: all of them)
    n: int
    groups: list                # [(kernel, paths)] as in Materials.groups
    parts: list                 # where each group lies within sel

    def of(self, a):
        """The entries of a (last axis) at the paths sel."""
        return cols(a, self.sel)


class Materials:
    """The BSDF kernels that the paths' materials use. Materials that differ only by their
    tint parameter (a colour that f is linear in, e.g. a diffuse reflectance) share one
    kernel, tinted per path: a Cornell box is one group of paths, not three. A textured
    tint parameter is such a colour too, looked up per path at the hit's uv (tint_at)."""

    def __init__(self, materials, bsdfs, used_materials, hemisphere):
        kernels, tints, of_material, shared = {}, [], [], set()
        #: material -> the texture of its tint parameter
        self.textures = {}
        for m, desc in enumerate(materials):
            param = None if desc is None else bsdfs[m].tint_param
            if param is not None:
                key = (desc.type, param)
                tint = np.asarray(desc.params[param], np.float32)
                if param in desc.textures:
                    self.textures[m] = desc.textures[param]
                if key not in kernels:
                    white = replace(desc, params={**desc.params, param: np.ones(3)})
                    kernels[key] = make_bsdf(white, hemisphere)
                shared.add(key)
            else:
                key = m
                tint = np.ones(3, np.float32)
                kernels[key] = bsdfs[m]
                inner = desc.nested[0] if desc is not None and len(desc.nested) == 1 else None
                if inner is not None and inner.textures:
                    # twosided around one textured BSDF: f is linear in the texture as well
                    p = REGISTRY[inner.type].tint_param
                    self.textures[m] = inner.textures[p]
                    white = replace(inner, params={**inner.params, p: np.ones(3)})
                    kernels[key] = make_bsdf(replace(desc, nested=[white]), hemisphere)
            of_material.append(list(kernels).index(key))
            tints.append(tint)
        self.kernels = list(kernels.values())
        self.kernel_of_material = np.array(of_material or [0], np.int32)
        self.tint = np.array(tints or [np.ones(3)], np.float32).T.copy()       # (3, M)
        #: per kernel: False when every material of it has the same tint (then it is folded
        #: into the kernel's own colour), else True: gather the tint per path
        self.tinted = []
        for k, key in enumerate(kernels):
            ms = np.flatnonzero(self.kernel_of_material == k)
            t = self.tint[:, ms]
            same = np.allclose(t, t[:, :1]) and not any(int(m) in self.textures for m in ms)
            if same and key in shared:
                self.kernels[k] = bsdfs[ms[0]]                  # one colour: no gather
            self.tinted.append(not same)
        used = np.unique(self.kernel_of_material[used_materials]) if used_materials else np.zeros(0, int)
        self.used = [int(k) for k in used]
        self.any_tinted = any(self.tinted[k] for k in self.used)
        self.needs_third_random = any(self.kernels[k].needs_third_random for k in self.used)

    def tint_at(self, material, uv):
        """(3, n) the tint of each path: its material's colour, or its texture at uv."""
        tint = np.take(self.tint, material, axis=1)
        for m, texture in self.textures.items():
            on = np.flatnonzero(material == m)
            if len(on):
                tint[:, on] = texture.eval(uv[:, on])
        return tint

    def groups(self, material):
        """[(kernel, paths)] for the kernels present: a slice when one kernel serves every
        path (no gathers at all)."""
        if len(self.used) == 1:
            return [(self.used[0], slice(None))]
        kernel = np.take(self.kernel_of_material, material)
        groups = []
        for k in self.used:
            idx = np.flatnonzero(kernel == k)
            if len(idx):
                groups.append((k, idx if len(idx) < len(material) else slice(None)))
        return groups

    def smooth(self, groups, n) -> Smooth | None:
        """The paths at non-delta kernels, or None if there are none."""
        smooth = [(k, idx) for k, idx in groups if not self.kernels[k].is_delta]
        if not smooth:
            return None
        if len(smooth) == len(groups):          # every path is at a smooth BSDF
            return Smooth(slice(None), n, smooth, [idx for _, idx in smooth])
        sel = np.concatenate([idx for _, idx in smooth])
        parts, start = [], 0
        for _, idx in smooth:
            parts.append(slice(start, start + len(idx)))
            start += len(idx)
        return Smooth(sel, len(sel), smooth, parts)

    def eval(self, at: Smooth, wo, wi, tint, with_pdf):
        """f·cosθ for the directions wi (3, at.n) and, with_pdf, pdf_bsdf of the same."""
        f = np.empty((3, at.n), np.float32)
        pdf = np.empty(at.n, np.float32) if with_pdf else None
        for (k, idx), part in zip(at.groups, at.parts):
            if with_pdf:
                f[:, part], pdf[part] = self.kernels[k].eval_pdf(cols(wo, idx), wi[:, part])
            else:
                f[:, part] = self.kernels[k].eval(cols(wo, idx), wi[:, part])
            if self.tinted[k]:
                f[:, part] *= cols(tint, idx)
        return f, pdf

    def sample(self, groups, wo, u1, u2, u3, tint) -> BSDFSample:
        """One BSDF sample per path, each from its own kernel (weight tinted)."""
        if len(groups) == 1 and isinstance(groups[0][1], slice):     # one kernel: no scatter
            k = groups[0][0]
            bs = self.kernels[k].sample(wo, u1, u2, u3)
            return bs._replace(weight=bs.weight * tint) if self.tinted[k] else bs
        n = wo.shape[1]
        wi, weight = np.empty_like(wo), np.empty((3, n), np.float32)
        pdf, delta, eta = np.empty(n, np.float32), np.empty(n, bool), None
        for k, idx in groups:
            bs = self.kernels[k].sample(cols(wo, idx), u1[idx], u2[idx], u3[idx])
            put_cols(wi, idx, bs.wi)
            put_cols(weight, idx, bs.weight * cols(tint, idx) if self.tinted[k] else bs.weight)
            pdf[idx] = bs.pdf
            delta[idx] = bs.delta
            if bs.eta is not None:
                if eta is None:
                    eta = np.ones(n, np.float32)
                eta[idx] = bs.eta
        return BSDFSample(wi, weight, pdf, delta, eta)


def occluded(scene, spawn, surf, at: Smooth, ls, wi, live, counters):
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
