"""The floor: the fewest numpy steps a wavefront MIS path tracer can take on the Cornell box.

A yardstick for the benchmark, not a renderer. It runs the estimator of renderer/integrator.py
('mis', balance heuristic, light picked by power, Russian roulette from rr_depth with
q = clamp(max β, 0.05, 0.95)) with every generality and safety of the renderer left out:
float32 throughout, hit points o + t·d, diffuse BSDFs and emitting triangles only, numpy's
own random generator instead of the counter-based streams, no film (a plain per-pixel sum),
no compaction machinery beyond np.flatnonzero, shadow rays that stop at 1 − 2⁻¹² of the way.
Its image is unbiased all the same (the benchmark compares it with the reference).

What it measures, beside PathLab's own one-thread render in the same run:
  - its time per sample: what numpy and Embree cost at the least for this estimator;
    PathLab's time over it is what the renderer's generality and robustness cost;
  - its share of time inside Embree: the most that a numpy wavefront of this estimator can
    spend there.
"""
from __future__ import annotations

import time

import numpy as np

#: the shadow rays end this fraction of the way to the light sample (off the light)
SHADOW_END = np.float32(1 - 2.0 ** -12)
#: the ray origins' offset along the normal, relative to the triangle's scale (as Scene.spawn)
OFFSET = np.float32(2.0 ** -19)


