"""Shapes as triangles: Mitsuba's rectangle, disk, cube, sphere and cylinder in object space.

Each function returns (vertices (V, 3) float64, faces (F, 3) int64) with counter-clockwise
winding seen from the side the normal points to, so cross(v1 − v0, v2 − v0) is the normal.

Their (u, v) parametrisations are Mitsuba 3's: the rectangle's and the cube's are affine on
every face, so per-vertex values (`rectangle_uv`, `cube_uv`) interpolate exactly; the disk's
polar (r, φ/2π) and the sphere's (φ/2π, θ/π) are not, and are computed from the object-space
hit point (`disk_uv`, `sphere_uv`), with the tangent dp/du in object space.
"""
from __future__ import annotations

import numpy as np


def rectangle():
    """The square [−1, 1]² in the xy plane, normal +z."""
    v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float64)
    return v, np.array([[0, 1, 2], [0, 2, 3]])


def rectangle_uv():
    """(u, v) = ((x + 1)/2, (y + 1)/2) at rectangle()'s vertices."""
    v, _ = rectangle()
    return (v[:, :2] + 1) / 2


#: Mitsuba's cube: on the face (axis, sign), u and v are (s·x_a + 1)/2 for these
#: (a, s) pairs (read off the texture coordinates of its 24 vertices)
CUBE_UV_AXES = {(0, -1): ((1, 1), (2, 1)), (0, 1): ((1, 1), (2, -1)),
                (1, -1): ((2, 1), (0, 1)), (1, 1): ((0, -1), (2, -1)),
                (2, -1): ((1, -1), (0, 1)), (2, 1): ((1, 1), (0, 1))}


def cube_uv():
    """(u, v) at cube()'s vertices: four per face, in the order cube() makes them."""
    v, _ = cube()
    uv = np.zeros((len(v), 2))
    k = 0
    for axis in range(3):
        for sign in (-1, 1):
            for c, (a, s) in enumerate(CUBE_UV_AXES[(axis, sign)]):
                uv[k:k + 4, c] = (s * v[k:k + 4, a] + 1) / 2
            k += 4
    return uv


def corner_uv(kind: str, faces, mesh_uv):
    """(F, 3, 2) (u, v) at the corners of the faces of a shape, or None for the sphere and
    the disk (their uv comes from the hit point). A mesh without texture coordinates gets
    Mitsuba's: (u, v) = the barycentric coordinates (b1, b2) of the hit in its triangle."""
    if kind in ("sphere", "disk"):
        return None
    if kind == "rectangle":
        return rectangle_uv()[faces]
    if kind == "cube":
        return cube_uv()[faces]
    if mesh_uv is not None:
        return mesh_uv[faces]
    return np.broadcast_to(np.array([[0.0, 0], [1, 0], [0, 1]]), (len(faces), 3, 2)).copy()


def disk_uv(local):
    """(u, v) = (r, φ/2π) of object-space points (3, n) of the disk, φ in [0, 2π), and
    dp/du = (cos φ, sin φ, 0) (along +x at the centre), dp/dv = 2π r (−sin φ, cos φ, 0)."""
    x, y = local[0], local[1]
    r = np.hypot(x, y)
    phi = np.arctan2(y, x)
    phi = np.where(phi < 0, phi + 2 * np.pi, phi)
    safe = np.where(r > 0, r, 1)
    cos, sin = np.where(r > 0, x / safe, 1), np.where(r > 0, y / safe, 0)
    return (np.stack((np.minimum(r, 1), phi / (2 * np.pi))), np.stack((cos, sin, 0 * r)),
            2 * np.pi * r * np.stack((-sin, cos, 0 * r)))


def sphere_uv(local):
    """(u, v) = (φ/2π, θ/π) of object-space points (3, n) on the unit sphere, φ in
    [0, 2π), θ from +z, dp/du = 2π (−y, x, 0) and dp/dv = π (z cos φ, z sin φ, −ρ),
    ρ = √(x² + y²) (π (1, 0, 0) at the poles)."""
    x, y, z = local
    phi = np.arctan2(y, x)
    phi = np.where(phi < 0, phi + 2 * np.pi, phi)
    theta = np.arccos(np.clip(z, -1, 1))
    rho = np.hypot(x, y)
    safe = np.where(rho > 0, rho, 1)
    dv = np.where(rho > 0, np.stack((z * x / safe, z * y / safe, -rho)),
                  np.array([[1.0], [0], [0]]))
    return (np.stack((phi / (2 * np.pi), theta / np.pi)),
            2 * np.pi * np.stack((-y, x, 0 * z)), np.pi * dv)


