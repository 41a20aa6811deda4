"""The path inspector: every step of a few sample paths of one pixel, for the viewer.

inspect_pixel() traces samples 0, 1, ... of a pixel with exactly the random numbers the
render uses, so the paths shown are paths of the image. For each vertex it reports where
the path went, each of its light samples (pdf_light, pdf_bsdf, the MIS weight, shadow ray)
and each of its BSDF samples (direction, pdf, delta; for the first vertex's samples beyond
the one the path goes on with, the emission each finds), the Russian roulette decision and
what the vertex added. Every weight comes with the other strategy's weight at the same
point (eq. 16.4: had the BSDF drawn the light sample's point, or light sampling the point a
BSDF sample found), so that a point's weights can be seen to sum to one — and not to, under
the mistakes that break MIS.
"""
from __future__ import annotations

import numpy as np

from . import vec
from .integrator import PathTracer
from .wavefront import Counters, Recorder


def _v(x):
    return [float(c) for c in np.asarray(x).ravel()]


class InspectedTracer(PathTracer):
    """The path tracer of the inspector: the same estimator, which also hands the recorder
    what its weights were made of: the pdfs behind each emission weight, the BSDF samples
    beyond the first (their directions), and the other strategy's weight at each point."""

    def emission_weight(self, delta_prev, pdf_prev, pdf_light, depth):
        seen = []

        def remembered():
            seen.append(np.asarray(pdf_light(), np.float64))
            return seen[0]

        w = super().emission_weight(delta_prev, pdf_prev, remembered, depth)
        if not seen and self.lights.count:
            remembered()
        pl = seen[0] if seen else np.zeros(len(delta_prev))
        other = self.light_weight_at(delta_prev, pdf_prev, pl, depth - 1)
        self.rec.found_weights(pl, np.asarray(pdf_prev, np.float64), other)
        return w

    def light_weight_at(self, delta_prev, pdf_bsdf, pdf_light, depth):
        """The light strategy's weight at points a BSDF sample of the vertex at `depth`
        found: what light_sample would have weighted them with (0 where it cannot draw
        them: after a delta bounce, without light samples)."""
        n_l, n_b = self.split_at(depth)
        n = len(delta_prev)
        if self.estimator == "bsdf" or n_l == 0:
            return np.zeros(n)
        if self.mis and n_b and self.mistake != "no-mis-weights":
            w = self.light_weight(np.zeros(n, bool), pdf_light, pdf_bsdf, depth)
        else:
            w = np.ones(n)
        return np.where(delta_prev, 0.0, w)

    def bsdf_weight_at(self, delta_light, pdf_light, pdf_bsdf, depth):
        """The BSDF strategy's weight at a light sample's points, drawn at the vertex at
        `depth`: emission_weight of a ray of its BSDF samples arriving there (0 for delta
        lights, which no BSDF sample finds)."""
        n = len(pdf_light)
        pb = np.zeros(n) if pdf_bsdf is None else np.asarray(pdf_bsdf, np.float64)
        w = PathTracer.emission_weight(self, np.zeros(n, bool), pb, lambda: pdf_light, depth + 1)
        return np.where(np.broadcast_to(delta_light, (n,)), 0.0, w)

    def light_sample(self, P, x, at, j, acc, counters):
        self.rec.at_depth = x.ctx.depth
        super().light_sample(P, x, at, j, acc, counters)

    def sample_bsdf(self, P, x, j):
        bs, weight = super().sample_bsdf(P, x, j)
        if j:                                   # the first vertex's BSDF samples 2 .. n_b
            d = vec.normalize(vec.to_world(bs.wi, *x.frame, x.surf.ns))
            self.rec.further_bsdf(P.sid, d, bs.pdf, bs.delta, weight, j)
        return bs, weight


