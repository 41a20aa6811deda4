"""The PLY reader (renderer/scene/ply.py): the three encodings, the property names Mitsuba
reads, polygons, what it reads over, its errors; and PLY shapes in scenes against Mitsuba 3
(shading normals under to_world, flip_normals and face_normals)."""
from __future__ import annotations

import struct

import numpy as np
import pytest

from renderer.errors import SceneError
from renderer.scene.compile import Scene
from renderer.scene.loader import load_description
from renderer.scene.ply import read_ply

from common import hits_against_mitsuba

CODES = {"float": "f", "uchar": "B", "int": "i", "double": "d", "short": "h", "uint": "I",
         "char": "b"}


def write_ply(path, fmt, vprops, verts, faces, face_extra=(), elements_before=()):
    """A PLY file: vertex properties [(type, name)], vertex rows, faces (index lists),
    optional per-face scalar properties after the list [(type, name, values)], and extra
    elements before the faces [(name, [(type, prop)], rows)]."""
    head = ["ply", f"format {fmt} 1.0", "comment written by a test", f"element vertex {len(verts)}"]
    head += [f"property {t} {n}" for t, n in vprops]
    for name, props, rows in elements_before:
        head += [f"element {name} {len(rows)}"] + [f"property {t} {n}" for t, n in props]
    head += [f"element face {len(faces)}", "property list uchar int vertex_indices"]
    head += [f"property {t} {n}" for t, n, _ in face_extra]
    head.append("end_header")
    text = "\n".join(head) + "\n"
    if fmt == "ascii":
        rows = [" ".join(repr(float(x)) if t in ("float", "double") else str(int(x))
                         for (t, _), x in zip(vprops, v)) for v in verts]
        for _, props, erows in elements_before:
            rows += [" ".join(str(x) for x in r) for r in erows]
        for k, f in enumerate(faces):
            rows.append(" ".join(str(x) for x in [len(f), *f, *(vals[k] for _, _, vals in face_extra)]))
        path.write_text(text + "\n".join(rows) + "\n")
        return path
    e = "<" if fmt == "binary_little_endian" else ">"
    body = b"".join(struct.pack(e + "".join(CODES[t] for t, _ in vprops), *v) for v in verts)
    for _, props, erows in elements_before:
        body += b"".join(struct.pack(e + "".join(CODES[t] for t, _ in props), *r) for r in erows)
    for k, f in enumerate(faces):
        body += struct.pack(f"{e}B{len(f)}i", len(f), *f)
        body += b"".join(struct.pack(e + CODES[t], vals[k]) for t, _, vals in face_extra)
    path.write_bytes(text.encode() + body)
    return path


VPROPS = [("float", "x"), ("float", "y"), ("float", "z"), ("float", "nx"), ("float", "ny"),
          ("float", "nz"), ("uchar", "red"), ("float", "s"), ("float", "t")]
VERTS = [(0, 0, 0, 0, 0, 1, 255, 0, 0), (1, 0, 0, 0, 0, 2, 10, 1, 0),
         (1, 1, 0, 0, 0, 1, 0, 1, 1), (0, 1, 0, 0, 0, 1, 7, 0, 1),
         (-1, 0.5, 0, 0, 0, 1, 1, 0.5, 0.5)]


@pytest.mark.parametrize("faces", [[(0, 1, 2), (0, 2, 3)], [(0, 1, 2, 3), (0, 3, 4)]])
def test_the_three_encodings_read_the_same(tmp_path, faces):
    meshes = []
    for fmt in ("ascii", "binary_little_endian", "binary_big_endian"):
        path = write_ply(tmp_path / f"{fmt}.ply", fmt, VPROPS, VERTS, faces,
                         face_extra=[("uchar", "flags", [3] * len(faces))],
                         elements_before=[("edge", [("int", "a"), ("int", "b")], [(0, 1)])])
        meshes.append(read_ply(path))
    for m in meshes:
        np.testing.assert_allclose(m.vertices, [v[:3] for v in VERTS])
        np.testing.assert_allclose(m.normals[1], [0, 0, 1])           # normalized
        np.testing.assert_allclose(m.uv, [v[7:9] for v in VERTS])     # s, t as written
        np.testing.assert_array_equal(m.faces, [[0, 1, 2], [0, 2, 3], [0, 3, 4]][:len(m.faces)])
        assert m.faces.dtype == np.int64 and len(m.faces) == 2 + (len(faces[0]) == 4)


