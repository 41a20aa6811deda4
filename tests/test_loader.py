"""Tests of the scene loader (renderer/loader.py), transforms and the OBJ reader.

The hostile corpus in tests/corpus/ holds one small broken scene per file; each must fail
with a SceneError that names the file, the line and what is wrong (see CORPUS below).
"""
from __future__ import annotations

import json
import math
import random
import re
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from renderer.scene import transform as tf
from renderer.scene.description import Source
from renderer.errors import SceneError
from renderer.scene.loader import load_description
from renderer.scene.obj import read_obj

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
SCENES = ROOT / "scenes"
CORPUS = HERE / "corpus"

SENSOR = """
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="24"/>
            <rfilter type="box"/>
        </film>
    </sensor>
"""


def write_scene(tmp_path: Path, body: str, sensor: str = SENSOR, name: str = "scene.xml"):
    path = tmp_path / name
    path.write_text(f'<scene version="3.0.0">{sensor}{body}</scene>\n', encoding="utf-8")
    return path


def load_body(tmp_path: Path, body: str, sensor: str = SENSOR, **kw):
    return load_description(write_scene(tmp_path, body, sensor), **kw)


def apply(m, p):
    return tf.transform_points(m, np.asarray(p, dtype=float))


def direction(m, v):
    return tf.transform_vectors(m, np.asarray(v, dtype=float))


# ================================================================= reference scenes ==

def test_cbox_numbers():
    d = load_description(SCENES / "cbox.xml")
    s = d.sensor
    assert s.fov == pytest.approx(39.3077) and s.fov_axis == "smaller"
    assert (s.width, s.height, s.spp) == (256, 256, 64)
    assert (s.near_clip, s.far_clip) == (0.001, 100.0)
    assert d.integrator.max_depth == 8 and d.integrator.rr_depth == 5
    assert not d.integrator.hide_emitters
    assert len(d.shapes) == 8 and d.emitters == [] and d.warnings == []
    # lookat origin (0,0,3.9) -> target 0, up +y: columns [left, up, dir, origin]
    np.testing.assert_allclose(s.to_world, [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 3.9],
                                            [0, 0, 0, 1]], atol=1e-12)
    light = d.shapes[0]
    assert light.id == "light" and light.type == "rectangle"
    n = direction(light.to_world, [0, 0, 1])
    np.testing.assert_allclose(n / np.linalg.norm(n), [0, -1, 0], atol=1e-12)
    np.testing.assert_allclose(apply(light.to_world, [0, 0, 0]), [0, 0.99, 0.01], atol=1e-12)
    np.testing.assert_allclose(light.emitter.radiance, [18.387, 13.9873, 6.75357])
    assert light.emitter.type == "area"
    white = light.bsdf
    assert white.type == "diffuse" and white.id == "white"
    np.testing.assert_allclose(white.params["reflectance"], [0.885809, 0.698859, 0.666422])
    by_id = {sh.id: sh for sh in d.shapes}
    assert by_id["floor"].bsdf is white                  # <ref> shares the record
    np.testing.assert_allclose(by_id["red-wall"].bsdf.params["reflectance"],
                               [0.570068, 0.0430135, 0.0443706])
    assert [sh.type for sh in d.shapes].count("cube") == 2
    assert all(sh.emitter is None for sh in d.shapes[1:])


def test_cbox_box_transform_matches_hand_computed():
    d = load_description(SCENES / "cbox.xml")
    box = {sh.id: sh for sh in d.shapes}["small-box"]
    a = math.radians(-17)
    rot_y = np.array([[math.cos(a), 0, math.sin(a), 0], [0, 1, 0, 0],
                      [-math.sin(a), 0, math.cos(a), 0], [0, 0, 0, 1]])
    expected = tf.translate([0.335, -0.7, 0.38]) @ rot_y @ np.diag([0.3, 0.3, 0.3, 1])
    np.testing.assert_allclose(box.to_world, expected, atol=1e-12)


def test_veach_numbers():
    d = load_description(SCENES / "veach_mis.xml")
    s = d.sensor
    assert (s.fov, s.fov_axis, s.width, s.height, s.spp) == (42.0, "x", 384, 256, 64)
    plates = [sh for sh in d.shapes if sh.id and sh.id.startswith("plate")]
    assert [p.bsdf.params["alpha"] for p in plates] == [0.3, 0.12, 0.04, 0.01]
    for p in plates:
        assert p.bsdf.type == "roughconductor"
        assert p.bsdf.params["fresnel_none"] is True
        np.testing.assert_allclose(p.bsdf.params["specular_reflectance"], 0.75)
        np.testing.assert_allclose(p.bsdf.params["eta"], 0)
        np.testing.assert_allclose(p.bsdf.params["k"], 1)
    emitting = [sh for sh in d.shapes if sh.emitter is not None]
    assert len(emitting) == 5 and d.emitters == []
    assert sorted(sh.type for sh in emitting) == ["rectangle"] + ["sphere"] * 4
    spheres = [sh for sh in d.shapes if sh.type == "sphere"]
    assert [sp.radius for sp in spheres] == pytest.approx([0.03, 0.1, 0.3, 0.9])
    np.testing.assert_allclose([sp.center for sp in spheres],
                               [[-3.75, 3.3, -2.5], [-1.25, 3.3, -2.5], [1.25, 3.3, -2.5],
                                [3.75, 3.3, -2.5]])
    np.testing.assert_allclose(spheres[0].emitter.radiance, [500, 390, 275])
    # the folded sphere matrix maps the unit sphere onto the world sphere
    np.testing.assert_allclose(apply(spheres[3].to_world, [0, 0, 1]), [3.75, 3.3, -1.6])


