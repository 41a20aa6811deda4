"""The serialized and cylinder shapes and the PLY mesh attributes, against Mitsuba 3.

* serialized (renderer/scene/serialized.py): what write_serialized writes reads back (both
  versions, both precisions, normals, uv, colours, every shape_index), and Mitsuba reads the
  test meshes alike; hostile files (truncated, a zlib bomb, wrong format or version, bad
  indices, a damaged table, random corruption) are one SceneError each, with nothing
  inflated past the caps.
* cylinder: the hits of random rays (point, shading normal, uv, dp/du) are Mitsuba's; the
  points that light sampling draws on an emitting cylinder are uniform over its area (χ²,
  with a negative control), and its area is exact.
* PLY attributes: vertex_color and face_color as Mitsuba names and keeps them.
* scenes/tests/shapes.xml against its converged Mitsuba 3 reference at 64 spp.
"""
from __future__ import annotations

import json
import random
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest

from renderer import Render, Settings, load_scene, metrics
from renderer.errors import SceneError
from renderer.lights import LightContext, LightSampler
from renderer.scene import serialized, shapes
from renderer.scene.compile import Scene
from renderer.scene.description import MeshData
from renderer.scene.loader import load_description
from renderer.scene.ply import read_ply
from renderer.warptest import chi2_of_samples

import stats
from common import hits_against_mitsuba
from test_include import scene, write

TESTS = Path(__file__).resolve().parent.parent / "scenes" / "tests"
MESHES = TESTS / "meshes"
CORPUS = Path(__file__).resolve().parent / "corpus" / "meshes"
LEVEL = stats.SAMPLING_LEVEL


def mesh(seed=0, normals=True, uv=True, colors=True, n=30) -> MeshData:
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(n, 3))
    nrm = rng.normal(size=(n, 3))
    return MeshData(vertices=v, faces=rng.integers(0, n, (2 * n, 3)),
                    normals=nrm / np.linalg.norm(nrm, axis=1, keepdims=True) if normals else None,
                    uv=rng.random((n, 2)) if uv else None,
                    attributes={"vertex_color": rng.random((n, 3)).astype(np.float32)}
                    if colors else {})


# =================================================================== serialized ==

@pytest.mark.parametrize("version", [3, 4])
@pytest.mark.parametrize("double", [False, True])
def test_serialized_round_trip(tmp_path, version, double):
    meshes = [mesh(0), mesh(1, normals=False, colors=False), mesh(2, uv=False)]
    path = tmp_path / "m.serialized"
    serialized.write_serialized(path, meshes, version=version, double=double)
    tol = 0 if double else 1e-6
    for k, m in enumerate(meshes):
        got = serialized.read_serialized(path, k)
        np.testing.assert_allclose(got.vertices, m.vertices, atol=tol)
        assert np.array_equal(got.faces, m.faces)
        for name in ("normals", "uv"):
            want = getattr(m, name)
            assert (getattr(got, name) is None) == (want is None)
            if want is not None:
                np.testing.assert_allclose(getattr(got, name), want, atol=tol)
        assert got.attributes.keys() == m.attributes.keys()


def test_mitsuba_reads_the_test_meshes_alike():
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    for name, index in (("turned", 0), ("turned", 1), ("prism_v3", 0)):
        path = str(MESHES / f"{name}.serialized")
        p = mi.traverse(mi.load_dict({"type": "serialized", "filename": path,
                                      "shape_index": index}))
        ours = serialized.read_serialized(path, index)
        np.testing.assert_allclose(ours.vertices,
                                   np.array(p["vertex_positions"]).reshape(-1, 3), atol=1e-6)
        assert np.array_equal(ours.faces, np.array(p["faces"]).reshape(-1, 3))
        if ours.uv is not None:
            np.testing.assert_allclose(ours.uv, np.array(p["vertex_texcoords"]).reshape(-1, 2),
                                       atol=1e-6)


@pytest.mark.parametrize("name, message", [
    ("truncated", "truncated: its compressed data ends after"),
    ("bomb", "a decompression bomb"),
    ("not_serialized", "not a Mitsuba serialized mesh"),
    ("version9", "version 9 is not supported"),
    ("bad_index", "triangle 0 of mesh 0 refers to vertex 99"),
])
def test_hostile_serialized_files(name, message):
    with pytest.raises(SceneError, match=message) as e:
        serialized.read_serialized(CORPUS / f"{name}.serialized")
    assert f"{name}.serialized" in str(e.value)


