"""Write the images and meshes of the textured scenes: scenes/tests/textured.xml (the
reference test of textures and mesh UVs) and scenes/textured_room.xml (the showcase).

    python scenes/tools/make_textured.py

  scenes/tests/textures/grid.png   64x64 sRGB: 8x8 coloured cells with a dark border, a
                                   white mark in the top-left cell (shows v's direction)
  scenes/tests/meshes/pyramid.ply  a square pyramid, binary little endian, per-face UVs
  scenes/tests/meshes/wedge.ply    the same faces as text (ASCII), with vertex normals
  scenes/tests/meshes/box.obj      a box with texture coordinates (vt) and quads
  scenes/textures/floor.png        256x256 sRGB wooden planks
  scenes/textures/tiles.png        64x64 sRGB blue and white tiles
  scenes/meshes/torus.ply          a torus, binary little endian, normals and UVs
  scenes/tests/textures/domes.png  64x64 raw normal map, (n + 1)/2 in 8 bits: 4x4 tiles,
                                   each a low dome, grooves between them
  scenes/tests/textures/domes_height.png  64x64 8-bit gray: the same domes as heights
  scenes/tests/textures/blotches.png      64x64 sRGB gray: soft light and dark blotches
  scenes/tests/textures/leaves.png        64x64 sRGB gray opacity: three leaves, soft at
                                          their edges, a band of half opacity, clear elsewhere
  scenes/tests/textures/slide.bmp         24x16 sRGB BMP: a projector's slide, coloured bars
                                          under a white frame, a dark corner mark (top left)
  scenes/tests/textures/cookie.png        32x32 sRGB gray: a spot light's cookie, rings and
                                          a bar (the light's x axis)

Deterministic (fixed seeds): the output is the same on every run.
"""
from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
from PIL import Image

SCENES = Path(__file__).resolve().parent.parent


def grid_png(path: Path):
    n, cell = 64, 8
    y, x = np.mgrid[0:n, 0:n]
    cx, cy = x // cell, y // cell
    img = np.stack((40 + 26 * cx, 40 + 26 * cy, 200 - 20 * ((cx + cy) % 8)), -1)
    border = (x % cell == 0) | (y % cell == 0)
    img[border] = 20
    img[1:4, 1:4] = 250
    Image.fromarray(img.astype(np.uint8)).save(path)