def test_veach_plate_lookat_composition():
    d = load_description(SCENES / "veach_mis.xml")
    plate = d.shapes[0]
    lk = tf.lookat([0, -1.05, 3.9], [0, -0.0537646, 3.98669], [1, 0, 0])
    np.testing.assert_allclose(plate.to_world, lk @ tf.scale([0.55, 4.6, 1]), atol=1e-12)
    normal = direction(plate.to_world, [0, 0, 1])
    target_dir = np.subtract([0, -0.0537646, 3.98669], [0, -1.05, 3.9])
    np.testing.assert_allclose(normal / np.linalg.norm(normal),
                               target_dir / np.linalg.norm(target_dir), atol=1e-12)


@pytest.mark.parametrize("path", sorted(SCENES.glob("*.xml")), ids=lambda p: p.name)
def test_every_project_scene_loads(path):
    d = load_description(path)
    assert d.sensor.width > 0 and d.shapes


def test_shipped_references_match_their_scenes():
    """Every converged reference in scenes/references names a scene shipped beside it, has
    that scene's film size, and holds the image mean its JSON file records."""
    refs = sorted((SCENES / "references").glob("*.json"))
    assert {p.stem for p in refs} >= {"cbox", "veach_mis", "many_lights"}
    for meta_path in refs:
        meta = json.loads(meta_path.read_text())
        d = load_description(SCENES / meta["scene"])
        assert meta["scene"] == meta_path.stem + ".xml" and d.shapes
        image = np.load(meta_path.with_suffix(".npy"))
        stderr = np.load(SCENES / "references" / f"{meta_path.stem}.stderr.npy")
        assert image.shape == stderr.shape == (d.sensor.height, d.sensor.width, 3)
        # (recorded from a float32 sum: equal to about 1e-5)
        np.testing.assert_allclose(image.reshape(-1, 3).mean(0, dtype=np.float64), meta["mean_rgb"],
                                   rtol=1e-4)


# ======================================================================= transforms ==