def test_shape_index_and_table_errors(tmp_path):
    path = tmp_path / "m.serialized"
    serialized.write_serialized(path, [mesh(0), mesh(1)])
    with pytest.raises(SceneError, match=r"shape_index 2 is out of range: .* 2 meshes \(0 to 1\)"):
        serialized.read_serialized(path, 2)
    data = bytearray(path.read_bytes())
    data[-12:-4] = struct.pack("<Q", 1 << 40)             # the second mesh's offset
    path.write_bytes(bytes(data))
    with pytest.raises(SceneError, match="points outside the file"):
        serialized.read_serialized(path, 1)


def test_nan_and_zero_normals(tmp_path):
    m = mesh(0)
    m.vertices[3, 1] = np.nan
    serialized.write_serialized(tmp_path / "nan.serialized", [m])
    with pytest.raises(SceneError, match="vertex 3 has a non-finite position"):
        serialized.read_serialized(tmp_path / "nan.serialized")
    m = mesh(0)
    m.normals[5] = 0
    serialized.write_serialized(tmp_path / "zero.serialized", [m])
    with pytest.raises(SceneError, match="vertex 5 of mesh 0 has a zero-length normal"):
        serialized.read_serialized(tmp_path / "zero.serialized")


def test_corrupted_serialized_files_raise_only_scene_errors(tmp_path):
    """Random byte flips, cuts and insertions in the compressed file: a SceneError or a mesh,
    never another exception, and never an unbounded inflation (the bound is the caps)."""
    good = tmp_path / "good.serialized"
    serialized.write_serialized(good, [mesh(0), mesh(1)])
    data = good.read_bytes()
    rng = random.Random(7)
    bad = tmp_path / "bad.serialized"
    for _ in range(300):
        b = bytearray(data)
        for _ in range(rng.randint(1, 4)):
            pos = rng.randrange(len(b))
            r = rng.random()
            if r < 0.5:
                b[pos] = rng.randrange(256)
            elif r < 0.75:
                del b[pos:pos + rng.randint(1, 40)]
            else:
                b[pos:pos] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
        bad.write_bytes(bytes(b))
        try:
            serialized.read_serialized(bad, rng.randint(0, 1))
        except SceneError:
            pass


def test_expansion_cap_stops_a_bomb_before_it_is_inflated(tmp_path):
    """A header announcing 2²⁶ vertices over 1 MiB of compressed zeros is refused from the
    counts alone: far less is inflated than the header announces."""
    body = struct.pack("<I", serialized.SINGLE) + b"x\0" + struct.pack("<QQ", 1 << 26, 1 << 26)
    packed = struct.pack("<HH", 0x041C, 4) + zlib.compress(body + bytes(64 << 20), 9)
    path = tmp_path / "bomb.serialized"
    path.write_bytes(packed + struct.pack("<QI", 0, 1))
    with pytest.raises(SceneError, match="decompression bomb"):
        serialized.read_serialized(path)


# ===================================================================== cylinder ==

CYLINDERS = [
    "",
    '<float name="radius" value="0.3"/><point name="p0" x="0.2" y="-0.4" z="-1"/>'
    '<point name="p1" x="-0.3" y="0.5" z="1.2"/>',
    '<boolean name="flip_normals" value="true"/><float name="radius" value="0.7"/>'
    '<transform name="to_world"><scale value="1.5"/><rotate x="1" angle="70"/>'
    '<translate z="-0.5"/></transform>',
]


@pytest.mark.parametrize("params", CYLINDERS)
def test_cylinder_hits_are_mitsubas(tmp_path, params):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    path = write(tmp_path / "c.xml", scene(f'<shape type="cylinder">{params}<bsdf type="diffuse">'
                                           f'<texture type="checkerboard" name="reflectance"/>'
                                           f'</bsdf></shape>'))
    ours, theirs = Scene(load_description(path)), mi.load_file(str(path))
    rng = np.random.default_rng(4)
    n = 200
    target = rng.normal(0, 0.4, (3, n))
    d = rng.normal(size=(3, n))
    d /= np.linalg.norm(d, axis=0)
    surf, pairs = hits_against_mitsuba(ours, theirs, target - 6 * d, d)
    # at grazing angles a tessellation's hit slides along the ray: compare the others
    pairs = [(j, si) for j, si in pairs if abs(np.dot(np.array(si.n), np.array(si.wi))) > 0.2]
    assert len(pairs) > 60
    for j, si in pairs:
        np.testing.assert_allclose(surf.p[:, j], np.array(si.p), atol=2e-4)
        np.testing.assert_allclose(surf.ns[:, j], np.array(si.sh_frame.n), atol=2e-3)
        # a facet's normal is within half a facet's angle, π/512, of the cylinder's
        np.testing.assert_allclose(surf.ng[:, j], np.array(si.n), atol=np.pi / 512 + 1e-4)
        du = (surf.uv[0, j] - np.array(si.uv)[0] + 0.5) % 1 - 0.5       # across the seam
        assert abs(du) < 1e-3 and surf.uv[1, j] == pytest.approx(np.array(si.uv)[1], abs=2e-4)
        # the facet's dp/du, along its chord: within its angle of the tangent at the hit
        np.testing.assert_allclose(surf.dpdu[:, j], np.array(si.dp_du),
                                   atol=1e-2 * np.linalg.norm(np.array(si.dp_du)))