def floor_png(path: Path):
    rng = np.random.default_rng(5)
    n = 256
    y, x = np.mgrid[0:n, 0:n].astype(np.float64)
    plank = (y // 32).astype(int)
    offset = rng.integers(0, n, 8)[plank]
    shade = rng.uniform(0.75, 1.0, 8)[plank]
    grain = 0.08 * np.sin((x + offset) * 0.09 + 3 * np.sin(y * 0.05 + plank)) + \
        0.04 * np.sin(y * 1.3 + x * 0.02)
    base = np.array([150, 96, 52.0]) * (shade + grain)[..., None]
    base[(y % 32) < 2] *= 0.35                         # gaps between the planks
    base[((x + offset) % 128) < 2] *= 0.45             # plank ends
    Image.fromarray(np.clip(base, 0, 255).astype(np.uint8)).save(path)


def tiles_png(path: Path):
    n = 64
    y, x = np.mgrid[0:n, 0:n]
    blue = ((x // 16) + (y // 16)) % 2 == 0
    img = np.where(blue[..., None], [30, 70, 160], [235, 235, 225])
    img[(x % 16 == 0) | (y % 16 == 0)] = [120, 120, 120]
    Image.fromarray(img.astype(np.uint8)).save(path)


def pyramid():
    """A square pyramid on y = 0 (base [−1, 1]², apex (0, 1.4, 0)): four sides and the
    base, each face with its own corners and UVs. Vertices (x, y, z, u, v), triangles."""
    apex, base = (0.0, 1.4, 0.0), [(-1, 0, 1), (1, 0, 1), (1, 0, -1), (-1, 0, -1)]
    verts, faces = [], []
    for i in range(4):
        a, b = base[i], base[(i + 1) % 4]
        k = len(verts)
        verts += [(*a, 0.0, 1.0), (*b, 1.0, 1.0), (*apex, 0.5, 0.0)]
        faces.append((k, k + 1, k + 2))
    k = len(verts)
    for (x, y, z) in base[::-1]:
        verts.append((x, y, z, (x + 1) / 2, (z + 1) / 2))
    faces += [(k, k + 1, k + 2), (k, k + 2, k + 3)]
    return np.array(verts), np.array(faces)


def ply_binary(path: Path, verts, faces, names):
    header = ["ply", "format binary_little_endian 1.0", "comment PathLab test mesh",
              f"element vertex {len(verts)}"]
    header += [f"property float {n}" for n in names]
    header += [f"element face {len(faces)}", "property list uchar int vertex_indices",
               "end_header"]
    body = b"".join(struct.pack(f"<{len(names)}f", *v) for v in verts)
    body += b"".join(struct.pack("<B3i", 3, *f) for f in faces)
    path.write_bytes(("\n".join(header) + "\n").encode() + body)


def ply_ascii(path: Path, verts, faces, names):
    lines = ["ply", "format ascii 1.0", f"element vertex {len(verts)}"]
    lines += [f"property float {n}" for n in names]
    lines += [f"element face {len(faces)}", "property list uchar int vertex_indices",
              "end_header"]
    lines += [" ".join(f"{c:.6g}" for c in v) for v in verts]
    lines += ["3 " + " ".join(str(i) for i in f) for f in faces]
    path.write_text("\n".join(lines) + "\n")


def wedge():
    """A triangular prism (a wedge) with smooth-ish vertex normals on its slanted side:
    vertices (x, y, z, nx, ny, nz, s, t)."""
    p = np.array([[-1, 0, -0.6], [1, 0, -0.6], [1, 0, 0.6], [-1, 0, 0.6],
                  [-1, 0.9, -0.6], [1, 0.9, -0.6]], float)
    quads = [(4, 5, 1, 0), (3, 2, 5, 4), (0, 1, 2, 3)]
    tris = [(3, 4, 0), (5, 2, 1)]
    verts, faces = [], []
    for q in quads:
        a, b, c = p[q[0]], p[q[1]], p[q[2]]
        n = np.cross(b - a, c - a)
        n /= np.linalg.norm(n)
        k = len(verts)
        for (s, t), i in zip(((0, 0), (1, 0), (1, 1), (0, 1)), q):
            verts.append((*p[i], *n, s, t))
        faces += [(k, k + 1, k + 2), (k, k + 2, k + 3)]
    for tri in tris:
        a, b, c = p[tri[0]], p[tri[1]], p[tri[2]]
        n = np.cross(b - a, c - a)
        n /= np.linalg.norm(n)
        k = len(verts)
        for (s, t), i in zip(((0, 0), (1, 0), (0.5, 1)), tri):
            verts.append((*p[i], *n, s, t))
        faces.append((k, k + 1, k + 2))
    return np.array(verts), np.array(faces)


def box_obj(path: Path):
    """A unit box [−0.5, 0.5]³ as six quads, each with texture coordinates [0, 1]²."""
    lines = ["# a box with texture coordinates, written by scenes/tools/make_textured.py"]
    corners = [(x, y, z) for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]
    lines += [f"v {x:g} {y:g} {z:g}" for x, y, z in corners]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1"]
    faces = [(1, 2, 4, 3), (5, 7, 8, 6), (1, 5, 6, 2), (3, 4, 8, 7), (1, 3, 7, 5), (2, 6, 8, 4)]
    for f in faces:
        lines.append("f " + " ".join(f"{v}/{t}" for v, t in zip(f, (1, 2, 3, 4))))
    path.write_text("\n".join(lines) + "\n")


def torus(R=1.0, r=0.4, nu=48, nv=24):
    """A torus around the y axis: (x, y, z, nx, ny, nz, u, v), u along the big circle."""
    verts, faces = [], []
    for i in range(nu + 1):
        phi = 2 * np.pi * i / nu
        for j in range(nv + 1):
            theta = 2 * np.pi * j / nv
            n = np.array([np.cos(theta) * np.cos(phi), np.sin(theta), np.cos(theta) * np.sin(phi)])
            c = np.array([R * np.cos(phi), 0, R * np.sin(phi)])
            verts.append((*(c + r * n), *n, i / nu, j / nv))
    for i in range(nu):
        for j in range(nv):
            a, b = i * (nv + 1) + j, (i + 1) * (nv + 1) + j
            faces += [(a, a + 1, b + 1), (a, b + 1, b)]
    return np.array(verts), np.array(faces)


def domes(n=64, tiles=4):
    """Heights h in [0, 1] of tiles^2 domes on an n x n image, and their normals (3, n, n)
    for the image's u to the right and v down (rows), slopes in tile units."""
    y, x = (np.mgrid[0:n, 0:n] + 0.5) / (n / tiles)
    fx, fy = x % 1 - 0.5, y % 1 - 0.5
    r2 = (fx * fx + fy * fy) / 0.2
    h = np.where(r2 < 1, np.sqrt(np.maximum(1 - r2, 0)), 0)
    gx, gy = np.gradient(h, axis=1) * (n / tiles) * 0.15, np.gradient(h, axis=0) * (n / tiles) * 0.15
    normal = np.stack((-gx, -gy, np.ones_like(h)))
    return h, normal / np.linalg.norm(normal, axis=0)


def maps_png(folder: Path):
    h, normal = domes()
    Image.fromarray(np.round((normal.transpose(1, 2, 0) + 1) / 2 * 255).astype(np.uint8)).save(
        folder / "domes.png")
    Image.fromarray(np.round(h * 255).astype(np.uint8)).save(folder / "domes_height.png")
    y, x = np.mgrid[0:64, 0:64] / 64
    b = 0.5 + 0.5 * np.sin(2 * np.pi * (2 * x + 0.3 * np.sin(6 * y))) * np.cos(2 * np.pi * 3 * y)
    Image.fromarray(np.round(255 * np.clip(b, 0, 1)).astype(np.uint8)).save(folder / "blotches.png")


def leaves_png(path: Path):
    """Three leaves (ellipses, opaque, soft at their edges over about two texels), a vertical
    band of half opacity (sRGB 188: linear 0.50), the rest clear."""
    n = 64
    y, x = (np.mgrid[0:n, 0:n] + 0.5) / n
    a = np.zeros((n, n))
    for cx, cy, rx, ry, turn in ((0.3, 0.3, 0.22, 0.12, 0.6), (0.62, 0.55, 0.25, 0.14, -0.9),
                                 (0.35, 0.78, 0.16, 0.09, 0.2)):
        c, s = np.cos(turn), np.sin(turn)
        u, v = (c * (x - cx) + s * (y - cy)) / rx, (-s * (x - cx) + c * (y - cy)) / ry
        a = np.maximum(a, np.clip((1 - np.hypot(u, v)) * min(rx, ry) * n / 2, 0, 1))
    srgb = np.round(255 * a)
    srgb[:, 54:60] = np.maximum(srgb[:, 54:60], 188)
    Image.fromarray(srgb.astype(np.uint8)).save(path)


def slide_bmp(path: Path):
    w, h = 24, 16
    y, x = np.mgrid[0:h, 0:w]
    bars = np.array([[230, 60, 40], [240, 200, 40], [60, 190, 70], [40, 110, 230],
                     [170, 60, 200], [250, 250, 250]])
    img = bars[(x * len(bars)) // w].astype(np.float64)
    img *= (0.35 + 0.65 * (y / (h - 1)))[..., None]         # darker toward the top
    frame = (x == 0) | (x == w - 1) | (y == 0) | (y == h - 1)
    img[frame] = 255
    img[1:4, 1:4] = 10
    Image.fromarray(np.round(img).astype(np.uint8)).save(path, format="BMP")


def cookie_png(path: Path):
    n = 32
    y, x = (np.mgrid[0:n, 0:n] + 0.5) / n - 0.5
    r = np.hypot(x, y)
    c = 0.55 + 0.45 * np.cos(2 * np.pi * 3 * r)
    c[(np.abs(y) < 0.06) & (x > 0)] = 1.0
    c[r > 0.5] = 0.2
    Image.fromarray(np.round(255 * c).astype(np.uint8)).save(path)


def main():
    tests = SCENES / "tests"
    (tests / "textures").mkdir(exist_ok=True)
    (tests / "meshes").mkdir(exist_ok=True)
    (SCENES / "textures").mkdir(exist_ok=True)
    (SCENES / "meshes").mkdir(exist_ok=True)
    grid_png(tests / "textures" / "grid.png")
    maps_png(tests / "textures")
    leaves_png(tests / "textures" / "leaves.png")
    slide_bmp(tests / "textures" / "slide.bmp")
    cookie_png(tests / "textures" / "cookie.png")
    v, f = pyramid()
    ply_binary(tests / "meshes" / "pyramid.ply", v, f, ("x", "y", "z", "u", "v"))
    v, f = wedge()
    ply_ascii(tests / "meshes" / "wedge.ply", v, f, ("x", "y", "z", "nx", "ny", "nz", "s", "t"))
    box_obj(tests / "meshes" / "box.obj")
    floor_png(SCENES / "textures" / "floor.png")
    tiles_png(SCENES / "textures" / "tiles.png")
    v, f = torus()
    ply_binary(SCENES / "meshes" / "torus.ply", v, f, ("x", "y", "z", "nx", "ny", "nz", "u", "v"))


if __name__ == "__main__":
    main()
