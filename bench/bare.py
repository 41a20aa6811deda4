"""The bare tracer: the fewest numpy steps a wavefront MIS path tracer can take on the
benchmark's scenes (the Cornell box, the Veach plates).

A yardstick for the benchmark, not a renderer. It runs the estimator of renderer/integrator.py
('mis', balance heuristic, light picked by power or uniformly, Russian roulette from rr_depth with
q = clamp(max β, 0.05, 0.95)) with every generality and safety of the renderer left out:
float32 throughout, hit points o + t·d, only the materials and lights of these scenes (diffuse
and GGX rough conductors of the material "none", emitting triangles, emitting spheres that
reflect nothing), numpy's own random generator instead of the counter-based streams, no film
(a plain per-pixel sum), shadow rays that stop 2⁻¹² short of the light. Its image is unbiased
all the same (the benchmark reports its error against the reference; tests/test_bare.py).

Its GGX (ggx_D, ggx_G1, ggx_sample_visible) is its own on purpose, not a second copy to fold
into renderer/bsdfs/microfacet.py's GGX: the renderer's distribution is a class that takes α
per path (textured roughness), clamps it, has an anisotropic twin and gathers its colours by
material, and the yardstick must leave exactly that generality out to measure what it costs.
These three are the isotropic formulas alone, in float32, at one α per material; that they
are the same GGX shows in the image (tests/test_bare.py: the reference's mean and PathLab's
error at equal spp).

What it measures, beside PathLab's own one-thread render in the same run:
  - its time per sample: what numpy and Embree cost at the least for this estimator;
    PathLab's time over it is what the renderer's generality and robustness cost;
  - its share of time inside Embree (and in all ray queries, the spheres' numpy tests
    included, as PathLab's embree_share counts them): about the most that a numpy wavefront
    of this estimator spends there.
"""
from __future__ import annotations

import time

import numpy as np

from renderer.lights.selection import selection_weights
from renderer.vec import dot, onb
from renderer.wavefront import scatter_add

#: the shadow rays end this fraction of the way to the light sample (off the light)
SHADOW_END = np.float32(1 - 2.0 ** -12)
#: the ray origins' offset along the normal, relative to the triangle's scale (as Scene.spawn)
OFFSET = np.float32(2.0 ** -19)
PI = np.float32(np.pi)
TWO_PI = np.float32(2 * np.pi)
DIFFUSE, CONDUCTOR = 0, 1


def ggx_D(m, a2):
    """D(m) = α² / (π (sin²θm + α² cos²θm)²)."""
    den = m[0] * m[0] + m[1] * m[1] + a2 * m[2] * m[2]
    return np.where(m[2] > 0, a2 / (PI * den * den), 0)


def ggx_G1(v, a2):
    """G1(v) = 2 / (1 + √(1 + α² tan²θv))."""
    c2 = v[2] * v[2]
    return np.where(v[2] > 0, 2 / (1 + np.sqrt(1 + a2 * (v[0] * v[0] + v[1] * v[1]) / c2)), 0)


def ggx_sample_visible(v, alpha, u1, u2):
    """A microfacet normal with density G1(v) max(0, v·m) D(m) / cosθv (Heitz 2018)."""
    vh = np.stack((alpha * v[0], alpha * v[1], v[2]))
    vh /= np.sqrt(dot(vh, vh))
    lensq = vh[0] * vh[0] + vh[1] * vh[1]
    inv = np.where(lensq > 0, 1 / np.sqrt(np.where(lensq > 0, lensq, 1)), 0)
    t1 = np.stack((np.where(lensq > 0, -vh[1] * inv, 1), vh[0] * inv, np.zeros_like(inv)))
    t2 = np.stack((vh[1] * t1[2] - vh[2] * t1[1], vh[2] * t1[0] - vh[0] * t1[2], vh[0] * t1[1] - vh[1] * t1[0]))
    r, phi = np.sqrt(u1), TWO_PI * u2
    p1, p2 = r * np.cos(phi), r * np.sin(phi)
    s = (1 + vh[2]) / 2
    p2 = (1 - s) * np.sqrt(np.maximum(1 - p1 * p1, 0)) + s * p2
    p3 = np.sqrt(np.maximum(1 - p1 * p1 - p2 * p2, 0))
    nh = p1 * t1 + p2 * t2 + p3 * vh
    m = np.stack((alpha * nh[0], alpha * nh[1], np.maximum(nh[2], 0)))
    return m / np.sqrt(dot(m, m))


