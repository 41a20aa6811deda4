"""The shapes of a scene as flat per-triangle tables, the geometry half of the compiled Scene.

Every shape becomes world-space triangles (a sphere: an icosphere of SPHERE_LEVEL, which
compile.py's Scene tests exactly or traces through the BVH), and the triangles of all shapes
become tables of one column a triangle that the wavefront integrator gathers from with one
np.take per bounce: geometry (tri_geom: v0, e1, e2; the unit normal and offset scale), ids
(material, emitting triangle, sphere), the corner normals of smooth meshes, and, where the
scene's materials need them, texture coordinates, dp/du and dp/dv (Mitsuba's
parametrisations) and the mesh attributes that textures look up. Embree's indexed mesh of
the same triangles (bvh_vertices, bvh_faces) is filled on the way.
"""
from __future__ import annotations

import numpy as np

from . import shapes
from .. import vec
# the module, not its names: renderer.bsdfs imports the scene package (see builders.py)
from .. import bsdfs
from .description import BSDFDesc, ShapeDesc
from ..errors import SceneError
from ..textures import MeshAttribute

SPHERE_LEVEL = 5          # the icosphere of a sphere: 20 · 4⁵ triangles


def _descs(desc: BSDFDesc | None):
    """A BSDF description and every one nested in it."""
    if desc is not None:
        yield desc
        for inner in desc.nested:
            yield from _descs(inner)


def _textured(desc: BSDFDesc | None) -> bool:
    """A BSDF (or one nested in it) has a parameter given by a texture."""
    return any(d.textures for d in _descs(desc))


def _anisotropic(desc: BSDFDesc | None) -> bool:
    """A BSDF (or one nested in it) with anisotropic roughness (alpha_u != alpha_v), or one
    that perturbs the shading frame (normal and bump maps, relative to Mitsuba's)."""
    return any("alpha_v" in d.params or bsdfs.REGISTRY[d.type].perturbs_frame for d in _descs(desc))


def _needs_dpdv(desc: BSDFDesc | None) -> bool:
    """A BSDF (or one nested in it) that needs dp/dv as well as dp/du (bump maps)."""
    return any(bsdfs.REGISTRY[d.type].needs_dpdv for d in _descs(desc))


def mesh_attributes(desc: BSDFDesc | None) -> set[str]:
    """The names of the mesh attributes that the textures of a BSDF (and of those nested in
    it) look up."""
    return {t.name for d in _descs(desc) for t in d.textures.values()
            if isinstance(t, MeshAttribute)}