@pytest.mark.parametrize("names", [("u", "v"), ("texture_u", "texture_v"), ("texture_s", "texture_t")])
def test_texture_coordinate_names(tmp_path, names):
    props = [("float", "x"), ("float", "y"), ("float", "z"), ("float", names[0]), ("float", names[1])]
    verts = [(0, 0, 0, 0.1, 0.2), (1, 0, 0, 0.3, 0.4), (0, 1, 0, 0.5, 0.6)]
    m = read_ply(write_ply(tmp_path / "m.ply", "binary_little_endian", props, verts, [(0, 1, 2)]))
    np.testing.assert_allclose(m.uv, [[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]], rtol=1e-6)
    assert m.normals is None


def test_polygons_of_mixed_sizes_are_fans_in_file_order(tmp_path):
    props = [("double", "x"), ("double", "y"), ("double", "z")]
    verts = [(np.cos(a), np.sin(a), 0) for a in np.linspace(0, 5, 7)]
    faces = [(0, 1, 2, 3, 4), (0, 4, 5), (0, 5, 6, 1)]
    for fmt in ("ascii", "binary_big_endian"):
        m = read_ply(write_ply(tmp_path / "p.ply", fmt, props, verts, faces))
        np.testing.assert_array_equal(m.faces, [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5],
                                                [0, 5, 6], [0, 6, 1]])


XYZ = [("float", "x"), ("float", "y"), ("float", "z")]
TRI = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian"])
@pytest.mark.parametrize("verts, faces, message", [
    (TRI, [(0, 1, 3)], "refers to vertex 3"),
    (TRI, [(0, -1, 2)], "refers to vertex -1"),
    (TRI, [(0, 1)], "needs at least 3"),
    ([(0, 0, 0), (1, np.inf, 0), (0, 1, 0)], [(0, 1, 2)], "non-finite position"),
    (TRI, [], "no vertices or no faces"),
])
def test_bad_meshes(tmp_path, fmt, verts, faces, message):
    with pytest.raises(SceneError, match=message) as e:
        read_ply(write_ply(tmp_path / "bad.ply", fmt, XYZ, verts, faces))
    assert "bad.ply" in str(e.value)


@pytest.mark.parametrize("text, message", [
    ("ply\nformat ascii 2.0 x\nend_header\n", "unknown format line"),
    ("ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", "malformed element line"),
    ("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "before any element"),
    ("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "malformed property"),
    ("ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n",
     "integer type"),
    ("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nfoo bar\nend_header\n",
     "unknown header line"),
    ("ply\nelement vertex 1\nproperty float x\nend_header\n", "no 'format' line"),
    ("PLY\n", "not a PLY file"),
    ("ply\nformat ascii 1.0\n" + "comment x\n" * 10000, "no 'end_header'"),
    ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float y\nproperty float z\nelement face 1\n"
     "property list uchar int vertex_indices\nend_header\n0 0\n1 0\n0 1\n3 0 1 2\n", "no 'x'"),
    ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
     "truncated"),
    ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0,5 0\n0 1 0\n3 0 1 2\n",
     "malformed number"),
    ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
     "property float nx\nproperty float ny\nproperty float nz\nelement face 1\n"
     "property list uchar int vertex_indices\nend_header\n0 0 0 0 0 1\n1 0 0 0 0 0\n0 1 0 0 0 1\n3 0 1 2\n",
     "zero-length normal"),
    ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
     "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
     "3 0 1.5 2\n", "not an integer"),
    ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
     "-3 0 1 2\n", "list of -3 entries"),
    ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
     "3 0 1 1e40\n", "not an integer"),
])
def test_bad_files(tmp_path, text, message):
    path = tmp_path / "bad.ply"
    path.write_text(text)
    with pytest.raises(SceneError, match=message):
        read_ply(path)