def test_rotate_is_right_handed():
    np.testing.assert_allclose(apply(tf.rotate([0, 0, 1], 90), [1, 0, 0]), [0, 1, 0],
                               atol=1e-15)
    np.testing.assert_allclose(apply(tf.rotate([1, 0, 0], 90), [0, 1, 0]), [0, 0, 1],
                               atol=1e-15)
    np.testing.assert_allclose(apply(tf.rotate([0, 1, 0], 90), [0, 0, 1]), [1, 0, 0],
                               atol=1e-15)
    # 120 degrees about (1,1,1) cycles the axes x -> y -> z; the axis need not be unit
    r = tf.rotate([2, 2, 2], 120)
    np.testing.assert_allclose(r[:3, :3], [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-12)
    with pytest.raises(ValueError):
        tf.rotate([0, 0, 0], 10)


def test_lookat_against_hand_computed():
    m = tf.lookat([1, 2, 3], [1, 2, 2], [0, 1, 0])
    np.testing.assert_allclose(m, [[-1, 0, 0, 1], [0, 1, 0, 2], [0, 0, -1, 3], [0, 0, 0, 1]],
                               atol=1e-15)
    # a non-orthogonal up is made orthogonal; left = cross(up, dir)
    m = tf.lookat([0, 0, 0], [0, 0, 5], [0, 1, 1])
    np.testing.assert_allclose(m[:3, :3], [[1, 0, 0], [0, 1, 0], [0, 0, 1]], atol=1e-15)
    m = tf.lookat([0, 0, 0], [3, 0, 0], [0, 0, 1])
    np.testing.assert_allclose(m[:3, 0], [0, 1, 0], atol=1e-15)     # left
    np.testing.assert_allclose(m[:3, 1], [0, 0, 1], atol=1e-15)     # up
    np.testing.assert_allclose(m[:3, 2], [1, 0, 0], atol=1e-15)     # dir
    assert tf.is_rigid(m) and np.linalg.det(m[:3, :3]) == pytest.approx(1)
    for bad in (([1, 1, 1], [1, 1, 1], [0, 1, 0]), ([0, 0, 0], [0, 2, 0], [0, 1, 0])):
        with pytest.raises(ValueError):
            tf.lookat(*bad)


def test_composition_order_and_helpers():
    first, second = tf.scale([2, 1, 1]), tf.translate([1, 0, 0])
    np.testing.assert_allclose(apply(tf.compose([first, second]), [1, 0, 0]), [3, 0, 0])
    np.testing.assert_allclose(apply(tf.compose([second, first]), [1, 0, 0]), [4, 0, 0])
    m = tf.matrix(range(1, 17))
    assert m[0, 3] == 4 and m[3, 0] == 13                   # row-major
    m3 = tf.matrix([0, -1, 0, 1, 0, 0, 0, 0, 1])
    np.testing.assert_allclose(m3, tf.rotate([0, 0, 1], 90), atol=1e-15)
    assert tf.uniform_scale(tf.rotate([1, 2, 3], 33) @ tf.scale(2.5)) == pytest.approx(2.5)
    assert tf.uniform_scale(tf.scale([1, 2, 1])) is None
    assert tf.is_rigid(tf.translate([5, 6, 7]) @ tf.rotate([1, 0, 0], 30))
    assert not tf.is_rigid(tf.scale(1.01))
    # normals use the inverse transpose: a plane x + y = 0 squashed along y
    n = tf.transform_normals(tf.scale([1, 2, 1]), np.array([[1.0, 1.0, 0.0]]))
    np.testing.assert_allclose(n, [[2 / math.sqrt(5), 1 / math.sqrt(5), 0]])
    assert tf.is_singular(tf.scale([1, 0, 1])) and not tf.is_singular(tf.scale(1e-9))


def test_transform_elements_in_xml(tmp_path):
    body = """
    <shape type="rectangle" id="a">
        <transform name="to_world">
            <scale x="2"/>
            <translate x="1"/>
        </transform>
    </shape>
    <shape type="rectangle" id="b">
        <transform name="to_world">
            <translate value="1 2 3"/>
            <rotate axis="0, 0, 1" angle="90"/>
        </transform>
    </shape>
    <shape type="rectangle" id="c">
        <transform name="to_world">
            <matrix value="1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1"/>
            <scale value="3"/>
        </transform>
    </shape>
    <shape type="rectangle" id="d">
        <transform name="to_world">
            <rotate value="0 1 0" angle="90"/>
            <scale y="2"/>
        </transform>
    </shape>
    """
    a, b, c, dd = load_body(tmp_path, body).shapes
    np.testing.assert_allclose(apply(a.to_world, [1, 0, 0]), [3, 0, 0])
    np.testing.assert_allclose(apply(b.to_world, [0, 0, 0]), [-2, 1, 3], atol=1e-12)
    np.testing.assert_allclose(apply(c.to_world, [1, 0, 0]), [18, 18, 21])
    np.testing.assert_allclose(apply(dd.to_world, [0, 1, 1]), [1, 2, 0], atol=1e-12)


def test_rotate_axis_must_be_unit_in_xml(tmp_path):
    """Mitsuba 3 builds its rotation from the axis as given: for (0, 0, 2) and 90° its matrix
    is [[0, -2, 0], [2, 0, 0], [0, 0, 4]], no rotation. The loader refuses such an axis
    instead of rendering something else than Mitsuba; a unit axis rounded as exporters write
    it is taken."""
    shape = """<shape type="rectangle"><transform name="to_world">
               <rotate {} angle="90"/></transform></shape>"""
    with pytest.raises(SceneError, match="length 2, not 1.*does not normalize"):
        load_body(tmp_path, shape.format('z="2"'))
    (s,) = load_body(tmp_path, shape.format('x="0.7071" y="0.7071"')).shapes
    np.testing.assert_allclose(apply(s.to_world, [1, 1, 0]), [1, 1, 0], atol=1e-3)   # the axis stays


def test_lookat_without_up_follows_mitsuba(tmp_path):
    sensor = SENSOR.replace('<float name="fov" value="40"/>', """<float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 0" target="1, 2, 3"/></transform>""")
    m = load_body(tmp_path, "", sensor).sensor.to_world
    assert tf.is_rigid(m, 1e-9)
    np.testing.assert_allclose(m[:3, 2], np.array([1, 2, 3]) / math.sqrt(14))


# ========================================================================= defaults ==

def test_defaults_and_overrides(tmp_path):
    sensor = SENSOR.replace("</film>", """</film>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>""")
    body = """
    <default name="spp" value="16"/>
    <default name="res" value="0.5"/>
    <default name="resx" value="0.25"/>
    <default name="both" value="$res, $resx, 1"/>
    <bsdf type="diffuse" id="d"><rgb name="reflectance" value="$both"/></bsdf>
    """
    path = tmp_path / "defaults.xml"
    # defaults must come before their first use, as in Mitsuba: put them first
    path.write_text(f'<scene version="3.0.0">{body}{sensor}'
                    f'<shape type="sphere"><ref id="d"/></shape></scene>')
    d = load_description(path)
    assert d.sensor.spp == 16
    np.testing.assert_allclose(d.shapes[0].bsdf.params["reflectance"], [0.5, 0.25, 1])
    assert load_description(path, {"spp": "128"}).sensor.spp == 128
    d = load_description(path, {"res": "0.125"})
    np.testing.assert_allclose(d.shapes[0].bsdf.params["reflectance"], [0.125, 0.25, 1])
    with pytest.raises(SceneError, match=r"value 'abc' is not a number"):
        load_description(path, {"spp": "abc"})


def test_default_errors(tmp_path):
    with pytest.raises(SceneError, match=r"undefined parameter '\$n'") as e:
        load_body(tmp_path, '<shape type="sphere"><float name="radius" value="$n"/></shape>')
    assert e.value.line == SENSOR.count("\n") + 1 and e.value.element == "float"
    with pytest.raises(SceneError, match="given twice"):
        load_body(tmp_path, '<default name="a" value="1"/><default name="a" value="2"/>')
    with pytest.raises(SceneError, match="non-empty name"):
        load_body(tmp_path, '<default name="" value="1"/>')


# ============================================================================== OBJ ==

def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def test_obj_quads_negative_indices_and_normals(tmp_path):
    obj = write(tmp_path / "quad.obj", """# a unit quad with a normal
o quad
mtllib nothing.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vn 0 0 2
usemtl none
s off
g group
f 1//1 2//1 3//1 4//1
f -4//-1 -2//1 -1//1
""")
    m = read_obj(obj)
    np.testing.assert_allclose(m.vertices, [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [0, 2, 3], [0, 2, 3]])
    np.testing.assert_allclose(m.normals, [[0, 0, 1]] * 4)         # normalized
    assert m.faces.dtype == np.int64 and m.vertices.dtype == np.float64


def test_obj_dedup_by_position_and_normal(tmp_path):
    # the same position with two different normals makes two mesh vertices (like Mitsuba)
    obj = write(tmp_path / "crease.obj", """v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
vn 0 0 1
vn 0 1 0
f 1//1 2//1 3//1
f 1//2 2//2 4//2
""")
    m = read_obj(obj)
    assert len(m.vertices) == 6 and m.normals.shape == (6, 3)
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [3, 4, 5]])


