"""The path inspector: every step of a few sample paths of one pixel, for the viewer.

inspect_pixel() traces samples 0, 1, ... of a pixel with exactly the random numbers the
render uses, so the paths shown are paths of the image. For each vertex it reports where
the path went, the light sample (pdf_light, pdf_bsdf, MIS weight, shadow ray), the BSDF
sample (direction, pdf, delta), the Russian roulette decision and what the vertex added.
"""
from __future__ import annotations

import numpy as np

from .integrator import PathTracer
from .wavefront import Counters, Recorder


def _v(x):
    return [float(c) for c in np.asarray(x).ravel()]


class PathRecorder(Recorder):
    """Collects what the integrator reports, per sample id (a few samples only)."""
    every_vertex = True

    def __init__(self, n):
        self.paths = [{"vertices": [], "escaped": False} for _ in range(n)]
        self.depth = 0

    def _last(self, sid):
        return self.paths[sid]["vertices"][-1]

    def escaped(self, sids, miss):
        for sid in sids[miss]:
            self.paths[sid]["escaped"] = True

    def sky(self, sids, value, w):
        for i, sid in enumerate(sids):
            self.paths[sid]["sky"] = {"added": _v(value[:, i]), "weight": float(w[i])}

    def vertex(self, depth, sids, surf, beta):
        self.depth = depth
        for i, sid in enumerate(sids):
            self.paths[sid]["vertices"].append({
                "depth": depth, "position": _v(surf.p[:, i]), "normal": _v(surf.ns[:, i]),
                "material_index": int(surf.material[i]), "throughput": _v(beta[:, i]),
                "emitted": [0.0, 0.0, 0.0], "emission_weight": None, "light_sample": None,
                "bsdf_sample": None, "rr": None, "added": [0.0, 0.0, 0.0]})

    def _add(self, sid, value):
        vtx = self._last(sid)
        vtx["added"] = [a + float(b) for a, b in zip(vtx["added"], value)]

    def emitted(self, sids, value, w):
        for i, sid in enumerate(sids):
            vtx = self._last(sid)
            vtx["emitted"] = _v(value[:, i])
            vtx["emission_weight"] = float(w[i])
            self._add(sid, value[:, i])

    def light(self, sids, ls, pdf_bsdf, w, contrib):
        for i, sid in enumerate(sids):
            self._last(sid)["light_sample"] = {
                "position": _v(ls.target[:, i]) if np.broadcast_to(ls.finite, ls.pdf.shape)[i] else None,
                "direction": _v(ls.wi[:, i]), "pdf_light": float(ls.pdf_light[i]),
                "pdf_bsdf": None if pdf_bsdf is None else float(pdf_bsdf[i]),
                "weight": 1.0 if w is None else float(w[i]),
                "delta_light": bool(np.broadcast_to(ls.delta, ls.pdf.shape)[i]),
                "valid": bool(np.broadcast_to(ls.valid, ls.pdf.shape)[i]),
                "shadow_ray": False, "occluded": None, "added": [0.0, 0.0, 0.0]}

    def shadow(self, sids, live, blocked, contrib):
        for i, j in enumerate(live):
            s = self._last(sids[j])["light_sample"]
            s["shadow_ray"] = True
            s["occluded"] = bool(blocked[i])
            if not blocked[i]:
                s["added"] = _v(contrib[:, j])
                self._add(sids[j], contrib[:, j])

    def bsdf(self, sids, d, pdf, delta, weight):
        for i, sid in enumerate(sids):
            self._last(sid)["bsdf_sample"] = {"direction": _v(d[:, i]), "pdf_bsdf": float(pdf[i]),
                                              "delta": bool(delta[i]), "weight": _v(weight[:, i])}

    def roulette(self, sids, q, survive):
        for i, sid in enumerate(sids):
            self._last(sid)["rr"] = {"q": float(q[i]), "survived": bool(survive[i])}

    def further(self):
        return FurtherSamples(self)


class FurtherSamples(Recorder):
    """A vertex's light samples 2 .. n_l and BSDF samples 2 .. n_b: what they add counts in
    the vertex's total ('added', 'further_samples'); the inspector shows the first of each
    strategy in full."""

    def __init__(self, paths: PathRecorder):
        self.paths = paths

    def _add(self, sid, value):
        vtx = self.paths._last(sid)
        vtx["further_samples"] = [a + float(b) for a, b in zip(vtx.get("further_samples", [0.0] * 3), value)]
        self.paths._add(sid, value)

    def shadow(self, sids, live, blocked, contrib):
        for i, j in enumerate(live):
            if not blocked[i]:
                self._add(sids[j], contrib[:, j])

    def emitted(self, sids, value, w):
        for i, sid in enumerate(sids):
            self._add(sid, value[:, i])

    sky = emitted


def inspect_pixel(scene, settings, x: int, y: int, n_paths: int = 4, seed: int | None = None):
    """The first n_paths samples of pixel (x, y) (column, row from the top), step by step."""
    tracer = PathTracer(scene, settings if seed is None else settings.replace(seed=seed))
    cam = tracer.camera
    if not (0 <= x < cam.width and 0 <= y < cam.height):
        raise ValueError(f"pixel ({x}, {y}) is outside the {cam.width}x{cam.height} image")
    n_paths = int(max(1, min(n_paths, 64)))
    P = cam.width * cam.height
    pixel = np.full(n_paths, y * cam.width + x, np.int64)
    rand = tracer.sampler.samples(tracer.s.seed, np.arange(n_paths), pixel, P)   # pass k of this pixel
    rec = PathRecorder(n_paths)
    acc = tracer.trace(rand, pixel, Counters(), recorder=rec)
    cam_pos = cam.origin
    names = [getattr(b, "name", "?") for b in tracer.bsdfs]
    out = []
    for k, path in enumerate(rec.paths):
        for vtx in path["vertices"]:
            vtx["material"] = names[vtx["material_index"]] if names else "?"
            vtx["screen"] = _screen(cam, vtx["position"])
            ls = vtx["light_sample"]
            if ls and ls["position"] is not None:
                ls["screen"] = _screen(cam, ls["position"])
        path.update({"pixel": [x, y], "sample": k, "radiance": _v(acc.L[:, k]),
                     "camera": _v(cam_pos), "camera_screen": [x + 0.5, y + 0.5]})
        out.append(path)
    return out


def _screen(cam, p):
    sx, sy, front = cam.project(np.asarray(p, np.float64).reshape(3, 1))
    return [float(sx[0]), float(sy[0])] if front[0] else None