class PathRecorder(Recorder):
    """Collects what the integrator reports, per sample id (a few samples only)."""
    every_vertex = True

    def __init__(self, n, tracer: InspectedTracer):
        self.paths = [{"vertices": [], "escaped": False} for _ in range(n)]
        self.depth = 0
        self.at_depth = 0
        self.tracer = tracer
        self.pending = None          # the pdfs behind the emission weights about to be told

    def _last(self, sid):
        return self.paths[sid]["vertices"][-1]

    def found_weights(self, pdf_light, pdf_bsdf, other):
        self.pending = (pdf_light, pdf_bsdf, other)

    def _found(self, i, value, w):
        """What a BSDF sample found: its emission, its weight and the light strategy's."""
        pl, pb, other = self.pending if self.pending is not None else (None, None, None)
        return {"emitted": _v(value), "weight": float(w),
                "pdf_light": None if pl is None else float(pl[i]),
                "pdf_bsdf": None if pb is None else float(pb[i]),
                "weight_light": None if other is None else float(other[i])}

    def escaped(self, sids, miss):
        for sid in sids[miss]:
            self.paths[sid]["escaped"] = True

    def sky(self, sids, value, w):
        for i, sid in enumerate(sids):
            f = self._found(i, value[:, i], w[i])
            self.paths[sid]["sky"] = {"added": f["emitted"], **f}

    def vertex(self, depth, sids, surf, beta):
        self.depth = depth
        for i, sid in enumerate(sids):
            self.paths[sid]["vertices"].append({
                "depth": depth, "position": _v(surf.p[:, i]), "normal": _v(surf.ns[:, i]),
                "material_index": int(surf.material[i]), "throughput": _v(beta[:, i]),
                "emitted": [0.0, 0.0, 0.0], "emission_weight": None, "emission_weight_light": None,
                "light_sample": None, "light_samples": [], "bsdf_sample": None,
                "bsdf_samples": [], "rr": None, "added": [0.0, 0.0, 0.0]})

    def _add(self, sid, value):
        vtx = self._last(sid)
        vtx["added"] = [a + float(b) for a, b in zip(vtx["added"], value)]

    def emitted(self, sids, value, w):
        for i, sid in enumerate(sids):
            vtx = self._last(sid)
            f = self._found(i, value[:, i], w[i])
            vtx["emitted"] = f["emitted"]
            vtx["emission_weight"] = f["weight"]
            vtx["emission_weight_light"] = f["weight_light"]
            self._add(sid, value[:, i])

    def light(self, sids, ls, pdf_bsdf, w, contrib):
        shape = ls.pdf.shape
        delta = np.broadcast_to(ls.delta, shape)
        other = self.tracer.bsdf_weight_at(delta, np.asarray(ls.pdf_light, np.float64), pdf_bsdf,
                                           self.at_depth)
        for i, sid in enumerate(sids):
            vtx = self._last(sid)
            sample = {
                "position": _v(ls.target[:, i]) if np.broadcast_to(ls.finite, shape)[i] else None,
                "direction": _v(ls.wi[:, i]), "pdf_light": float(ls.pdf_light[i]),
                "pdf_bsdf": None if pdf_bsdf is None else float(pdf_bsdf[i]),
                "weight": 1.0 if w is None else float(w[i]), "weight_bsdf": float(other[i]),
                "delta_light": bool(delta[i]),
                "valid": bool(np.broadcast_to(ls.valid, shape)[i]),
                "shadow_ray": False, "occluded": None, "added": [0.0, 0.0, 0.0]}
            vtx["light_samples"].append(sample)
            if vtx["light_sample"] is None:
                vtx["light_sample"] = sample           # the first, as before

    def shadow(self, sids, live, blocked, contrib):
        for i, j in enumerate(live):
            s = self._last(sids[j])["light_samples"][-1]
            s["shadow_ray"] = True
            s["occluded"] = bool(blocked[i])
            if not blocked[i]:
                s["added"] = _v(contrib[:, j])
                self._add(sids[j], contrib[:, j])

    def bsdf(self, sids, d, pdf, delta, weight):
        for i, sid in enumerate(sids):
            vtx = self._last(sid)
            sample = {"direction": _v(d[:, i]), "pdf_bsdf": float(pdf[i]), "delta": bool(delta[i]),
                      "weight": _v(weight[:, i]), "continues": True, "found": None}
            vtx["bsdf_sample"] = sample
            vtx["bsdf_samples"].insert(0, sample)       # the one the path goes on with first

    def further_bsdf(self, sids, d, pdf, delta, weight, j):
        for i, sid in enumerate(sids):
            self._last(sid)["bsdf_samples"].append({
                "direction": _v(d[:, i]), "pdf_bsdf": float(pdf[i]), "delta": bool(delta[i]),
                "weight": _v(weight[:, i]), "continues": False, "found": None, "escaped": False,
                "added": [0.0, 0.0, 0.0]})

    def roulette(self, sids, q, survive):
        for i, sid in enumerate(sids):
            self._last(sid)["rr"] = {"q": float(q[i]), "survived": bool(survive[i])}

    def further(self):
        return FurtherSamples(self)