class TriangleTables:
    """The Scene's geometry: _compile_shapes(shape_descs) fills its per-triangle tables (the
    attributes documented in each method), using the Scene's _material for the material ids."""

    def _compile_shapes(self, shape_descs: list[ShapeDesc]):
        meshes, mats, emitters, spheres_of_tri = [], [], [], []
        sph_c, sph_r, sph_mat, sph_em, sph_flip = [], [], [], [], []
        #: anisotropic roughness is oriented by dp/du: such scenes shade in Mitsuba's frame
        #: (vec.tangent_frame), the others keep vec.onb's
        self.tangent_frames = any(_anisotropic(s.bsdf) for s in shape_descs)
        #: texture coordinates are computed only for scenes with a textured material (or
        #: tangent frames)
        self.needs_uv = self.tangent_frames or any(_textured(s.bsdf) for s in shape_descs)
        #: bump maps need dp/dv too; mesh_attribute textures the named attributes at the hits
        self.needs_dpdv = any(_needs_dpdv(s.bsdf) for s in shape_descs)
        self.attribute_names = sorted(set().union(*(mesh_attributes(s.bsdf) for s in shape_descs)))
        corner_attrs = []
        corner_uvs, uv_map_of_tri, uv_maps = [], [], []
        self.emitter_radiance = []        # per emitter id: radiance (3,)
        self.emitter_source = []
        for shape in shape_descs:
            mat = self._material(shape.bsdf, shape.emitter)
            em = -1
            if shape.emitter is not None:
                em = len(self.emitter_radiance)
                self.emitter_radiance.append(np.asarray(shape.emitter.radiance, np.float64))
                self.emitter_source.append(shape.emitter.source)
            v, f, vn, sph, cuv = self._shape_triangles(shape, self.needs_uv)
            if self.attribute_names:
                corner_attrs.append(self._corner_attributes(shape, f))
            if self.needs_uv:
                corner_uvs.append(cuv if cuv is not None else np.zeros((len(f), 3, 2)))
                if cuv is None:            # sphere, disk: (u, v) from the object-space point
                    uv_maps.append((shape.type, np.linalg.inv(shape.to_world)[:3],
                                    np.asarray(shape.to_world, np.float64)[:3, :3]))
                uv_map_of_tri.append(np.full(len(f), len(uv_maps) - 1 if cuv is None else -1,
                                             np.int32))
            if sph is not None:
                sph_c.append(shape.center); sph_r.append(shape.radius)
                sph_mat.append(mat); sph_em.append(em); sph_flip.append(shape.flip_normals)
                sph_id = len(sph_c) - 1
            else:
                sph_id = -1
            meshes.append((v, f, vn))
            mats.append(np.full(len(f), mat, np.int32))
            emitters.append(np.full(len(f), em, np.int32))
            spheres_of_tri.append(np.full(len(f), sph_id, np.int32))
        self.n_triangles = T = int(sum(len(f) for _, f, _ in meshes))
        self._triangle_tables(meshes)
        #: (2, T) int32: material and emitter, gathered at every hit
        self.tri_i = np.empty((2, T), np.int32)
        self.tri_material, self.tri_emitter = self.tri_i        # (views of its rows)
        if T:
            np.concatenate(mats, out=self.tri_material)
            np.concatenate(emitters, out=self.tri_emitter)
        self.tri_sphere = np.concatenate(spheres_of_tri) if T else np.zeros(0, np.int32)
        self.sph_center = np.array(sph_c, np.float64).reshape(-1, 3).T
        self.sph_radius = np.array(sph_r, np.float64)
        self.sph_material = np.array(sph_mat, np.int32)
        self.sph_emitter = np.array(sph_em, np.int32)
        #: +1 for outward normals, −1 for flip_normals (inward: seen and lit from inside)
        self.sph_sign = np.where(np.array(sph_flip, bool), -1.0, 1.0)
        used = np.unique(self.tri_material) if T else np.zeros(0, int)
        self.used_materials = [int(m) for m in used]
        if self.needs_uv:
            self._compile_uv(corner_uvs, uv_map_of_tri, uv_maps)
        if self.attribute_names:
            self._compile_attributes(corner_attrs)

    def _corner_attributes(self, shape: ShapeDesc, faces) -> dict:
        """name -> (F, 3, k) the values of a vertex attribute at the corners of each face,
        or (F, 1, k) a face attribute's (zeros for a shape without it: the loader lets no
        material use an attribute its shape lacks)."""
        have = shape.mesh.attributes if shape.mesh is not None else {}
        out = {}
        for name in self.attribute_names:
            a = have.get(name)
            if a is None:
                out[name] = None
            elif name.startswith("vertex_"):
                out[name] = np.asarray(a, np.float32)[faces]
            else:
                out[name] = np.asarray(a, np.float32)[:, None, :]
        return {"count": len(faces), **out}

    def _compile_attributes(self, corner_attrs):
        """Per attribute, (3k, T) float32 corner values (vertex) or (k, T) (face), k the most
        channels any shape gives it (a one-channel attribute beside three is repeated)."""
        self.tri_attributes = {}
        for name in self.attribute_names:
            k = max((c[name].shape[2] for c in corner_attrs if c[name] is not None), default=1)
            corners = 3 if name.startswith("vertex_") else 1
            parts = []
            for c in corner_attrs:
                a = c[name]
                if a is None:
                    a = np.zeros((c["count"], corners, k), np.float32)
                elif a.shape[2] != k:
                    a = np.repeat(a, k, axis=2)
                parts.append(a)
            table = np.concatenate(parts) if parts else np.zeros((0, corners, k), np.float32)
            self.tri_attributes[name] = np.ascontiguousarray(
                table.reshape(len(table), corners * k).T)

    def _triangle_tables(self, meshes):
        """The per-triangle tables from the shapes' world-space (vertices, faces, vertex
        normals or None), filled shape by shape: tri_geom (9, T) float64 v0, e1 = v1 − v0,
        e2 = v2 − v0; the float64 unit geometric normal and offset scale max|v| (_ng, _mag,
        for the lights; float32 in tri_nmag), tri_area; tri_sn (9, T) float32 corner normals
        and tri_smooth where a mesh has them; the bounding box; and for Embree one indexed
        mesh of float32 vertices (bvh_vertices, bvh_faces)."""
        T = self.n_triangles
        self.tri_geom = np.empty((9, T))
        self._ng, self._mag, self.tri_area = np.empty((3, T)), np.empty(T), np.empty(T)
        self.bvh_vertices = np.empty((sum(len(v) for v, _, _ in meshes), 3), np.float32)
        self.bvh_faces = np.empty((T, 3), np.int32)
        smooth = any(vn is not None for _, _, vn in meshes)
        self.tri_smooth = np.zeros(T, bool) if smooth else None
        if smooth:
            self.tri_sn = np.zeros((9, T), np.float32)         # n0, n1, n2
        lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
        start = first_vertex = 0
        for v, f, vn in meshes:
            end, part = start + len(f), slice(start, start + len(f))
            vt = np.ascontiguousarray(v.T)                             # (3, V)
            c0, c1, c2 = (vt[:, f[:, k]] for k in range(3))            # (3, F) corners
            g = self.tri_geom[:, part]
            g[0:3] = c0
            np.subtract(c1, c0, out=g[3:6])
            np.subtract(c2, c0, out=g[6:9])
            n = vec.cross(g[3:6], g[6:9])
            ln = vec.length(n)
            self.tri_area[part] = 0.5 * ln
            self._ng[:, part] = n / np.where(ln > 0, ln, 1)
            # max |coordinate| over the corners: the vertices' own maxima, gathered
            vmag = np.abs(vt).max(axis=0)
            np.maximum(np.maximum(vmag[f[:, 0]], vmag[f[:, 1]]), vmag[f[:, 2]],
                       out=self._mag[part])
            if len(f):                        # the box of the vertices that faces use
                used = np.zeros(len(v), bool)
                used[f] = True
                inside = vt if used.all() else vt[:, used]
                lo = np.minimum(lo, inside.min(axis=1))
                hi = np.maximum(hi, inside.max(axis=1))
            if vn is not None:
                self.tri_smooth[part] = True
                nt = np.ascontiguousarray(vn.T)
                for k in range(3):
                    self.tri_sn[3 * k:3 * k + 3, part] = nt[:, f[:, k]]
            self.bvh_vertices[first_vertex:first_vertex + len(v)] = v
            self.bvh_faces[part] = f + first_vertex
            start, first_vertex = end, first_vertex + len(v)
        self.bbox = (lo, hi) if T else (np.zeros(3), np.zeros(3))

    def _compile_uv(self, corner_uvs, uv_map_of_tri, uv_maps):
        """Per triangle: (6, T) uv0, uv1 − uv0, uv2 − uv0 for the interpolation
        uv = uv0 + b1·(uv1 − uv0) + b2·(uv2 − uv0), and (3, T) dp/du, the solution of
        [dp1 dp2] = [dp/du dp/dv] · [duv1 duv2] (Mitsuba's mesh: dp/du = p1 − p0 where
        the uv triangle is degenerate); the analytic maps of spheres and disks."""
        T = self.n_triangles
        C = np.concatenate(corner_uvs) if T else np.zeros((0, 3, 2))
        uv0, d1, d2 = C[:, 0].T, (C[:, 1] - C[:, 0]).T, (C[:, 2] - C[:, 0]).T
        self.tri_uv = np.vstack((uv0, d1, d2)).astype(np.float32)
        dp1, dp2 = self.tri_geom[3:6], self.tri_geom[6:9]
        det = d1[0] * d2[1] - d1[1] * d2[0]
        ok = det != 0
        inv = np.divide(1.0, det, out=np.zeros_like(det), where=ok)
        self.tri_dpdu = np.where(ok, (d2[1] * dp1 - d1[1] * dp2) * inv, dp1).astype(np.float32)
        if self.needs_dpdv:      # Mitsuba's mesh: dp/dv = p2 − p0 where the uv are degenerate
            self.tri_dpdv = np.where(ok, (d1[0] * dp2 - d2[0] * dp1) * inv, dp2).astype(np.float32)
        self.tri_uvmap = np.concatenate(uv_map_of_tri) if T else np.zeros(0, np.int32)
        self.uv_kind = np.array([kind == "sphere" for kind, _, _ in uv_maps], bool)
        self.uv_to_object = np.array([m for _, m, _ in uv_maps]).reshape(-1, 3, 4)
        self.uv_to_world = np.array([m for _, _, m in uv_maps]).reshape(-1, 3, 3)

    @staticmethod
    def _shape_triangles(shape: ShapeDesc, needs_uv: bool = False):
        """World-space vertices, faces, optional vertex normals; sphere flag; with needs_uv
        the (F, 3, 2) uv of every face corner (None for spheres and disks, whose uv is
        computed from the hit point)."""
        sphere = None
        if shape.type == "sphere":
            v, f = shapes.icosphere(SPHERE_LEVEL)
            v = shape.center[None, :] + shape.radius * v
            m = np.eye(4)
            sphere = True
        else:
            if shape.type == "rectangle":
                v, f = shapes.rectangle()
            elif shape.type == "disk":
                v, f = shapes.disk()
            elif shape.type == "cube":
                v, f = shapes.cube()
            elif shape.mesh is not None:              # a mesh file, or a cylinder
                v, f = shape.mesh.vertices, shape.mesh.faces
            else:
                raise SceneError(f"unsupported shape type {shape.type!r}", shape.source.file,
                                 shape.source.line, shape.source.element)
            m = np.asarray(shape.to_world, np.float64)
            v = v @ m[:3, :3].T + m[:3, 3]
        vn = None
        mesh = shape.mesh is not None
        if mesh:
            if shape.mesh.normals is not None and not shape.face_normals:
                inv_t = np.linalg.inv(m[:3, :3]).T
                vn = shape.mesh.normals @ inv_t.T
            elif shape.smooth_normals:
                vn = None  # computed below, in world space
        f = np.asarray(f, np.int64)
        cuv = shapes.corner_uv(shape.type, f, shape.mesh.uv if mesh else None) if needs_uv else None
        if sphere is None and np.linalg.det(m[:3, :3]) < 0:
            f = f[:, ::-1]                 # a mirroring transform keeps normals outward
            cuv = None if cuv is None else cuv[:, ::-1]
        if shape.flip_normals:
            f = f[:, ::-1]
            cuv = None if cuv is None else cuv[:, ::-1]
            if vn is not None:
                vn = -vn
        if mesh and shape.smooth_normals and not shape.face_normals:
            vn = shapes.vertex_normals(v, f)
        if vn is not None:
            ln = np.linalg.norm(vn, axis=1, keepdims=True)
            vn = np.divide(vn, ln, out=np.zeros_like(vn), where=ln > 0)
        return v, f, vn, sphere, cuv