def cube():
    """[−1, 1]³ with outward normals, two triangles a face."""
    verts, faces = [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            u, w = (axis + 1) % 3, (axis + 2) % 3
            quad = []
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = np.zeros(3)
                p[axis], p[u], p[w] = sign, a, b
                quad.append(p)
            base = len(verts)
            verts += quad
            # (u, w, axis) is right-handed, so this winding faces +axis; flip for −axis
            faces += [[base, base + 1, base + 2], [base, base + 2, base + 3]] if sign > 0 else \
                     [[base, base + 2, base + 1], [base, base + 3, base + 2]]
    return np.array(verts), np.array(faces)


def disk(segments: int = 512):
    """The unit disk in the xy plane, normal +z: a fan whose radius is stretched so that the
    polygon has the disk's exact area π (emitted power is then exact)."""
    theta = 2 * np.pi / segments
    r = np.sqrt(theta / np.sin(theta))
    phi = theta * np.arange(segments)
    rim = np.stack((r * np.cos(phi), r * np.sin(phi), np.zeros(segments)), 1)
    v = np.vstack(([0.0, 0.0, 0.0], rim))
    i = np.arange(segments)
    f = np.stack((np.zeros(segments, int), 1 + i, 1 + (i + 1) % segments), 1)
    return v, f


def icosphere(level: int = 5):
    """A unit icosphere inscribed in the sphere (vertices on it, faces inside). The renderer
    uses it only to find which sphere a ray hits; the hit itself is solved analytically."""
    t = (1 + 5 ** 0.5) / 2
    v = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t],
         [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    v = np.array(v, np.float64)
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    f = np.array(f, np.int64)
    for _ in range(level):
        edges = np.concatenate((f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]))
        edges.sort(axis=1)
        uniq, inv = np.unique(edges, axis=0, return_inverse=True)
        mid = v[uniq[:, 0]] + v[uniq[:, 1]]
        mid /= np.linalg.norm(mid, axis=1, keepdims=True)
        m = len(v) + inv.reshape(3, -1).T          # midpoints of edges 01, 12, 20
        v = np.vstack((v, mid))
        a, b, c = f[:, 0], f[:, 1], f[:, 2]
        f = np.concatenate((np.stack((a, m[:, 0], m[:, 2]), 1), np.stack((b, m[:, 1], m[:, 0]), 1),
                            np.stack((c, m[:, 2], m[:, 1]), 1), m))
    return v, f


#: the sides of a tessellated cylinder: its facets lie within 1.9e-5·r of the surface
CYLINDER_SEGMENTS = 512
#: the longest side of its triangles over the shortest, at most: Embree's barycentrics of a
#: needle-thin triangle lose precision along it (a cylinder of one ring of 512 facets
#: slid its hits by 2e-4 of its length along the surface)
CYLINDER_ASPECT = 8


def cylinder(segments: int = CYLINDER_SEGMENTS, rings: int = 1):
    """Mitsuba's cylinder in object space, radius 1 around +z, z in [0, 1], no caps, normals
    outward, as `rings` bands of `segments` facets: (vertices, faces, normals, uv), its uv
    Mitsuba's (u, v) = (φ/2π, z) with a seam of duplicated vertices at φ = 0. As the disk's,
    the radius is stretched so that the prism has the cylinder's exact area 2π (its emitted
    power is exact); the normals are the cylinder's own at the vertices."""
    theta = 2 * np.pi / segments
    r = theta / (2 * np.sin(theta / 2))
    phi = theta * np.arange(segments + 1)
    ring = np.stack((np.cos(phi), np.sin(phi)), 1)
    z = np.repeat(np.linspace(0.0, 1.0, rings + 1), segments + 1)
    u = np.tile(phi / (2 * np.pi), rings + 1)
    u[segments::segments + 1] = 1.0                        # the seam's far side: u = 1 exactly
    v = np.column_stack((r * np.tile(ring, (rings + 1, 1)), z))
    n = np.column_stack((np.tile(ring, (rings + 1, 1)), np.zeros(len(z))))
    i, k = np.meshgrid(np.arange(segments), np.arange(rings))
    b0 = (k * (segments + 1) + i).ravel()
    b1, t0, t1 = b0 + 1, b0 + segments + 1, b0 + segments + 2
    f = np.concatenate((np.stack((b0, b1, t1), 1), np.stack((b0, t1, t0), 1)))
    return v, f, n, np.column_stack((u, z))


def cylinder_rings(radius: float, length: float, segments: int = CYLINDER_SEGMENTS) -> int:
    """How many bands keep the facets of a cylinder within CYLINDER_ASPECT."""
    width = 2 * np.pi * radius / segments
    return int(min(4096, max(1, np.ceil(length / (CYLINDER_ASPECT * width)))))


def vertex_normals(v, f):
    """Smooth vertex normals, each the angle-weighted mean of the faces around the vertex
    (Thürmer and Wüthrich 1998), as Mitsuba computes them for meshes without normals."""
    n = np.zeros_like(v)
    p = v[f]                                              # (F, 3, 3)
    fn = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    fl = np.linalg.norm(fn, axis=1, keepdims=True)
    fn = np.divide(fn, fl, out=np.zeros_like(fn), where=fl > 0)
    for k in range(3):
        e1 = p[:, (k + 1) % 3] - p[:, k]
        e2 = p[:, (k + 2) % 3] - p[:, k]
        l1 = np.linalg.norm(e1, axis=1)
        l2 = np.linalg.norm(e2, axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            c = np.clip(np.einsum("ij,ij->i", e1, e2) / (l1 * l2), -1, 1)
        angle = np.nan_to_num(np.arccos(c))
        np.add.at(n, f[:, k], fn * angle[:, None])
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, ln, out=np.zeros_like(n), where=ln > 0)