class Bare:
    """The scene's arrays in the form the loop needs: per triangle its material kind, colour
    (albedo / π, or the conductor's reflectance), α² and emitted radiance; the lights and
    their selection probabilities; the spheres."""

    def __init__(self, scene, width, height, selection="power"):
        lights = scene.lights
        kinds = [k for k in ("points", "spots", "directionals", "environment")
                 if getattr(lights, k) is not None and getattr(lights, k).count]
        mats = scene.materials
        ok = all(m is not None and not m.textures and (
            m.type == "diffuse" or (m.type == "roughconductor" and m.params.get("fresnel_none")
                                    and m.params["distribution"] == "ggx" and "alpha_v" not in m.params))
                 for m in mats)
        spheres_ok = not len(scene.sph_radius) or (
            scene.analytic_spheres is not None and bool(np.all(scene.sph_sign > 0))
            and all(mats[i].type == "diffuse" and not np.any(mats[i].params["reflectance"])
                    for i in scene.sph_material))
        if kinds or not ok or not spheres_ok or scene.tri_smooth is not None:
            raise ValueError("the bare tracer takes flat triangles of diffuse and rough conductor (GGX, "
                             "material 'none') BSDFs, emitting triangles and black, outward emitting spheres "
                             "traced exactly only")
        self.scene, self.max_depth, self.rr_depth = scene, scene.integrator.max_depth, scene.integrator.rr_depth
        self.camera = scene.camera(width, height)
        material, emitter = scene.tri_i
        kind = np.array([DIFFUSE if m.type == "diffuse" else CONDUCTOR for m in mats])
        colour = np.array([m.params["reflectance"] / np.pi if m.type == "diffuse"
                           else m.params["specular_reflectance"] for m in mats], np.float32).T
        a2 = np.array([m.params["alpha"] ** 2 if m.type != "diffuse" else 0 for m in mats], np.float32)
        self.kind, self.colour = np.take(kind, material), np.take(colour, material, 1)
        self.a2 = np.take(a2, material)
        radiance = np.array(scene.emitter_radiance, np.float32).reshape(-1, 3).T
        self.Le = np.where(emitter >= 0, np.take(radiance, np.maximum(emitter, 0), 1), 0).astype(np.float32)
        self.emits = emitter >= 0
        self.ng = scene.tri_nmag[0:3].copy()
        self.mag = scene.tri_nmag[3] * OFFSET
        # embree's primitive → the scene's triangle (spheres are traced here, not by Embree)
        self.prim_of = scene.bvh_prim
        # the lights: emitting triangles, then spheres, picked as PathLab picks them ('power':
        # P(light) ∝ Φ; 'uniform': each emitter alike, a mesh's triangles by area)
        a, s = lights.area, lights.spheres
        self.n_tri = a.count
        weights = selection_weights(np.concatenate((a.power, s.power)), np.concatenate((a.emitter, s.emitter)),
                                    np.concatenate((a.share, np.ones(s.count))), selection)
        power = weights / weights.sum()
        self.pmf = power.astype(np.float32)
        self.cdf = np.cumsum(power)
        self.cdf[-1] = 1.0
        self.v0, self.e1, self.e2, self.n_l = (np.asarray(x, np.float32) for x in (a.v0, a.e1, a.e2, a.n))
        self.Le_tri = a.radiance.astype(np.float32)
        self.pmf_per_area = (self.pmf[:a.count] / a.area).astype(np.float32)       # P(light) / area
        light = a.of_triangle
        self.hit_pmf_per_area = np.where(light >= 0, np.take(self.pmf_per_area, np.maximum(light, 0)),
                                         0).astype(np.float32)
        self.c, self.r = s.center.astype(np.float32), s.radius.astype(np.float32)
        self.Le_sph = s.radiance.astype(np.float32)
        self.pmf_sph = self.pmf[a.count:]
        self.embree_seconds = self.sphere_seconds = 0.0

    # -- rays ------------------------------------------------------------------------------
    def trace(self, o, d, tfar=None):
        """Embree: the closest triangle (prim, t), or V (tfar given: True where blocked)."""
        t0 = time.perf_counter()
        oa, da = np.ascontiguousarray(o.T), np.ascontiguousarray(d.T)
        if tfar is None:
            r = self.scene.embree.run(oa, da, output=1)
            out = (r["primID"] if self.prim_of is None else np.take(self.prim_of, r["primID"]), r["tfar"])
        else:
            out = self.scene.embree.run(oa, da, dists=tfar, query="OCCLUDED") == 0
        self.embree_seconds += time.perf_counter() - t0
        return out

    def spheres(self, o, d, t):
        """The sphere each ray (d unit) meets before t, −1 if none, and t updated: the near
        root t = b − √(r² − |oc − b·d|²) with b = −oc·d (precise in float32)."""
        hit = np.full(len(t), -1)
        for i in range(len(self.r)):
            oc = o - self.c[:, i:i + 1]
            b = -dot(oc, d)
            f = oc + b * d
            h = self.r[i] * self.r[i] - dot(f, f)
            on = np.flatnonzero(h >= 0)
            ts = b[on] - np.sqrt(h[on])
            nearer = on[(ts > 0) & (ts < t[on])]
            t[nearer] = ts[(ts > 0) & (ts < t[on])]
            hit[nearer] = i
        return hit, t

    def sphere_blocked(self, o, d):
        """True where a sphere lies on o + τ·d, 0 < τ < 1 (d not unit)."""
        out = np.zeros(o.shape[1], bool)
        dd = dot(d, d)
        for i in range(len(self.r)):
            oc = o - self.c[:, i:i + 1]
            b = -dot(oc, d) / dd
            f = oc + b * d
            h = (self.r[i] * self.r[i] - dot(f, f)) / dd
            out |= (h >= 0) & (b - np.sqrt(np.maximum(h, 0)) > 0) & (b - np.sqrt(np.maximum(h, 0)) < 1)
        return out

    # -- BSDFs (local frame: z along the normal) --------------------------------------------
    def bsdf_eval(self, kind, colour, a2, wo, wi):
        """f·cosθi (3, N) and pdf_bsdf of wi."""
        f = colour * np.maximum(wi[2], 0)             # diffuse: albedo/π · cosθi
        pdf = np.maximum(wi[2], 0) / PI
        c = np.flatnonzero(kind == CONDUCTOR)
        if len(c):
            o, i, a = np.take(wo, c, 1), np.take(wi, c, 1), a2[c]
            m = o + i
            m /= np.sqrt(dot(m, m))
            common = ggx_G1(o, a) * ggx_D(m, a) / (4 * o[2])     # G1(wo) D / (4 cosθo) = pdf
            common = np.where((o[2] > 0) & (i[2] > 0), common, 0)
            for k in range(3):
                f[k, c] = np.take(colour[k], c) * common * ggx_G1(i, a)
            pdf[c] = common
        return f, pdf

    def bsdf_sample(self, kind, colour, a2, wo, u1, u2):
        """wi, the weight f·cosθ / p and p."""
        r, phi = np.sqrt(u1), TWO_PI * u2                 # diffuse: cosine-weighted
        z = np.sqrt(1 - u1)
        wi = np.stack((r * np.cos(phi), r * np.sin(phi), z))
        weight = colour * PI
        pdf = z / PI
        c = np.flatnonzero(kind == CONDUCTOR)
        if len(c):
            o, a = np.take(wo, c, 1), a2[c]
            m = ggx_sample_visible(o, np.sqrt(a), u1[c], u2[c])
            i = 2 * dot(o, m) * m - o
            ok = (o[2] > 0) & (i[2] > 0)
            for k in range(3):
                wi[k, c] = i[k]
                weight[k, c] = np.where(ok, np.take(colour[k], c) * ggx_G1(i, a), 0)
            pdf[c] = np.where(ok, ggx_G1(o, a) * ggx_D(m, a) / (4 * o[2]), 0)
        return wi, weight, pdf

    # -- lights ------------------------------------------------------------------------------
    def light_sample(self, p, u):
        """A point on a light picked by power: wi, the shadow ray's vector to it, Le and
        p_light in solid angle (0 where invalid)."""
        n = p.shape[1]
        i = np.minimum(np.searchsorted(self.cdf, u[2]), len(self.cdf) - 1)
        if not len(self.r):                               # triangles only: no scatter
            return self.triangle_sample(p, i, u)
        if not self.n_tri:
            return self.sphere_sample(p, i, u)
        out = [np.empty((3, n), np.float32), np.empty((3, n), np.float32),
               np.empty((3, n), np.float32), np.empty(n, np.float32)]
        for sel, sample in ((np.flatnonzero(i < self.n_tri), self.triangle_sample),
                            (np.flatnonzero(i >= self.n_tri), self.sphere_sample)):
            if len(sel):
                for o, v in zip(out, sample(np.take(p, sel, 1), i[sel], u[:, sel])):
                    if o.ndim == 2:
                        for k in range(3):
                            o[k, sel] = v[k]
                    else:
                        o[sel] = v
        return out

    def triangle_sample(self, p, j, u):
        """A uniform point on emitting triangle j: p = P / A · r² / cosθy."""
        su = np.sqrt(u[0])
        q = np.take(self.v0, j, 1) + (1 - su) * np.take(self.e1, j, 1) + (u[1] * su) * np.take(self.e2, j, 1)
        to = q - p
        d2 = dot(to, to)
        wi = to / np.sqrt(d2)
        cos_l = -dot(wi, np.take(self.n_l, j, 1))
        pdf = np.where(cos_l > 0, np.take(self.pmf_per_area, j) * d2 / np.maximum(cos_l, 1e-30), 0)
        return wi, to, np.take(self.Le_tri, j, 1), pdf

    def sphere_sample(self, p, i, u):
        """A direction uniform in the cone that sphere i − n_tri subtends, p = P / (2π(1 − cosθmax))."""
        j = i - self.n_tri
        to = np.take(self.c, j, 1) - p
        dc2 = dot(to, to)
        r = np.take(self.r, j)
        axis = to / np.sqrt(dc2)
        sin2 = np.minimum(r * r / dc2, 1)
        omc = sin2 / (1 + np.sqrt(1 - sin2))              # 1 − cosθmax
        omc_t = u[0] * omc                                # 1 − cosθ, and sin²θ = (1 − cosθ)(1 + cosθ)
        cos_t = 1 - omc_t
        sin_t = np.sqrt(omc_t * (2 - omc_t))
        phi = TWO_PI * u[1]
        s, t = onb(axis)
        wi = sin_t * np.cos(phi) * s + sin_t * np.sin(phi) * t + cos_t * axis
        b = dot(wi, to)
        f = to - b * wi
        tau = b - np.sqrt(np.maximum(r * r - dot(f, f), 0))   # the near root, precise
        pdf = np.where(omc > 0, np.take(self.pmf_sph, j) / (TWO_PI * np.maximum(omc, 1e-30)), 0)
        return wi, tau * wi, np.take(self.Le_sph, j, 1), pdf

    def pdf_light_hit(self, prim, sphere, o, t, cos_l):
        """p_light of the emitters that BSDF-sampled rays from o hit at distance t."""
        p = np.take(self.hit_pmf_per_area, np.maximum(prim, 0)) * t * t / np.maximum(cos_l, 1e-30)
        on = np.flatnonzero(sphere >= 0)
        if len(on):
            j = sphere[on]
            to = np.take(self.c, j, 1) - np.take(o, on, 1)
            r = np.take(self.r, j)
            sin2 = np.minimum(r * r / dot(to, to), 1)
            p[on] = np.take(self.pmf_sph, j) / (TWO_PI * (sin2 / (1 + np.sqrt(1 - sin2))))
        return p

    # -- the estimator -------------------------------------------------------------------------
    def render_pass(self, rng):
        """One sample per pixel: (3, W·H) float64 radiance."""
        n = self.camera.width * self.camera.height
        o, d, _ = self.camera.generate_rays(np.arange(n), rng.random(n, np.float32), rng.random(n, np.float32))
        beta = np.ones((3, n), np.float32)
        sid = np.arange(n)
        pdf_prev = np.zeros(n, np.float32)
        L = np.zeros((3, n))
        for depth in range(self.max_depth):
            prim, t = self.trace(o, d)
            t = np.where(prim >= 0, t, np.float32(np.inf))
            t0 = time.perf_counter()
            sphere, t = self.spheres(o, d, t) if len(self.r) else (np.full(len(t), -1), t)
            self.sphere_seconds += time.perf_counter() - t0
            on_tri = prim >= 0
            on_tri &= sphere < 0
            ng = np.take(self.ng, np.maximum(prim, 0), 1)
            cos_o = np.where(sphere >= 0, 1, -dot(d, ng))          # spheres: always their front
            # Le · w_bsdf of the lights the rays hit (w = 1 for camera rays)
            lit = np.flatnonzero(((sphere >= 0) | (on_tri & np.take(self.emits, np.maximum(prim, 0))))
                                 & (cos_o > 0))
            if len(lit):
                Le = np.take(self.Le, np.maximum(prim[lit], 0), 1)
                s_lit = np.flatnonzero(sphere[lit] >= 0)
                if len(s_lit):
                    Le[:, s_lit] = np.take(self.Le_sph, sphere[lit[s_lit]], 1)
                w = 1.0
                if depth:
                    p_light = self.pdf_light_hit(prim[lit], sphere[lit], np.take(o, lit, 1), t[lit], cos_o[lit])
                    w = pdf_prev[lit] / (pdf_prev[lit] + p_light)
                scatter_add(L, sid[lit], np.take(beta, lit, 1) * Le * w)
            if depth + 1 >= self.max_depth:
                break
            # the paths go on from triangles they hit on the front (spheres reflect nothing)
            keep = np.flatnonzero(on_tri & (cos_o > 0))
            if len(keep) < len(prim):
                prim, t, sid, cos_o = prim[keep], t[keep], sid[keep], cos_o[keep]
                o, d, beta, ng = (np.take(a, keep, 1) for a in (o, d, beta, ng))
            if not len(prim):
                break
            p = o + t * d
            s, tt = onb(ng)
            wo = np.stack((-dot(d, s), -dot(d, tt), cos_o))
            kind, colour, a2 = np.take(self.kind, prim), np.take(self.colour, prim, 1), np.take(self.a2, prim)
            m = len(prim)
            # Ld: a point on a light picked by power, weighted by w_light = p_light / (p_light + p_bsdf)
            wi, seg, Le, p_light = self.light_sample(p, rng.random((3, m), np.float32))
            wl = np.stack((dot(wi, s), dot(wi, tt), dot(wi, ng)))
            f, p_bsdf = self.bsdf_eval(kind, colour, a2, wo, wl)
            ok = np.flatnonzero((p_light > 0) & (wl[2] > 0) & (f.max(axis=0) > 0))
            if len(ok):
                ng_ok = np.take(ng, ok, 1)
                origin = np.take(p, ok, 1) + self.mag[prim[ok]] * ng_ok
                vector = (np.take(p, ok, 1) + np.take(seg, ok, 1) - origin) * SHADOW_END
                blocked = self.trace(origin, vector, np.ones(len(ok), np.float32))
                if len(self.r):
                    t0 = time.perf_counter()
                    blocked |= self.sphere_blocked(origin, vector)
                    self.sphere_seconds += time.perf_counter() - t0
                free = ok[~blocked]
                c = 1 / (p_light[free] + p_bsdf[free])          # w_light / p_light
                scatter_add(L, sid[free], np.take(beta * f * Le, free, 1) * c)
            # Li: a BSDF sample, β ← β · f·cosθ / p
            u = rng.random((2, m), np.float32)
            wl, weight, pdf_prev = self.bsdf_sample(kind, colour, a2, wo, u[0], u[1])
            d = wl[0] * s + wl[1] * tt + wl[2] * ng
            beta = beta * weight
            o = p + self.mag[prim] * ng
            alive = pdf_prev > 0
            if depth + 1 >= self.rr_depth:
                q_rr = np.clip(np.maximum(np.maximum(beta[0], beta[1]), beta[2]), 0.05, 0.95)
                alive &= rng.random(m, np.float32) < q_rr
                beta /= q_rr
            if not alive.all():
                alive = np.flatnonzero(alive)
                beta, o, d = (np.take(a, alive, 1) for a in (beta, o, d))
                sid, pdf_prev = sid[alive], pdf_prev[alive]
            if not len(sid):
                break
        return L


def render(scene, width, height, spp, seed=1, warmup=1, selection="power"):
    """The bare tracer's image (H, W, 3) after spp passes, its seconds, its seconds in Embree and
    its seconds in all ray queries (Embree and the spheres: what PathLab's embree_share
    counts); warm-up passes first, untimed."""
    fl = Bare(scene, width, height, selection)
    rng = np.random.default_rng(seed)
    for _ in range(warmup):
        fl.render_pass(rng)
    fl.embree_seconds = fl.sphere_seconds = 0.0
    total = np.zeros((3, width * height))
    t0 = time.perf_counter()
    for _ in range(spp):
        total += fl.render_pass(rng)
    seconds = time.perf_counter() - t0
    image = (total / spp).T.reshape(height, width, 3).astype(np.float32)
    return image, seconds, fl.embree_seconds, fl.embree_seconds + fl.sphere_seconds