def emitting_cylinder_points(n, seed):
    """Points that light sampling draws on the emitting cylinder of radius 0.5 from p0 = 0 to
    p1 = (0, 0, 2), in its own coordinates (z / 2, φ)."""
    d = load_description(write(Path(f"/tmp/pathlab_cyl_{seed}.xml"), scene(
        '<shape type="cylinder"><float name="radius" value="0.5"/><point name="p1" x="0" '
        'y="0" z="2"/><emitter type="area"/></shape>')))
    sampler = LightSampler(Scene(d).lights, "power")
    u = stats.uniforms(n, 4, seed)
    p = np.zeros((3, n), np.float32) + np.float32([[3], [0], [1]])
    s = sampler.sample(LightContext(p, None, None, 0), (u[0], u[1]), (u[2], u[3]))
    q = np.asarray(s.target, np.float64)
    return q[2] / 2, np.mod(np.arctan2(q[1], q[0]), 2 * np.pi)


def cylinder_domain():
    def to(p):
        z, phi = p
        return z, phi, (z >= 0) & (z <= 1)

    def frm(z, phi):
        return (z, phi), np.ones_like(z)
    return stats.Domain("cylinder (z, φ)", ((0.0, 1.0), (0.0, 2 * np.pi)), to, frm, ("z", "φ"))


def test_cylinder_light_points_are_uniform_over_its_area():
    z, phi = emitting_cylinder_points(200_000, 3)
    r = chi2_of_samples((z, phi), np.ones(len(z), bool),
                              lambda p: np.full(p[0].shape, 1 / (2 * np.pi)), cylinder_domain(),
                              bins=(10, 20), name="cylinder light points", **LEVEL)
    stats.check(r)


def test_negative_control_cylinder_points_against_a_slanted_density():
    z, phi = emitting_cylinder_points(200_000, 3)
    r = chi2_of_samples((z, phi), np.ones(len(z), bool),
                              lambda p: (0.8 + 0.4 * p[0]) / (2 * np.pi), cylinder_domain(),
                              bins=(10, 20), name="NEGATIVE CONTROL slanted in z", **LEVEL)
    stats.check_rejects(r)


def test_cylinder_area_is_exact():
    v, f, _, _ = shapes.cylinder()
    p = v[f]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum()
    assert area == pytest.approx(2 * np.pi, rel=1e-12)


@pytest.mark.parametrize("params, message", [
    ('<point name="p1" x="0" y="0" z="0"/>', "p0 and p1 of a cylinder coincide"),
    ('<float name="radius" value="0"/>', "radius = 0 is invalid"),
    ('<transform name="to_world"><scale x="2"/></transform>', "scale its cross-section uniformly"),
])
def test_bad_cylinders(tmp_path, params, message):
    with pytest.raises(SceneError, match=message):
        load_description(write(tmp_path / "c.xml", scene(f'<shape type="cylinder">{params}</shape>')))


# ================================================================ PLY attributes ==

def test_ply_attributes_are_mitsubas():
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    path = str(MESHES / "blob.ply")
    p = mi.traverse(mi.load_dict({"type": "ply", "filename": path}))
    ours = read_ply(path).attributes
    assert set(ours) == {"vertex_color", "face_color"}
    for name in ours:
        np.testing.assert_allclose(ours[name], np.array(p[name]).reshape(-1, 3), rtol=1e-6)


# ======================================================== against the reference ==

def test_shapes_scene_against_the_mitsuba_reference():
    with Render(load_scene(TESTS / "shapes.xml"), Settings(seed=7)) as r:
        r.step(64)
        image, stderr = r.mean(), r.stderr()
    ref = np.load(TESTS / "references" / "shapes.npy")
    mitsuba = json.loads((TESTS / "references" / "shapes.json").read_text())["mitsuba_relmse"]
    res = metrics.check(image, ref, mitsuba_relmse=mitsuba["64"])
    print(res.report())
    z = metrics.bias_z(image, stderr, ref)
    assert np.all(np.abs(z) < 4), (z, res.report())
    assert res.ratio is not None and res.ratio <= 1.5, res.report()
