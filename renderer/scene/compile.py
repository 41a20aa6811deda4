"""The compiled scene: every shape as world-space triangles in one Embree BVH.

A scene description (description.py) becomes flat per-triangle tables that the wavefront
integrator gathers from with one np.take per bounce: geometry (v0, e1, e2, unit normal,
offset scale) and ids (material, emitting triangle, sphere), built by triangles.py's
TriangleTables; here, the lights, the BVH and what rays find (intersect, occluded, the
Surface of the hits, spawn). Spheres are exact: in a scene
with few of them (≤ ANALYTIC_SPHERES) each ray is tested against each sphere (spheres.py),
and a hit is reported as a representative triangle of the sphere's icosphere, which stays
in the tables (for its ids and uv map) but not in the BVH; a scene with many spheres traces
them through inscribed icospheres in the BVH, only to learn which sphere a ray meets, and
then solves the hit point, normal and distance analytically.

Ray offsets scale with the magnitude of the triangle's coordinates (not one fixed epsilon):
origins move δ = 2⁻¹⁹ · max|v| along the geometric normal, to the side the ray leaves by,
many times the float32 rounding of the point (2⁻²⁴ |p|) and the error of Embree's test.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from . import shapes
from .spheres import AnalyticSpheres
from .triangles import TriangleTables
from .. import vec
from ..camera import make_camera, view_of
from .description import BSDFDesc, SceneDescription
from ..textures import Where
from ..lights import (AreaLights, DirectionalLights, EnvironmentLight, EnvMapLight, PointLights,
                      ProjectorLights, SceneLights, SphereLights, SpotLights)

OFFSET_SCALE = 2.0 ** -19
#: how far a level-5 icosphere lies inside its sphere, at most (2.85e-4 r), with a margin
SPHERE_INSET = 3.2e-4
#: a scene with at most this many spheres tests every ray against each of them (spheres.py:
#: exact, no icospheres in the BVH); the tests cost in proportion to the number of spheres,
#: and beyond about 16 (many_lights' spheres, 256²) more than the icospheres' traversal
ANALYTIC_SPHERES = 16


@dataclass
class Surface:
    """Where rays hit: all (3, N) or (N,) arrays."""
    p: np.ndarray          # float32 hit point (rebuilt in float64, rounded once)
    ng: np.ndarray         # float32 unit geometric normal (front side of the shape)
    ns: np.ndarray         # float32 unit shading normal
    mag: np.ndarray        # float32 offset scale
    t: np.ndarray          # float64 distance along the (unit) ray
    material: np.ndarray   # int32 material index
    prim: np.ndarray       # int32 triangle hit (for the rarely needed per-triangle ids)
    sphere: np.ndarray | None   # int32 sphere index, −1 if none (None: no spheres in the scene)
    emitter: np.ndarray    # int32 emitter id, −1 if the surface does not emit
    #: float32 inward offset of sphere points (past the inscribed icosphere), or None
    #: (none in the scene, or spheres traced analytically: no icosphere to get past)
    inset: np.ndarray | None = None
    #: (3, N) float32 colour of each path's material, for BSDF kernels shared by colours
    tint: np.ndarray | None = None
    #: (2, N) float32 texture coordinates and (3, N) float32 tangent dp/du, Mitsuba's
    #: parametrisations (None: the scene needs neither, Scene.needs_uv False)
    uv: np.ndarray | None = None
    dpdu: np.ndarray | None = None
    #: (3, N) float32 dp/dv (only for scenes with bump maps)
    dpdv: np.ndarray | None = None
    #: the mesh attributes that textures use, at the hits: name -> (k, N) float32
    attributes: dict = field(default_factory=dict)

    def where(self, frame) -> Where | None:
        """What texture lookups see of these hits, in the shading frame `frame` (s, t);
        None for a scene without textures."""
        if self.uv is None:
            return None
        return Where(self.uv, self.attributes, frame[0], frame[1], self.ns, self.ng,
                     self.dpdu, self.dpdv)


class Scene(TriangleTables):
    def __init__(self, desc: SceneDescription):
        t0 = time.perf_counter()
        self.desc = desc
        self.path = desc.path
        self.sensor = desc.sensor
        self.integrator = desc.integrator
        self._materials: list = []
        self._material_ids: dict[int, int] = {}
        self._compile_shapes(desc.shapes)
        #: the spheres that rays are tested against one by one (None: no spheres, or too
        #: many: icospheres in the BVH), and the first triangle of each sphere's icosphere,
        #: which stands for the sphere in the hits that intersect reports
        self.analytic_spheres = None
        if 0 < len(self.sph_radius) <= ANALYTIC_SPHERES:
            self.analytic_spheres = AnalyticSpheres(self.sph_center, self.sph_radius)
            ids, first = np.unique(self.tri_sphere, return_index=True)
            self.sphere_prim = first[ids >= 0].astype(np.int32)
        self._compile_lights(desc)
        #: (4, T) float32 unit normal, offset scale (tri_geom: (9, T) float64 v0, e1, e2)
        self.tri_nmag = np.vstack((self._ng, self._mag[None, :])).astype(np.float32)
        del self._ng, self._mag                       # (float64, needed by the lights only)
        self._build_bvh()
        self._make_material_tables()
        self.build_seconds = time.perf_counter() - t0

    # -- materials ---------------------------------------------------------------------
    def _make_material_tables(self):
        """Build each material's BSDF once, now, as Mitsuba 3 does when it loads a scene: the
        tables a BSDF makes of its parameters (a rough plastic's coating, about 0.3 s each)
        are kept for the process, so that every render, and every render worker forked from
        this process, finds them made. A material that cannot be built says so when a
        render builds it (as before)."""
        from ..bsdfs import make_bsdf
        for d in self._materials:
            try:
                make_bsdf(d)
            except Exception:
                pass
    def _material(self, bsdf_desc, emitter=None) -> int:
        if bsdf_desc is None and emitter is not None:
            # Mitsuba: an emitter without a BSDF reflects nothing (a black diffuse BSDF)
            bsdf_desc = self._black(emitter)
        key = id(bsdf_desc)
        if key not in self._material_ids:
            self._material_ids[key] = len(self._materials)
            self._materials.append(bsdf_desc)
        return self._material_ids[key]

    def _black(self, emitter):
        if not hasattr(self, "_black_desc"):
            self._black_desc = BSDFDesc("diffuse", {"reflectance": np.zeros(3)}, emitter.source)
        return self._black_desc

    @property
    def materials(self):
        """The BSDF descriptions in material-index order (None: default diffuse)."""
        return list(self._materials)

    # -- lights ------------------------------------------------------------------------
    def _compile_lights(self, desc: SceneDescription):
        """scene.lights: the emitters by kind (sphere lights are analytic: their icosphere
        triangles are not area lights; nor are triangles of zero area)."""
        em_tris = np.flatnonzero(self.tri_emitter >= 0)
        if self.tri_sphere.size:
            em_tris = em_tris[self.tri_sphere[em_tris] < 0]
        em_tris = em_tris[self.tri_area[em_tris] > 0]
        F, ng, mag = self.tri_geom, self._ng, self._mag
        of_triangle = np.full(self.n_triangles, -1, np.int32)
        of_triangle[em_tris] = np.arange(len(em_tris), dtype=np.int32)
        rad = np.array(self.emitter_radiance).reshape(-1, 3).T
        em_of = self.tri_emitter[em_tris]
        area = AreaLights(
            of_triangle=of_triangle, v0=F[0:3, em_tris], e1=F[3:6, em_tris], e2=F[6:9, em_tris],
            n=ng[:, em_tris], area=self.tri_area[em_tris],
            radiance=rad[:, em_of] if len(em_tris) else np.zeros((3, 0)),
            emitter=em_of, mag=mag[em_tris], offset_scale=OFFSET_SCALE)
        sph_em = self.sph_emitter
        sph_lit = np.flatnonzero(sph_em >= 0)
        of_sphere = np.full(len(sph_em), -1, np.int32)
        of_sphere[sph_lit] = np.arange(len(sph_lit), dtype=np.int32)
        spheres = SphereLights(
            of_sphere=of_sphere, center=self.sph_center[:, sph_lit], radius=self.sph_radius[sph_lit],
            radiance=rad[:, sph_em[sph_lit]] if len(sph_lit) else np.zeros((3, 0)),
            emitter=sph_em[sph_lit], flip=self.sph_sign[sph_lit] < 0,
            inset=0.0 if self.analytic_spheres is not None else SPHERE_INSET,
            offset_scale=OFFSET_SCALE)
        points = [e for e in desc.emitters if e.type == "point"]
        envs = [e for e in desc.emitters if e.type in ("constant", "envmap")]
        lo, hi = self.bbox
        self.lights = SceneLights(
            area=area, spheres=spheres,
            points=PointLights(
                position=np.array([e.position for e in points], np.float64).reshape(-1, 3).T,
                intensity=np.array([e.intensity for e in points], np.float64).reshape(-1, 3).T),
            environment=self._environment(envs[0], float(np.linalg.norm(hi - lo) / 2))
            if envs else None,
            spots=SpotLights.from_descs([e for e in desc.emitters if e.type == "spot"]),
            directionals=DirectionalLights.from_descs(
                [e for e in desc.emitters if e.type == "directional"],
                float(np.linalg.norm(hi - lo) / 2)),
            projectors=ProjectorLights.from_descs([e for e in desc.emitters if e.type == "projector"]))
        self.n_lights = (len(em_tris) + len(sph_lit) + len(points) + len(envs)
                         + self.lights.spots.count + self.lights.directionals.count
                         + self.lights.projectors.count)

    @staticmethod
    def _environment(e, bound_radius):
        """The sky: a constant radiance or an image (envmap)."""
        if e.type == "envmap":
            return EnvMapLight.from_image(e.image, e.scale, e.to_world, bound_radius)
        return EnvironmentLight(np.asarray(e.radiance, np.float64), bound_radius)

    # -- Embree ------------------------------------------------------------------------
    def __getstate__(self):
        """A scene pickles (to render in another process) without its Embree BVH, which
        is rebuilt from the same triangles when it is unpickled."""
        state = self.__dict__.copy()
        state["embree"] = None
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._build_bvh()

    def _build_bvh(self):
        """The Embree BVH of the triangles, without the icospheres of analytic spheres:
        self.bvh_prim then maps Embree's primID to the triangle index (and −1 to −1)."""
        self.embree = None
        self.bvh_prim = None
        faces = self.bvh_faces
        if self.analytic_spheres is not None:
            kept = np.flatnonzero(self.tri_sphere < 0)
            self.bvh_prim = np.append(kept, -1).astype(np.int32)
            faces = faces[kept]
        if len(faces) == 0:
            return
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh
        self.embree = rtcore_scene.EmbreeScene()
        TriangleMesh(self.embree, self.bvh_vertices, np.ascontiguousarray(faces))
        # build now (not on the first render call), from one thread
        self.embree.run(np.zeros((1, 3), np.float32), np.ones((1, 3), np.float32))

    def intersect(self, o, d, tfar=None):
        """Closest hits of rays o + t·d (SoA float32 (3, N), d unit). Returns (prim, u, v, t):
        prim −1 on a miss. With analytic spheres, t is float64 and a sphere hit is the
        sphere's representative triangle with u = v = 0 (Scene.surface solves it)."""
        n = o.shape[1]
        if n == 0 or (self.embree is None and self.analytic_spheres is None):
            z = np.zeros(n, np.float32)
            return np.full(n, -1, np.int32), z, z, z
        if self.embree is None:
            prim = np.full(n, -1, np.int32)
            u = v = np.zeros(n, np.float32)
            # misses keep tfar, or a finite far t as Embree's do (a miss carried along dead,
            # wavefront.arrive's `lost`, then still gets a finite point in surface)
            t = (np.full(n, np.finfo(np.float32).max, np.float32) if tfar is None
                 else np.array(tfar, np.float32))
        else:
            dists = None if tfar is None else np.ascontiguousarray(tfar, np.float32)
            r = self.embree.run(vec.aos(o), vec.aos(d), dists=dists, output=1)
            prim, u, v, t = r["primID"], r["u"], r["v"], r["tfar"]
        if self.analytic_spheres is None:
            return prim, u, v, t
        prim = np.take(self.bvh_prim, prim)     # Embree's primitives → the scene's triangles
        # the nearer of the triangle hit (or tfar) and the spheres' first crossings
        sphere, t = self.analytic_spheres.closest(o, d, t)
        on = np.flatnonzero(sphere >= 0)
        if len(on):
            prim[on] = np.take(self.sphere_prim, sphere[on])
            u[on] = 0
            v[on] = 0
        return prim, u, v, t

    def occluded(self, o, d, tfar):
        """True where something lies on o + t·d, 0 < t < tfar (d need not be unit)."""
        n = o.shape[1]
        if n == 0 or (self.embree is None and self.analytic_spheres is None):
            return np.zeros(n, bool)
        blocked = np.zeros(n, bool)
        if self.embree is not None:
            r = self.embree.run(vec.aos(o), vec.aos(d),
                                dists=np.ascontiguousarray(tfar, np.float32), query="OCCLUDED")
            blocked = r == 0   # embreex: 0 = occluded, −1 = free
        if self.analytic_spheres is not None:
            blocked |= self.analytic_spheres.blocked(o, d, tfar)
        return blocked

    def surface(self, prim, u, v, t, o, d) -> Surface:
        """The hit point and frame of each ray (prim ≥ 0 everywhere)."""
        b1 = u.astype(np.float64, copy=False)
        b2 = v.astype(np.float64, copy=False)
        # hit point rebuilt from the barycentrics in float64 (not o + t·d), then rounded once:
        # p = v0 + b1·e1 + b2·e2, one coordinate at a time (no (9, N) float64 gather)
        p = np.empty((3, len(prim)))
        idx = prim.astype(np.intp)      # converted once, not inside every np.take
        for k in range(3):
            p[k] = (np.take(self.tri_geom[k], idx) + b1 * np.take(self.tri_geom[3 + k], idx)
                    + b2 * np.take(self.tri_geom[6 + k], idx))
        nm = np.take(self.tri_nmag, idx, axis=1)
        ng, mag = nm[0:3], nm[3]
        material, emitter = np.take(self.tri_i, idx, axis=1)
        sphere = np.take(self.tri_sphere, idx) if len(self.sph_radius) else None
        ns = ng
        if self.tri_smooth is not None:
            sm = np.flatnonzero(np.take(self.tri_smooth, prim))
            if len(sm):
                sn = np.take(self.tri_sn, prim[sm], axis=1)
                w0 = (1 - b1[sm] - b2[sm]).astype(np.float32, copy=False)
                w1, w2 = b1[sm].astype(np.float32, copy=False), b2[sm].astype(np.float32, copy=False)
                n_s = vec.normalize(w0 * sn[0:3] + w1 * sn[3:6] + w2 * sn[6:9])
                ns = ng.copy()
                vec.put_cols(ns, sm, n_s)
        hs = np.flatnonzero(sphere >= 0) if sphere is not None else ()
        if len(hs):
            t = t.astype(np.float64, copy=False)
            o_s = vec.cols(o, hs).astype(np.float64, copy=False)
            d_s = vec.cols(d, hs).astype(np.float64, copy=False)
            if self.analytic_spheres is not None:      # t is already the exact root (intersect)
                self._onto_spheres(hs, sphere[hs], o_s + t[hs] * d_s, p)
            else:
                self._refine_spheres(hs, sphere[hs], o_s, d_s, p, t)
            sign = self.sph_sign[sphere[hs]]
            nsph = ((vec.cols(p, hs) - vec.cols(self.sph_center, sphere[hs]))
                    * (sign / self.sph_radius[sphere[hs]])).astype(np.float32, copy=False)
            vec.put_cols(ng, hs, nsph)
            if ns is not ng:
                vec.put_cols(ns, hs, nsph)
            mag[hs] = (vec.max_abs_component(vec.cols(self.sph_center, sphere[hs]))
                       + self.sph_radius[sphere[hs]])
            material[hs] = self.sph_material[sphere[hs]]
        inset = None
        if len(hs) and self.analytic_spheres is None:
            inset = np.zeros(len(prim), np.float32)
            # signed like the normal: the side "into the sphere" is −ng, or +ng when flipped
            inset[hs] = SPHERE_INSET * self.sph_radius[sphere[hs]] * sign
        uv, dpdu, dpdv = self._surface_uv(prim, b1, b2, p) if self.needs_uv else (None,) * 3
        return Surface(p.astype(np.float32, copy=False), ng, ns, mag, t, material, prim,
                       sphere, emitter, inset, uv=uv, dpdu=dpdu, dpdv=dpdv,
                       attributes=self._surface_attributes(prim, b1, b2))

    def _surface_attributes(self, prim, b1, b2) -> dict:
        """The mesh attributes at the hits: a vertex attribute interpolated over its triangle,
        (1 − b1 − b2)·a0 + b1·a1 + b2·a2, a face attribute the triangle's."""
        out = {}
        for name in self.attribute_names:
            g = np.take(self.tri_attributes[name], prim, axis=1)
            if name.startswith("vertex_"):
                k = len(g) // 3
                w1, w2 = b1.astype(np.float32), b2.astype(np.float32)
                g = (1 - w1 - w2) * g[:k] + w1 * g[k:2 * k] + w2 * g[2 * k:]
            out[name] = g
        return out

    def _surface_uv(self, prim, b1, b2, p):
        """(u, v) and dp/du at the hits: interpolated from the triangle's corners, or for
        spheres and disks from the object-space hit point x = M⁻¹ p (shapes.sphere_uv,
        shapes.disk_uv), dp/du then mapped to world space by M's linear part."""
        g = np.take(self.tri_uv, prim, axis=1)
        w1, w2 = b1.astype(np.float32), b2.astype(np.float32)
        uv = g[0:2] + w1 * g[2:4] + w2 * g[4:6]
        dpdu = np.take(self.tri_dpdu, prim, axis=1)
        dpdv = np.take(self.tri_dpdv, prim, axis=1) if self.needs_dpdv else None
        if len(self.uv_kind):
            k = np.take(self.tri_uvmap, prim)
            on = np.flatnonzero(k >= 0)
            if len(on):
                k = k[on]
                a = self.uv_to_object[k]                               # (n, 3, 4)
                x = np.einsum("nij,jn->in", a[:, :, :3], p[:, on]) + a[:, :, 3].T
                sphere = self.uv_kind[k]
                uv_s, du_s, dv_s = shapes.sphere_uv(x)
                uv_d, du_d, dv_d = shapes.disk_uv(x)
                uv[:, on] = np.where(sphere, uv_s, uv_d)
                du = np.where(sphere, du_s, du_d)
                dpdu[:, on] = np.einsum("nij,jn->in", self.uv_to_world[k], du)
                if dpdv is not None:
                    dv = np.where(sphere, dv_s, dv_d)
                    dpdv[:, on] = np.einsum("nij,jn->in", self.uv_to_world[k], dv)
        return uv.astype(np.float32, copy=False), dpdu, dpdv

    def _refine_spheres(self, hs, sph, o, d, p, t):
        """Replace icosphere hits by the exact ray-sphere intersection: the near root from
        outside the sphere, the far root from inside it."""
        c = vec.cols(self.sph_center, sph)
        r = self.sph_radius[sph]
        oc = o - c
        b = vec.dot(oc, d)
        cc = vec.dot(oc, oc) - r * r
        disc = np.sqrt(np.maximum(b * b - cc, 0))
        tt = np.where(cc > 0, -b - disc, -b + disc)
        tt = np.maximum(tt, 0)
        t[hs] = tt
        self._onto_spheres(hs, sph, o + tt * d, p)

    def _onto_spheres(self, hs, sph, q, p):
        """p[:, hs] = the points q (float64) projected onto their spheres, which removes the
        remaining rounding."""
        c = vec.cols(self.sph_center, sph)
        r = self.sph_radius[sph]
        dq = q - c
        vec.put_cols(p, hs, c + dq * (r / np.maximum(vec.length(dq), 1e-300)))

    def spawn(self, surf_p, ng, mag, direction, inset=None):
        """Ray origins just off the surface, on the side `direction` leaves by (float32):
        δ = 2⁻¹⁹·mag is ≥ 16 float32 ulps of the largest coordinate, so the rounding of p
        (½ ulp) and of the sum (½ ulp) cannot bring the origin back through the surface."""
        cos = vec.dot(direction, ng)
        off = mag * np.float32(OFFSET_SCALE)
        if inset is not None:
            # into a sphere: past its inscribed icosphere too, or a grazing ray could slip
            # between the two and never be found (inset < 0: a sphere with flipped normals)
            into = np.where(inset >= 0, cos < 0, cos > 0)
            off = np.where(into, np.maximum(off, np.abs(inset)), off)
        return surf_p + np.copysign(off, cos) * ng

    def camera(self, width=None, height=None, look_at=None):
        """The sensor's camera (look_at: moved to origin, target, up; camera.make_camera)."""
        return make_camera(self.sensor, width, height, look_at)

    def view(self) -> dict:
        """The camera as a viewer starts moving it (camera.view_of)."""
        return view_of(self.sensor, self.bbox)