class FurtherSamples(Recorder):
    """A vertex's light samples 2 .. n_l and BSDF samples 2 .. n_b: each listed in full
    beside the first ('light_samples', 'bsdf_samples'), what they add counted in the
    vertex's total ('added', and 'further_samples' for theirs)."""

    def __init__(self, paths: PathRecorder):
        self.paths = paths

    def _add(self, sid, value):
        vtx = self.paths._last(sid)
        vtx["further_samples"] = [a + float(b) for a, b in zip(vtx.get("further_samples", [0.0] * 3), value)]
        self.paths._add(sid, value)

    def light(self, sids, ls, pdf_bsdf, w, contrib):
        self.paths.light(sids, ls, pdf_bsdf, w, contrib)

    def shadow(self, sids, live, blocked, contrib):
        self.paths.shadow(sids, live, blocked, contrib)
        for i, j in enumerate(live):
            if not blocked[i]:
                vtx = self.paths._last(sids[j])
                vtx["further_samples"] = [a + float(b) for a, b in
                                          zip(vtx.get("further_samples", [0.0] * 3), contrib[:, j])]

    def escaped(self, sids, miss):
        for sid in sids[miss]:
            self.paths._last(sid)["bsdf_samples"][-1]["escaped"] = True

    def emitted(self, sids, value, w):
        for i, sid in enumerate(sids):
            sample = self.paths._last(sid)["bsdf_samples"][-1]
            sample["found"] = self.paths._found(i, value[:, i], w[i])
            sample["added"] = _v(value[:, i])
            self._add(sid, value[:, i])

    sky = emitted


def inspect_pixel(scene, settings, x: int, y: int, n_paths: int = 4, seed: int | None = None):
    """The first n_paths samples of pixel (x, y) (column, row from the top), step by step."""
    tracer = InspectedTracer(scene, settings if seed is None else settings.replace(seed=seed))
    cam = tracer.camera
    if not (0 <= x < cam.width and 0 <= y < cam.height):
        raise ValueError(f"pixel ({x}, {y}) is outside the {cam.width}x{cam.height} image")
    n_paths = int(max(1, min(n_paths, 64)))
    P = cam.width * cam.height
    pixel = np.full(n_paths, y * cam.width + x, np.int64)
    rand = tracer.sampler.samples(tracer.s.seed, np.arange(n_paths), pixel, P)   # pass k of this pixel
    rec = PathRecorder(n_paths, tracer)
    acc = tracer.trace(rand, pixel, Counters(), recorder=rec)
    cam_pos = cam.origin
    names = [getattr(b, "name", "?") for b in tracer.bsdfs]
    out = []
    for k, path in enumerate(rec.paths):
        for vtx in path["vertices"]:
            vtx["material"] = names[vtx["material_index"]] if names else "?"
            vtx["screen"] = _screen(cam, vtx["position"])
            for ls in vtx["light_samples"]:
                if ls["position"] is not None:
                    ls["screen"] = _screen(cam, ls["position"])
        path.update({"pixel": [x, y], "sample": k, "radiance": _v(acc.L[:, k]),
                     "camera": _v(cam_pos), "camera_screen": [x + 0.5, y + 0.5]})
        out.append(path)
    return out


def _screen(cam, p):
    sx, sy, front = cam.project(np.asarray(p, np.float64).reshape(3, 1))
    return [float(sx[0]), float(sy[0])] if front[0] else None