class Floor:
    """The scene's arrays in the form the loop needs: diffuse albedo / π and the emitted
    radiance of each triangle, the light triangles and their selection probabilities."""

    def __init__(self, scene, width, height):
        lights = scene.lights
        kinds = [k for k in ("spheres", "points", "spots", "directionals", "environment")
                 if getattr(lights, k) is not None and getattr(lights, k).count]
        if kinds or any(m is None or m.type != "diffuse" or m.textures for m in scene.materials):
            raise ValueError("the floor tracer takes diffuse triangles and area lights only")
        self.scene, self.max_depth, self.rr_depth = scene, scene.integrator.max_depth, scene.integrator.rr_depth
        self.camera = scene.camera(width, height)
        material, emitter = scene.tri_i
        albedo = np.array([m.params["reflectance"] for m in scene.materials], np.float32).T
        self.f = (np.take(albedo, material, 1) / np.pi).astype(np.float32)      # (3, T)
        radiance = np.array(scene.emitter_radiance, np.float32).reshape(-1, 3).T
        self.Le = np.where(emitter >= 0, np.take(radiance, np.maximum(emitter, 0), 1), 0).astype(np.float32)
        self.emits = emitter >= 0
        self.ng = scene.tri_nmag[0:3].copy()
        self.mag = scene.tri_nmag[3] * OFFSET
        a = lights.area
        power = a.radiance.mean(axis=0) * a.area
        self.pmf = power / power.sum()
        self.cdf = np.cumsum(self.pmf)
        self.cdf[-1] = 1.0
        self.v0, self.e1, self.e2, self.n_l = (np.asarray(x, np.float32) for x in (a.v0, a.e1, a.e2, a.n))
        self.Le_l = a.radiance.astype(np.float32)
        self.pmf_per_area = (self.pmf / a.area).astype(np.float32)       # P(light) / area
        # the same per scene triangle (0 where it does not emit), for the MIS weight of a hit
        light = a.of_triangle
        self.hit_pmf_per_area = np.where(light >= 0, np.take(self.pmf_per_area, np.maximum(light, 0)),
                                         0).astype(np.float32)
        self.embree_seconds = 0.0

    def trace(self, o, d, tfar=None):
        t0 = time.perf_counter()
        oa, da = np.ascontiguousarray(o.T), np.ascontiguousarray(d.T)
        if tfar is None:
            r = self.scene.embree.run(oa, da, output=1)
        else:
            r = self.scene.embree.run(oa, da, dists=tfar, query="OCCLUDED") == 0
        self.embree_seconds += time.perf_counter() - t0
        return r

    def render_pass(self, rng):
        """One sample per pixel: (3, W·H) float64 radiance."""
        n = self.camera.width * self.camera.height
        o, d, _ = self.camera.generate_rays(np.arange(n), rng.random(n, np.float32), rng.random(n, np.float32))
        beta = np.ones((3, n), np.float32)
        sid = np.arange(n)
        pdf_prev = np.zeros(n, np.float32)
        L = np.zeros((3, n))
        for depth in range(self.max_depth):
            hit = self.trace(o, d)
            prim, t = hit["primID"], hit["tfar"]
            keep = np.flatnonzero(prim >= 0)
            if len(keep) < len(prim):
                prim, t, sid, pdf_prev = prim[keep], t[keep], sid[keep], pdf_prev[keep]
                o, d, beta = (np.take(a, keep, 1) for a in (o, d, beta))
            if not len(prim):
                break
            p = o + t * d
            ng = np.take(self.ng, prim, 1)
            cos_o = -(d[0] * ng[0] + d[1] * ng[1] + d[2] * ng[2])        # the front side: > 0
            # Le · w_bsdf of the lights the rays hit (w = 1 for camera rays)
            lit = np.flatnonzero(np.take(self.emits, prim) & (cos_o > 0))
            if len(lit):
                w = 1.0
                if depth:
                    p_light = np.take(self.hit_pmf_per_area, prim[lit]) * t[lit] ** 2 / cos_o[lit]
                    w = pdf_prev[lit] / (pdf_prev[lit] + p_light)
                add(L, sid[lit], np.take(beta, lit, 1) * np.take(self.Le, prim[lit], 1) * w)
            if depth + 1 >= self.max_depth:
                break
            beta = beta * (cos_o > 0)                  # one-sided BSDFs: black from behind
            f = np.take(self.f, prim, 1)
            m = len(prim)
            # Ld: a point on a light picked by power, weighted by w_light = p_light / (p_light + p_bsdf)
            u = rng.random((3, m), np.float32)
            i = np.minimum(np.searchsorted(self.cdf, u[2]), len(self.cdf) - 1)
            su = np.sqrt(u[0])
            q = np.take(self.v0, i, 1) + (1 - su) * np.take(self.e1, i, 1) + (u[1] * su) * np.take(self.e2, i, 1)
            to = q - p
            d2 = to[0] * to[0] + to[1] * to[1] + to[2] * to[2]
            wi = to / np.sqrt(d2)
            nl = np.take(self.n_l, i, 1)
            cos_l = -(wi[0] * nl[0] + wi[1] * nl[1] + wi[2] * nl[2])
            cos_s = wi[0] * ng[0] + wi[1] * ng[1] + wi[2] * ng[2]
            ok = np.flatnonzero((cos_l > 0) & (cos_s > 0) & (cos_o > 0))
            if len(ok):
                p_light = np.take(self.pmf_per_area, i[ok]) * d2[ok] / cos_l[ok]
                p_bsdf = cos_s[ok] / np.float32(np.pi)
                c = cos_s[ok] / (p_light + p_bsdf)        # f·cosθ·w_light / p_light, f aside
                ng_ok = np.take(ng, ok, 1)
                origin = np.take(p, ok, 1) + self.mag[prim[ok]] * ng_ok
                blocked = self.trace(origin, (np.take(q, ok, 1) - origin) * SHADOW_END,
                                     np.ones(len(ok), np.float32))
                free = ok[~blocked]
                add(L, sid[free], np.take(beta * f, free, 1) * np.take(self.Le_l, i[free], 1) * c[~blocked])
            # Li: a cosine-weighted direction, β ← β · f·cosθ / p = β · albedo
            u = rng.random((2, m), np.float32)
            r, phi = np.sqrt(u[0]), np.float32(2 * np.pi) * u[1]
            z = np.sqrt(1 - u[0])
            sign = np.copysign(np.float32(1), ng[2])          # Duff et al.'s frame around ng
            a = -1 / (sign + ng[2])
            b = ng[0] * ng[1] * a
            x, y = r * np.cos(phi), r * np.sin(phi)
            d = (x * np.stack((1 + sign * ng[0] * ng[0] * a, sign * b, -sign * ng[0]))
                 + y * np.stack((b, sign + ng[1] * ng[1] * a, -ng[1])) + z * ng)
            pdf_prev = z / np.float32(np.pi)
            beta = beta * f * np.float32(np.pi)
            o = p + self.mag[prim] * ng
            if depth + 1 >= self.rr_depth:
                q_rr = np.clip(np.maximum(np.maximum(beta[0], beta[1]), beta[2]), 0.05, 0.95)
                alive = np.flatnonzero(rng.random(m, np.float32) < q_rr)
                beta = np.take(beta, alive, 1) / q_rr[alive]
                o, d = np.take(o, alive, 1), np.take(d, alive, 1)
                sid, pdf_prev = sid[alive], pdf_prev[alive]
            if not len(sid):
                break
        return L


def add(L, sid, value):
    """L[:, sid] += value for unique sid, a row at a time (the fast form of the scatter)."""
    for row, v in zip(L, value):
        row[sid] += v


def render(scene, width, height, spp, seed=1, warmup=1):
    """The floor's image (H, W, 3) after spp passes, its seconds and its seconds in Embree
    (warm-up passes first, untimed)."""
    fl = Floor(scene, width, height)
    rng = np.random.default_rng(seed)
    for _ in range(warmup):
        fl.render_pass(rng)
    fl.embree_seconds = 0.0
    total = np.zeros((3, width * height))
    t0 = time.perf_counter()
    for _ in range(spp):
        total += fl.render_pass(rng)
    seconds = time.perf_counter() - t0
    image = (total / spp).T.reshape(height, width, 3).astype(np.float32)
    return image, seconds, fl.embree_seconds
