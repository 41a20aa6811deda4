"""Lights: emitting triangles, emitting spheres, point lights and the constant environment.

Direct light is estimated in the area formulation (chapter eq. for Ld):
    Ld ≈ f · Le · G · V / p_A,   G = cosθx cosθy / r²,
which we carry out in solid angle, p_ω = p_A · r² / cosθy, so that the same pdf_light serves
the MIS weights of BSDF-sampled rays that hit a light. Every pdf_light includes the
probability of picking that light (light_selection.py). Spheres are sampled inside the cone
they subtend (uniform in solid angle), which never wastes a sample on the far side.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import sampling, vec
from .light_selection import AliasTable, selection_weights

TRIANGLE, SPHERE, POINT, ENV = 0, 1, 2, 3
SPHERE_INSET = 3.2e-4      # as scene.SPHERE_INSET: depth of the inscribed icosphere, relative


class LightSample(NamedTuple):
    """One light sample per shading point. `finite`, `delta` and `valid` may be plain bools
    where every sample shares the value (one kind of light): they broadcast like arrays."""
    wi: np.ndarray        # (3, N) float64 unit direction from the shading point to the light
    target: np.ndarray    # (3, N) float64 end of the shadow ray (already off the light's surface)
    finite: np.ndarray    # (N,) bool: False for the environment (shadow ray to infinity)
    Le: np.ndarray        # (3, N) float32 radiance arriving (point lights: I / r²)
    pdf: np.ndarray       # (N,) float64 solid-angle pdf incl. selection (delta: selection only)
    delta: np.ndarray     # (N,) bool: a point light (no BSDF sample can reach it)
    valid: np.ndarray     # (N,) bool: the sample can contribute (front side, pdf > 0)


@dataclass
class LightData:
    """What the compiled scene knows of its emitters (all float64, SoA (3, n))."""
    tri_index: np.ndarray          # (nt,) global triangle of each emitting triangle
    tri_v0: np.ndarray             # (3, nt)
    tri_e1: np.ndarray
    tri_e2: np.ndarray
    tri_n: np.ndarray              # (3, nt) unit normal (emitting side)
    tri_area: np.ndarray           # (nt,)
    tri_radiance: np.ndarray       # (3, nt)
    tri_emitter: np.ndarray        # (nt,) emitter (shape) id
    tri_mag: np.ndarray            # (nt,) offset scale of the triangle
    sph_center: np.ndarray         # (3, ns)
    sph_radius: np.ndarray         # (ns,)
    sph_radiance: np.ndarray       # (3, ns)
    sph_emitter: np.ndarray
    sph_flip: np.ndarray           # (ns,) bool: normals inward (emits into the sphere)
    pt_pos: np.ndarray             # (3, np)
    pt_intensity: np.ndarray
    env_radiance: np.ndarray | None
    bound_center: np.ndarray       # (3,) scene bounding sphere, for the sky's power
    bound_radius: float


class LightSampler:
    """Samples a point on a light for direct illumination and evaluates pdf_light."""

    def __init__(self, data: LightData, policy: str = "power", delta_only: bool = False,
                 offset_scale: float = 2.0 ** -19):
        self.d = data
        self.offset_scale = offset_scale
        kinds, refs, power, emitter, share = [], [], [], [], []
        nt, ns, npt = len(data.tri_area), len(data.sph_radius), data.pt_pos.shape[1]
        if not delta_only:
            if nt:
                em_area = np.bincount(data.tri_emitter, weights=data.tri_area)
                kinds.append(np.full(nt, TRIANGLE)); refs.append(np.arange(nt))
                power.append(_mean_rgb(data.tri_radiance) * data.tri_area * np.pi)
                emitter.append(data.tri_emitter)
                share.append(data.tri_area / np.maximum(em_area[data.tri_emitter], 1e-300))
            if ns:
                kinds.append(np.full(ns, SPHERE)); refs.append(np.arange(ns))
                power.append(_mean_rgb(data.sph_radiance) * 4 * np.pi * data.sph_radius ** 2 * np.pi)
                emitter.append(data.sph_emitter); share.append(np.ones(ns))
            if data.env_radiance is not None:
                kinds.append(np.array([ENV])); refs.append(np.array([0]))
                r = max(data.bound_radius, 1e-6)
                power.append(np.array([_mean_rgb(data.env_radiance.reshape(3, 1))[0] * np.pi * np.pi * r * r]))
                emitter.append(np.array([-1])); share.append(np.ones(1))
        if npt:
            kinds.append(np.full(npt, POINT)); refs.append(np.arange(npt))
            power.append(_mean_rgb(data.pt_intensity) * 4 * np.pi)
            emitter.append(-2 - np.arange(npt)); share.append(np.ones(npt))
        #: (17, nt) float32 per emitting triangle: v0, e1, e2, n, Le, P(select)/area, offset
        #: (row 15 is filled in once the selection probabilities are known)
        self.tri_table = np.vstack((data.tri_v0, data.tri_e1, data.tri_e2, data.tri_n,
                                    data.tri_radiance, 1 / np.maximum(data.tri_area, 1e-300)[None],
                                    (offset_scale * data.tri_mag)[None])).astype(np.float32, copy=False)
        self.count = sum(len(k) for k in kinds)
        if self.count == 0:
            return
        self.kind = np.concatenate(kinds).astype(np.int8)
        self.ref = np.concatenate(refs).astype(np.int32)
        self.power = np.concatenate(power)
        weights = selection_weights(self.power, np.concatenate(emitter), np.concatenate(share), policy)
        if weights.sum() <= 0:       # every light is black: keep the sampler harmless
            weights = np.ones_like(weights)
        self.table = AliasTable(weights)
        pmf = self.table.pmf
        # selection probability of each emitting triangle / sphere / the sky, for pdf_light
        self.pmf_tri = np.zeros(nt); self.pmf_sph = np.zeros(ns); self.pmf_env = 0.0
        for kind, target in ((TRIANGLE, self.pmf_tri), (SPHERE, self.pmf_sph)):
            sel = self.kind == kind
            target[self.ref[sel]] = pmf[sel]
        if np.any(self.kind == ENV):
            self.pmf_env = float(pmf[self.kind == ENV][0])
        self.pmf_pt = np.zeros(npt)
        self.pmf_pt[self.ref[self.kind == POINT]] = pmf[self.kind == POINT]
        self.pmf_tri_area = self.pmf_tri / np.maximum(data.tri_area, 1e-300)
        if nt:
            self.tri_table[15] = self.pmf_tri_area
        self.has_env = bool(np.any(self.kind == ENV))
        self._samplers = {TRIANGLE: self._sample_triangles, SPHERE: self._sample_spheres,
                          POINT: self._sample_points, ENV: self._sample_env}
        kinds_present = np.unique(self.kind)
        self.single_kind = int(kinds_present[0]) if len(kinds_present) == 1 else None

    # -- sampling -------------------------------------------------------------------------
    def sample(self, p, us, ul) -> LightSample:
        """One light sample for each shading point p (3, N) float64; us, ul: uniform pairs
        for the selection and for the point on the light."""
        n = p.shape[1]
        pick = self.table.sample(*us)
        if self.single_kind is not None:      # one kind of light: pick is its index
            return LightSample(*self._samplers[self.single_kind](p, pick, *ul))
        kind = np.take(self.kind, pick)
        ref = np.take(self.ref, pick)
        out = LightSample(np.zeros((3, n)), np.zeros((3, n)), np.ones(n, bool),
                          np.zeros((3, n), np.float32), np.zeros(n), np.zeros(n, bool),
                          np.zeros(n, bool))
        for k, fn in self._samplers.items():
            sel = np.flatnonzero(kind == k)
            if len(sel) == 0:
                continue
            r = fn(p[:, sel], ref[sel], ul[0][sel], ul[1][sel])
            for field, value in zip(LightSample._fields, r):
                getattr(out, field)[..., sel] = value
        return out

    def _sample_triangles(self, p, tri, u1, u2):
        """A uniform point on the chosen triangle, p_A = 1 / area, turned into solid angle:
        p_ω = p_A · r² / cosθy (cosθy at the light; zero when it faces away)."""
        g = np.take(self.tri_table, tri, axis=1)          # one gather of everything
        b1, b2 = sampling.square_to_uniform_triangle(u1, u2)
        q = g[0:3] + b1 * g[3:6] + b2 * g[6:9]
        nl = g[9:12]
        to = q - p
        dist2 = vec.dot(to, to)
        dist = np.sqrt(dist2)
        wi = to / np.where(dist > 0, dist, 1)
        cos_l = -vec.dot(wi, nl)                        # the light's cosθy: emits on its front
        valid = (cos_l > 0) & (dist2 > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            pdf = np.where(valid, dist2.astype(np.float64, copy=False) * g[15] / cos_l, 0)
        target = q + nl * g[16]                         # just off the light, toward p
        Le = g[12:15] * valid
        return wi, target, True, Le, pdf, False, valid

    def _sample_spheres(self, p, sph, u1, u2):
        d = self.d
        c = np.take(d.sph_center, sph, 1)
        r = np.take(d.sph_radius, sph)
        to = c - p
        dc2 = vec.dot(to, to)
        dc = np.sqrt(dc2)
        outside = dc2 > r * r * (1 + 1e-9)
        axis = to / np.where(dc > 0, dc, 1)
        # the cone the sphere subtends: sin²θmax = r²/d², 1 − cosθmax = sin² / (1 + cosθmax)
        sin2 = np.minimum(r * r / np.where(outside, dc2, 1), 1)
        cos_max = np.sqrt(1 - sin2)
        omc = sin2 / (1 + cos_max)
        s, t = vec.onb(axis)
        wl = sampling.square_to_uniform_cone(u1, u2, omc)
        wi = vec.to_world(wl, s, t, axis)
        # first intersection of p + τ wi with the sphere (tangent rays clamp to the tangent)
        b = vec.dot(wi, to)
        tau = b - np.sqrt(np.maximum(b * b - (dc2 - r * r), 0))
        q = p + tau * wi
        nl = (q - c) / r[None, :]
        pdf = sampling.pdf_uniform_cone(omc)
        valid = outside & (omc > 0)
        target = q + nl * (self.offset_scale * (vec.max_abs_component(c) + r))
        pdf = np.where(valid, pdf, 0)
        pmf = np.take(self.pmf_sph, sph)
        flip = np.take(d.sph_flip, sph)
        if flip.any():
            # a sphere lit from inside: uniform points on its area, p_ω = r²_pq / (A cosθy)
            w = sampling.square_to_uniform_sphere(u1, u2).astype(np.float64)
            qa = c + r * w
            na = -w                                       # inward normal
            toa = qa - p
            d2 = vec.dot(toa, toa)
            wia = toa / np.sqrt(np.where(d2 > 0, d2, 1))
            cos_l = -vec.dot(wia, na)
            # inside, with room for the rounding of points on the sphere itself
            inside = dc2 < r * r * (1 + 1e-4)
            ok = inside & (cos_l > 0) & (d2 > 0)
            with np.errstate(divide="ignore", invalid="ignore"):
                pdfa = np.where(ok, d2 / (4 * np.pi * r * r * cos_l), 0)
            # the shadow ray ends inside the inscribed icosphere, or it would hit it
            ta = qa + na * np.maximum(self.offset_scale * (vec.max_abs_component(c) + r),
                                      SPHERE_INSET * r)
            wi, target = np.where(flip, wia, wi), np.where(flip, ta, target)
            pdf, valid = np.where(flip, pdfa, pdf), np.where(flip, ok, valid)
        Le = np.take(d.sph_radiance, sph, 1).astype(np.float32, copy=False) * valid
        return wi, target, True, Le, pdf * pmf, False, valid

    def _sample_points(self, p, pt, u1, u2):
        d = self.d
        pos = np.take(d.pt_pos, pt, 1)
        to = pos - p
        dist2 = vec.dot(to, to)
        valid = dist2 > 0
        wi = to / np.sqrt(np.where(valid, dist2, 1))
        # a delta light: Le stands for I / r², the pdf is the selection probability alone
        Le = (np.take(d.pt_intensity, pt, 1) / np.where(valid, dist2, 1)).astype(np.float32, copy=False) * valid
        return wi, pos, True, Le, np.take(self.pmf_pt, pt), True, valid

    def _sample_env(self, p, _ref, u1, u2):
        wi = sampling.square_to_uniform_sphere(u1, u2).astype(np.float64, copy=False)
        n = p.shape[1]
        Le = np.broadcast_to(self.d.env_radiance.reshape(3, 1), (3, n)).astype(np.float32, copy=False)
        return wi, p + wi, False, Le, np.full(n, self.pmf_env / (4 * np.pi)), False, True

    # -- pdf_light of a BSDF-sampled ray that hit a light --------------------------------
    def pdf_triangle(self, light_tri, dist, cos_l):
        """p_ω = P(select) / area · r² / |cosθy| for rays that hit emitting triangles."""
        with np.errstate(divide="ignore", invalid="ignore"):
            p = np.take(self.pmf_tri_area, light_tri) * dist * dist / np.abs(cos_l)
        return np.where(np.abs(cos_l) > 0, p, 0)

    def pdf_sphere(self, sph, ref, dist=None, cos_l=None):
        """P(select) / (2π(1 − cosθmax)) as seen from the ray origin ref (3, N); for a
        sphere lit from inside, P(select) · r² / (4π R² |cosθy|) at the point hit."""
        c = np.take(self.d.sph_center, sph, 1)
        r = np.take(self.d.sph_radius, sph)
        to = c - ref
        dc2 = vec.dot(to, to)
        sin2 = np.minimum(r * r / np.maximum(dc2, 1e-300), 1)
        omc = sin2 / (1 + np.sqrt(1 - sin2))
        outside = dc2 > r * r * (1 + 1e-9)
        pmf = np.take(self.pmf_sph, sph)
        p = np.where(outside & (omc > 0), pmf * sampling.pdf_uniform_cone(np.maximum(omc, 1e-300)), 0)
        flip = np.take(self.d.sph_flip, sph)
        if flip.any() and dist is not None:
            with np.errstate(divide="ignore", invalid="ignore"):
                pa = pmf * dist * dist / (4 * np.pi * r * r * np.abs(cos_l))
            inside = dc2 < r * r * (1 + 1e-4)
            p = np.where(flip, np.where(inside & (np.abs(cos_l) > 0), pa, 0), p)
        return p

    def pdf_env(self):
        return self.pmf_env / (4 * np.pi)


def _mean_rgb(rgb):
    return np.asarray(rgb, np.float64).mean(axis=0)