def test_obj_formats_pentagon_and_missing_normals(tmp_path):
    obj = write(tmp_path / "mixed.obj", "v 0 0 0\r\nv 1 0 0\r\n  v 1 1 0 1.0\r\n"
                "v 0 1 0\r\nv -1 0.5 0\r\nvt 0 0\r\nvn 0 0 1\r\n"
                "f 1/1 2/1/1 3 4//1 5\r\nf 1 2 3\r\n")
    m = read_obj(obj)
    assert m.normals is None                      # not every corner names a normal
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 1, 2]])
    assert len(m.vertices) == 5


def test_obj_errors_name_the_obj_line(tmp_path):
    src = Source(str(tmp_path / "scene.xml"), 7, "shape")
    obj = write(tmp_path / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 5\n")
    with pytest.raises(SceneError) as e:
        read_obj(obj, src)
    assert e.value.file == str(obj) and e.value.line == 5
    assert "out of range" in str(e.value) and "scene.xml:7" in str(e.value)
    with pytest.raises(SceneError, match="not found") as e:
        read_obj(tmp_path / "nope.obj", src)
    assert e.value.line == 7
    with pytest.raises(SceneError, match="directory"):
        read_obj(tmp_path, src)
    for text, word in [("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 #x\n", "malformed"),
                       ("v 0 0 0\nv 1 0\nf 1 1 1\n", "needs 3 numbers"),
                       ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "at least 3 corners"),
                       ("v 0 0 0\nv 1 0 0\nv 0 1 inf\nf 1 2 3\n", "non-finite"),
                       ("v 0 0 1e999\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"),
                       ("v 0 0 1_0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "malformed"),
                       ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n",
                        "zero-length"),
                       ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x 2/1 3/1\n", "texture index"),
                       ("v 0 0 0\nv 1 0 0\nv 0 1 0\nbevel on\nfoo\nf 1 2 3\n", "unknown OBJ"),
                       ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\nv 1 1 1\n", "out of range")]:
        with pytest.raises(SceneError, match=word):
            read_obj(write(tmp_path / "e.obj", text), src)


def test_obj_shape_in_scene(tmp_path):
    (tmp_path / "meshes").mkdir()
    write(tmp_path / "meshes" / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\n"
                                           "f 1//1 2//1 3//1\n")
    write(tmp_path / "meshes" / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")
    body = """
    <shape type="obj"><string name="filename" value="meshes/tri.obj"/></shape>
    <shape type="obj"><string name="filename" value="meshes/tri.obj"/>
        <boolean name="face_normals" value="true"/></shape>
    <shape type="obj"><string name="filename" value="meshes/flat.obj"/>
        <boolean name="flip_normals" value="true"/></shape>
    """
    a, b, c = load_body(tmp_path, body).shapes
    assert a.mesh.normals is not None and not a.smooth_normals and not a.face_normals
    assert b.mesh.normals is None and b.face_normals and not b.smooth_normals
    # no vn data: the compiler computes smooth normals; a zero-area triangle is fine
    assert c.mesh.normals is None and c.smooth_normals and c.flip_normals


def python_lines(fn, *args):
    """fn(*args) and the number of Python lines it executed (sys.settrace's line events, in
    every frame it calls): a reader that loops over a file's lines or faces in Python executes
    at least one line per face; a vectorised one executes the same few hundred for any size."""
    count = 0

    def trace(frame, event, arg):
        nonlocal count
        count += event == "line"
        return trace

    sys.settrace(trace)
    try:
        result = fn(*args)
    finally:
        sys.settrace(None)
    return result, count


def grid_obj(path: Path, n: int) -> Path:
    """An n x n grid of vertices, 2 (n - 1)^2 triangles sharing one normal."""
    lines = [f"v {i % n} {i // n} {((i * 7) % 13) * 0.1}" for i in range(n * n)]
    lines.append("vn 0 0 1")
    idx = np.arange(n * n).reshape(n, n) + 1
    for a, b, c, d in zip(idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(),
                          idx[1:, :-1].ravel()):
        lines.append(f"f {a}//1 {b}//1 {c}//1")
        lines.append(f"f {a}//1 {c}//1 {d}//1")
    return write(path, "\n".join(lines) + "\n")


def test_obj_reading_is_vectorised(tmp_path):
    """Nothing per face in Python: 70 times the faces (722 -> 50,562 triangles), the same
    Python lines executed (about 730 here), a fiftieth of the faces at most."""
    small, small_lines = python_lines(read_obj, grid_obj(tmp_path / "small.obj", 20))
    big, big_lines = python_lines(read_obj, grid_obj(tmp_path / "big.obj", 160))
    assert small.faces.shape == (2 * 19 ** 2, 3) and big.faces.shape == (2 * 159 ** 2, 3)
    assert big.vertices.shape == (160 * 160, 3)
    assert big_lines <= small_lines + 20 and big_lines < len(big.faces) / 50, (small_lines, big_lines)


@pytest.mark.slow
def test_obj_million_triangles(tmp_path):
    n = 708                                     # 2 * 707**2 = 999,698 triangles
    idx = np.arange(n * n).reshape(n, n) + 1
    quads = np.stack([idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]], -1)
    tris = np.concatenate([quads[..., [0, 1, 2]], quads[..., [0, 2, 3]]]).reshape(-1, 3)
    xs, ys = np.meshgrid(np.arange(n), np.arange(n))
    with open(tmp_path / "big.obj", "w") as fh:
        fh.write("".join(f"v {x} {y} 0\n" for x, y in zip(xs.ravel(), ys.ravel())))
        fh.write("vn 0 0 1\n")
        fh.write("".join(f"f {a}//1 {b}//1 {c}//1\n" for a, b, c in tris))
    m, lines = python_lines(read_obj, tmp_path / "big.obj")
    assert lines < 5000, lines                  # nothing per face (about 730 lines at any size)
    assert m.faces.shape == (len(tris), 3) and m.normals.shape == (n * n, 3)


# ======================================================= plugins, defaults, warnings ==

def test_minimal_scene_defaults(tmp_path):
    d = load_description(write_scene(tmp_path, "", sensor="<sensor type=\"perspective\"/>"))
    s = d.sensor
    assert (s.width, s.height, s.spp) == (768, 576, 4)
    assert (s.near_clip, s.far_clip) == (0.01, 10000.0)
    # Mitsuba's default focal_length 50mm: the diagonal angle of a 36 x 24 mm film
    assert s.fov_axis == "diagonal"
    assert s.fov == pytest.approx(math.degrees(2 * math.atan(math.hypot(36, 24) / 100)))
    np.testing.assert_allclose(s.to_world, np.eye(4))
    assert d.integrator.max_depth == -1 and d.integrator.rr_depth == 5
    assert d.shapes == [] and d.emitters == []                      # valid, if dark
    assert len(d.warnings) == 1 and "gaussian" in d.warnings[0]


def test_missing_rfilter_is_mitsubas_gaussian(tmp_path):
    """No <rfilter>: Mitsuba's default, the gaussian of stddev 0.5 (renderer/filters.py),
    which PathLab renders as Mitsuba does: nothing to warn about."""
    sensor = SENSOR.replace('<rfilter type="box"/>', "")
    d = load_body(tmp_path, "", sensor)
    assert (d.sensor.rfilter, d.sensor.rfilter_stddev) == ("gaussian", 0.5)
    assert not any("rfilter" in w for w in d.warnings)


def test_bsdf_variants(tmp_path):
    body = """
    <bsdf type="dielectric" id="glass">
        <string name="int_ior" value="Water"/>
        <float name="ext_ior" value="1"/>
    </bsdf>
    <bsdf type="dielectric" id="default-glass"/>
    <bsdf type="conductor" id="copperish">
        <rgb name="eta" value="0.2, 0.9, 1.1"/>
        <spectrum name="specular_reflectance" value="0.5"/>
    </bsdf>
    <bsdf type="roughconductor" id="rough">
        <string name="distribution" value="GGX"/>
        <string name="material" value="none"/>
        <float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.2"/>
    </bsdf>
    <bsdf type="roughconductor" id="default-alpha">
        <string name="distribution" value="ggx"/>
    </bsdf>
    <bsdf type="twosided" id="two">
        <ref id="copperish"/>
        <bsdf type="diffuse"><float name="reflectance" value="0.25"/></bsdf>
    </bsdf>
    <shape type="cube"><ref id="glass"/></shape>
    <shape type="cube"><ref id="default-glass"/></shape>
    <shape type="cube"><ref id="copperish"/></shape>
    <shape type="cube"><ref id="rough"/></shape>
    <shape type="cube"><ref id="default-alpha"/></shape>
    <shape type="cube"><ref name="bsdf" id="two"/></shape>
    <shape type="cube"/>
    """
    glass, dglass, cond, rough, dalpha, two, plain = (s.bsdf for s in
                                                      load_body(tmp_path, body).shapes)
    assert glass.params["int_ior"] == 1.3330 and glass.params["ext_ior"] == 1.0
    assert dglass.params["int_ior"] == 1.5046 and dglass.params["ext_ior"] == 1.000277
    np.testing.assert_allclose(dglass.params["specular_transmittance"], 1)
    assert cond.params["fresnel_none"] is False
    np.testing.assert_allclose(cond.params["eta"], [0.2, 0.9, 1.1])
    np.testing.assert_allclose(cond.params["k"], 1)                   # Mitsuba's default
    np.testing.assert_allclose(cond.params["specular_reflectance"], 0.5)
    assert rough.params["alpha"] == 0.2 and rough.params["fresnel_none"] is True
    assert dalpha.params["alpha"] == 0.1
    assert two.type == "twosided" and [b.type for b in two.nested] == ["conductor", "diffuse"]
    assert two.nested[0] is cond
    np.testing.assert_allclose(two.nested[1].params["reflectance"], 0.25)
    assert plain is None                                              # Mitsuba's default


def test_emitters_and_sphere_folding(tmp_path):
    body = """
    <emitter type="point">
        <transform name="to_world"><translate x="1" y="2" z="3"/></transform>
        <rgb name="intensity" value="5"/>
    </emitter>
    <emitter type="point"><point name="position" x="-1" y="0" z="4"/></emitter>
    <emitter type="constant"><rgb name="radiance" value="0.1 0.2 0.3"/></emitter>
    <shape type="sphere">
        <point name="center" value="1, 0, 0"/>
        <float name="radius" value="2"/>
        <transform name="to_world">
            <rotate z="1" angle="90"/>
            <scale value="3"/>
            <translate x="10"/>
        </transform>
        <emitter type="area"><rgb name="radiance" value="0"/></emitter>
    </shape>
    <shape type="sphere"/>
    """
    d = load_body(tmp_path, body)
    p1, p2, const = d.emitters
    np.testing.assert_allclose(p1.position, [1, 2, 3])
    np.testing.assert_allclose(p1.intensity, 5)
    np.testing.assert_allclose(p2.position, [-1, 0, 4])
    np.testing.assert_allclose(p2.intensity, 1)
    np.testing.assert_allclose(const.radiance, [0.1, 0.2, 0.3])
    sphere, unit = d.shapes
    np.testing.assert_allclose(sphere.center, [10, 3, 0], atol=1e-12)
    assert sphere.radius == pytest.approx(6)
    np.testing.assert_allclose(sphere.emitter.radiance, 0)           # allowed, pointless
    np.testing.assert_allclose(unit.center, 0) and unit.radius == 1


def test_sensor_variants(tmp_path):
    sensor = """
    <sensor type="perspective">
        <string name="focal_length" value="35mm"/>
        <transform name="to_world">
            <scale x="-1"/>
            <lookat origin="0, 1, 5" target="0, 1, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="9"/>
            <integer name="seed" value="3"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="16384"/>
            <integer name="height" value="1"/>
            <string name="pixel_format" value="RGBA"/>
            <string name="component_format" value="float32"/>
            <rfilter type="box"/>
        </film>
    </sensor>"""
    s = load_body(tmp_path, "", sensor).sensor
    assert s.spp == 9 and (s.width, s.height) == (16384, 1)
    assert s.fov_axis == "diagonal"
    assert s.fov == pytest.approx(math.degrees(2 * math.atan(math.hypot(36, 24) / 70)))
    # a mirror is no scale: Mitsuba's has_scale() only checks orthonormality
    assert np.linalg.det(s.to_world[:3, :3]) == pytest.approx(-1)


# ================================================================ file-level errors ==

def test_missing_file_and_directory(tmp_path):
    with pytest.raises(SceneError, match="not found") as e:
        load_description(tmp_path / "absent.xml")
    assert "absent.xml" in str(e.value)
    with pytest.raises(SceneError, match="directory"):
        load_description(tmp_path)


def test_oversized_file_is_refused_quickly(tmp_path):
    big = tmp_path / "huge.xml"
    with open(big, "wb") as fh:                 # sparse: no disk space is used
        fh.truncate(65 * 1024 * 1024)
    start = time.perf_counter()
    with pytest.raises(SceneError, match="limited to 64 MiB"):
        load_description(big)
    refused = time.perf_counter() - start
    # refused before it is read: sooner than this machine reads it once
    start = time.perf_counter()
    big.read_bytes()
    assert refused < time.perf_counter() - start, refused


def test_invalid_defaults_argument(tmp_path):
    with pytest.raises(SceneError, match="invalid default name"):
        load_description(write_scene(tmp_path, ""), {"": "1"})


# ==================================================================== hostile corpus ==

# file -> (what the message must say, whether it has a line number, extra file named)
CORPUS_EXPECT: dict[str, tuple[str, bool] | tuple[str, bool, str]] = {
    "truncated.xml": ("malformed XML", True),
    "garbage.bin.xml": ("binary", True),
    "not_utf8.xml": ("not UTF-8", True),
    "empty.xml": ("empty", False),
    "html.xml": ("root element is <html>", True),
    "doctype_html.xml": ("DOCTYPE", True),
    "entity_bomb.xml": ("DOCTYPE", True),
    "external_entity.xml": ("DOCTYPE", True),
    "undefined_entity.xml": ("undefined entity", True),
    "mismatched_tag.xml": ("mismatched tag", True),
    "text_content.xml": ("unexpected text", True),
    "no_version.xml": ("missing attribute 'version'", True),
    "old_version.xml": ("version 0.6.0 is not supported", True),
    "deep_nesting.xml": ("nested more than", True),
    "no_sensor.xml": ("no <sensor>", True),
    "two_sensors.xml": ("only one <sensor>", True),
    "unknown_tag.xml": ("unknown element <light>", True),
    "texture_tag.xml": ("unsupported texture type 'noise'", True),
    "texture_missing_file.xml": ("file not found", True, "does_not_exist.png"),
    "texture_not_image.xml": ("not a PNG, JPEG, BMP or OpenEXR image", True, "not_an_image.png"),
    "texture_huge.xml": ("textures are limited to", True, "huge.png"),
    "texture_truncated.xml": ("cannot decode", True, "truncated.png"),
    "texture_wrap_mode.xml": ("wrap_mode = 'wrap' is invalid", True),
    "texture_on_alpha.xml": ("cannot texture alpha of bsdf 'roughplastic'", True),
    "blendbsdf_one.xml": ("blendbsdf needs two nested <bsdf>", True),
    "blendbsdf_three.xml": ("holds at most 2 <bsdf>", True),
    "normalmap_missing.xml": ("needs a 'normalmap' parameter", True),
    "bumpmap_checkerboard.xml": ("not a checkerboard texture", True),
    "bumpmap_two_textures.xml": ("holds at most one <texture>", True),
    "mask_without_bsdf.xml": ("mask needs a nested <bsdf>", True),
    "mask_in_twosided.xml": ("mask cannot be nested in twosided", True),
    "projector_checkerboard.xml": ("a projector's irradiance must be a bitmap or a colour", True),
    "spot_constant_texture.xml": ("a spot light's texture must vary over the beam", True),
    "mesh_attribute_name.xml": ("must start with 'vertex_' or 'face_'", True),
    "mesh_attribute_missing.xml": ("looks up the mesh attribute 'vertex_color'", True),
    "texture_in_twosided.xml": ("only when it is the only one", True),
    "unknown_plugin.xml": ("unsupported bsdf type 'principled'", True),
    "unsupported_shape.xml": ("unsupported shape type 'nurbs'", True),
    "unsupported_integrator.xml": ("<integrator type=\"volpath\"> is outside PathLab's domain", True),
    "unknown_param.xml": ("unknown parameter 'roughness'", True),
    "wrong_tag_type.xml": ("must be given as <float>", True),
    "duplicate_param.xml": ("'fov' is given twice", True),
    "unknown_attribute.xml": ("unexpected attribute 'vlaue'", True),
    "unknown_ref.xml": ("unknown id 'whte'", True),
    "duplicate_id.xml": ("duplicate id 'white'", True),
    "two_bsdfs.xml": ("at most one <bsdf>", True),
    "area_toplevel.xml": ("must be nested inside", True),
    "point_in_shape.xml": ("only carry an area emitter", True),
    "two_constant.xml": ("only one constant emitter", True),
    "spot_cutoff_range.xml": ("cutoff_angle = 200 is invalid", True),
    "spot_beam_wider.xml": ("must be <= cutoff_angle", True),
    "directional_zero.xml": ("direction of a directional emitter is zero", True),
    "directional_nan.xml": ("'nan' is not a finite number", True),
    "directional_both.xml": ("either direction or to_world", True),
    "envmap_missing.xml": ("file not found", True, "no_such_sky.exr"),
    "envmap_not_image.xml": ("not an OpenEXR, Radiance .hdr, PNG or JPEG image", True),
    "envmap_truncated.xml": ("the file ends at scanline", True, "truncated_sky.hdr"),
    "envmap_too_small.xml": ("needs at least 2x3", True),
    "envmap_scaled.xml": ("must be a rotation", True),
    "envmap_and_constant.xml": ("only one environment (constant or envmap) emitter", True),
    "envmap_negative_scale.xml": ("scale = -1 is invalid", True),
    "undefined_param.xml": ("undefined parameter '$radius'", True),
    "fov180.xml": ("fov = 180 is invalid", True),
    "fov_zero.xml": ("fov = 0 is invalid", True),
    "fov_nan.xml": ("not a finite number", True),
    "fov_not_a_number.xml": ("'wide' is not a number", True),
    "fov_axis_bad.xml": ("fov_axis = 'z' is invalid", True),
    "film200000.xml": ("width = 200000 is invalid", True),
    "film_zero_height.xml": ("height = 0 is invalid", True),
    "film_float_width.xml": ("'32.5' is not an integer", True),
    "negative_spp.xml": ("sample_count = -4 is invalid", True),
    "near_after_far.xml": ("greater than near_clip", True),
    "rfilter_gaussian.xml": ("stddev = 0 is invalid", True),
    "rfilter_unknown.xml": ("unsupported rfilter type 'blackman'", True),
    "include_cycle.xml": ("include cycle: include_cycle.xml -> include_cycle.xml", True),
    "include_missing.xml": ("included file 'parts/does_not_exist.xml' not found", True),
    "camera_scale.xml": ("rejects scale factors", True),
    "lookat_degenerate.xml": ("origin and target coincide", True),
    "lookat_up_parallel.xml": ("parallel to the view direction", True),
    "singular_matrix.xml": ("singular", True),
    "zero_scale.xml": ("scale factor of 0", True),
    "matrix_nan.xml": ("not a finite number", True),
    "matrix_count.xml": ("needs 16 or 9 numbers", True),
    "rotate_no_axis.xml": ("rotation axis is zero", True),
    "sphere_nonuniform.xml": ("scale uniformly", True),
    "radius_zero.xml": ("radius = 0 is invalid", True),
    "point_components.xml": ("needs 1 or 3 numbers, got 2", True),
    "rgb_components.xml": ("needs 1 or 3 numbers, got 2", True),
    "reflectance_over_one.xml": ("must be in [0, 1]", True),
    "negative_reflectance.xml": ("reflectance = -0.1 is invalid", True),
    "nan_radiance.xml": ("'nan' is not a finite number", True),
    "inf_intensity.xml": ("too large", True),
    "negative_radiance.xml": ("must be >= 0", True),
    "spectrum_pairs.xml": ("wavelengths of a spectrum must increase", True),
    "anisotropic.xml": ("both alpha_u and alpha_v must be given", True),
    "material_unknown.xml": ("unknown conductor material 'Gold'", True),
    "material_and_eta.xml": ("either material or eta and k", True),
    "alpha_negative.xml": ("alpha = -0.1 is invalid", True),
    "roughplastic_alpha_u.xml": ("unknown parameter 'alpha_u' for bsdf 'roughplastic'", True),
    "plastic_reflectance_over_one.xml": ("must be in [0, 1]", True),
    "distribution_unknown.xml": ("distribution = 'phong' is invalid", True),
    "twosided_roughdielectric.xml": ("cannot be nested in twosided", True),
    "thindielectric_ior_zero.xml": ("int_ior = 0 is invalid", True),
    "ior_negative.xml": ("int_ior = -1.5 is invalid", True),
    "ior_unknown.xml": ("unknown index of refraction", True),
    "twosided_dielectric.xml": ("cannot be nested in twosided", True),
    "sample_visible_false.xml": ("sample_visible = false is invalid", True),
    "bool_bad.xml": ("must be \"true\" or \"false\"", True),
    "max_depth_zero.xml": ("max_depth = 0 is invalid", True),
    "rr_depth_zero.xml": ("rr_depth = 0 is invalid", True),
    "missing_mesh.xml": ("not found", True, "does_not_exist.obj"),
    "obj_bad_index.xml": ("vertex index 4 is out of range", True, "bad_index.obj:5"),
    "obj_zero_index.xml": ("index 0 is invalid", True, "zero_index.obj:4"),
    "obj_negative_index.xml": ("index -4 is out of range", True, "negative_index.obj:4"),
    "obj_nan_vertex.xml": ("non-finite", True, "nan_vertex.obj:2"),
    "obj_no_faces.xml": ("no faces", True, "no_faces.obj"),
    "obj_malformed.xml": ("malformed number '0,5'", True, "malformed.obj:2"),
    "obj_binary.xml": ("binary", True, "binary.obj"),
    "obj_bad_normal.xml": ("normal index 2 is out of range", True, "bad_normal_index.obj:5"),
    "ply_bad_index.xml": ("face 0 refers to vertex 5", True, "bad_index.ply"),
    "ply_truncated.xml": ("truncated", True, "truncated.ply"),
    "ply_nan_vertex.xml": ("non-finite position", True, "nan_vertex.ply"),
    "ply_bad_format.xml": ("unknown format line", True, "bad_format.ply:2"),
    "ply_no_faces.xml": ("needs a 'vertex' and a 'face' element", True, "no_faces.ply"),
    "ply_huge_count.xml": ("reads at most", True, "huge_count.ply"),
    "serialized_truncated.xml": ("truncated", True, "truncated.serialized"),
    "serialized_bomb.xml": ("decompression bomb", True, "bomb.serialized"),
    "serialized_not_serialized.xml": ("not a Mitsuba serialized mesh", True,
                                      "not_serialized.serialized"),
    "serialized_version9.xml": ("version 9 is not supported", True, "version9.serialized"),
    "serialized_bad_index.xml": ("refers to vertex 99", True, "bad_index.serialized"),
    "serialized_shape_index.xml": ("shape_index 5 is out of range", True, "two.serialized"),
    "cylinder_degenerate.xml": ("p0 and p1 of a cylinder coincide", True),
}


def test_corpus_is_complete():
    files = {p.name for p in CORPUS.glob("*.xml")}
    assert len(files) >= 30
    assert files == set(CORPUS_EXPECT), "every corpus file needs an expected message"


def small_scene_seconds() -> float:
    """This machine's time to load a small valid scene (the Cornell box; the fastest of
    three): the unit of the corpus's time bound, so that it holds on a slow machine too."""
    times = []
    for _ in range(3):
        start = time.perf_counter()
        load_description(SCENES / "cbox.xml")
        times.append(time.perf_counter() - start)
    return min(times)


@pytest.mark.parametrize("name", sorted(CORPUS_EXPECT))
def test_corpus_file_fails_cleanly(name):
    expected, has_line, *also = CORPUS_EXPECT[name]
    unit = small_scene_seconds()
    start = time.perf_counter()
    with pytest.raises(SceneError) as e:
        load_description(CORPUS / name)
    # a hostile file costs about what a small scene does, never a blow-up (a few ms here;
    # the bound, a thousand small scenes, only turns a hang into a failure)
    elapsed = time.perf_counter() - start
    assert elapsed < 1000 * unit, (elapsed, unit)
    message = str(e.value)
    assert name in message
    assert expected in message
    if has_line:
        assert re.search(re.escape(name) + r":\d+", message), message
    for extra in also:
        assert extra in message


def test_corpus_line_numbers_point_at_the_element():
    cases = {"fov180.xml": (4, "float"), "lookat_degenerate.xml": (6, "lookat"),
             "unknown_ref.xml": (13, "ref"), "truncated.xml": (12, None),
             "entity_bomb.xml": (2, None), "obj_bad_index.xml": (5, None)}
    for name, (line, element) in cases.items():
        with pytest.raises(SceneError) as e:
            load_description(CORPUS / name)
        assert (e.value.line, e.value.element) == (line, element), name


# ============================================================================== fuzz ==

SNIPPETS = ['"', "<", ">", "/>", "$x", "nan", "-1", "0", "1e999", ",", "&", "&amp;", "=",
            '<ref id="white"/>', '<rgb name="reflectance" value="2"/>', "<!--", "-->",
            '<transform name="to_world"><scale value="0"/></transform>', "\u00e9",
            '<bsdf type="twosided"/>', '<emitter type="area"/>', '<shape type="sphere"/>',
            '<lookat origin="0,0,0" target="0,0,0"/>', '<rotate x="1e308" angle="1"/>',
            '<default name="x" value="1"/>', '<matrix value="1 2 3 4 5 6 7 8 9"/>',
            '<spectrum name="reflectance" value="400:0.5, 500:0.7"/>', ':', '400:',
            '<spectrum name="radiance" type="blackbody"><float name="temperature" value="-1"/>'
            '</spectrum>', '<path value="."/>', '<path value="nowhere"/>',
            '<shape type="cylinder"><point name="p1" value="0"/></shape>',
            '<shape type="serialized"><string name="filename" value="x.serialized"/></shape>',
            '<sensor type="thinlens"/>', '<rfilter type="lanczos"/>', '<alias id="white" as="w"/>',
            '<integrator type="direct"><integer name="bsdf_samples" value="0"/></integrator>',
            '<sampler type="ldsampler" id="s"/>', '<ref id="s"/>',
            '<bsdf type="blendbsdf"><bsdf type="diffuse"/><ref id="white"/></bsdf>',
            '<float name="weight" value="-3"/>', '<bsdf type="normalmap"><rgb name="normalmap" '
            'value="0.5, 0.5, 0"/><bsdf type="diffuse"/></bsdf>',
            '<bsdf type="bumpmap"><texture type="checkerboard" name="h"/><ref id="white"/></bsdf>',
            '<bsdf type="mask"><float name="opacity" value="0.3"/><ref id="white"/></bsdf>',
            '<texture type="bitmap" name="opacity"><string name="filename" value="x.png"/></texture>',
            '<texture type="checkerboard" name="alpha"><float name="color0" value="-1"/></texture>',
            '<texture type="mesh_attribute" name="reflectance"><string name="name" '
            'value="vertex_color"/></texture>', '<string name="name" value="face_"/>']


def test_mutated_scenes_never_raise_anything_but_scene_error(tmp_path):
    sources = [(SCENES / n).read_text() for n in ("cbox.xml", "veach_mis.xml")]
    rng = random.Random(1234)
    path = tmp_path / "mutant.xml"
    for _ in range(300):
        text = rng.choice(sources)
        for _ in range(rng.randint(1, 3)):
            pos = rng.randrange(len(text))
            if rng.random() < 0.4:
                text = text[:pos] + text[pos + rng.randint(1, 20):]
            else:
                text = text[:pos] + rng.choice(SNIPPETS) + text[pos:]
        path.write_text(text, encoding="utf-8")
        try:
            load_description(path)
        except SceneError:
            pass