def test_missing_and_directory(tmp_path):
    with pytest.raises(SceneError, match="not found"):
        read_ply(tmp_path / "none.ply")
    with pytest.raises(SceneError, match="directory"):
        read_ply(tmp_path)


def bumpy(path, fmt):
    """A 6x6 height field without normals (the compiler smooths it, as Mitsuba does)."""
    g = np.linspace(-1, 1, 6)
    verts = [(x, y, 0.3 * np.sin(3 * x) * np.cos(2 * y)) for y in g for x in g]
    faces = [(6 * j + i, 6 * j + i + 1, 6 * (j + 1) + i + 1) for j in range(5) for i in range(5)]
    faces += [(6 * j + i, 6 * (j + 1) + i + 1, 6 * (j + 1) + i) for j in range(5) for i in range(5)]
    return write_ply(path, fmt, XYZ, verts, faces)


@pytest.mark.parametrize("options", [
    "", '<boolean name="flip_normals" value="true"/>', '<boolean name="face_normals" value="true"/>',
    '<transform name="to_world"><scale x="2" y="-1" z="0.5"/><rotate x="1" angle="30"/></transform>'])
def test_ply_shapes_shade_as_mitsuba(tmp_path, options):
    """Shading normals of a PLY shape (smooth ones computed for a mesh without normals, the
    file's, or flat) at the hits of random rays, against Mitsuba 3's shading frame."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    bumpy(tmp_path / "bumpy.ply", "binary_big_endian")
    path = tmp_path / "scene.xml"
    path.write_text(f"""<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm">
        <integer name="width" value="4"/><integer name="height" value="4"/><rfilter type="box"/>
        </film></sensor><shape type="ply"><string name="filename" value="bumpy.ply"/>{options}
        </shape></scene>""")
    ours, theirs = Scene(load_description(path)), mi.load_file(str(path))
    rng = np.random.default_rng(2)
    n = 120
    o = np.vstack((rng.uniform(-0.95, 0.95, (2, n)), np.full(n, 5.0)))
    d = np.vstack((rng.normal(0, 0.05, (2, n)), -np.ones(n)))
    d /= np.linalg.norm(d, axis=0)
    if "to_world" in options:          # aim at the transformed mesh
        lo, hi = ours.bbox
        o = (lo + hi)[:, None] / 2 + np.vstack((rng.uniform(-1, 1, (2, n)), np.zeros(n))) \
            * (hi - lo)[:, None] / 2 - 5 * d
    surf, pairs = hits_against_mitsuba(ours, theirs, o, d)
    for j, si in pairs:
        ns = np.array(si.sh_frame.n)
        # Mitsuba keeps the winding under a mirroring transform and flips the normal; PathLab
        # reverses the winding instead: the same surface, the normals of either sign agree
        sign = np.sign(np.dot(ns, surf.ns[:, j])) if "scale" in options else 1.0
        np.testing.assert_allclose(sign * surf.ns[:, j], ns, atol=2e-5)
    assert len(pairs) > 40


def test_binary_list_lengths_out_of_range(tmp_path):
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
            "property float y\nproperty float z\nelement face 1\n"
            "property list {t} int vertex_indices\nend_header\n")
    body = b"".join(struct.pack("<3f", *v) for v in TRI)
    for t, count in (("char", -2), ("int", 1 << 30), ("uchar", 0)):
        path = tmp_path / "l.ply"
        path.write_bytes(head.format(t=t).encode() + body
                         + struct.pack("<" + CODES[t], count) + struct.pack("<3i", 0, 1, 2))
        with pytest.raises(SceneError, match="entries|at least 3|truncated"):
            read_ply(path)
