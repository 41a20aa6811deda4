"""Textures and surface UVs: the lookups against hand-computed values, the (u, v) and dp/du
of every shape and the texture lookups against Mitsuba 3 itself, the loader's textures,
and a textured scene against its converged Mitsuba 3 reference."""
from __future__ import annotations

import re

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from renderer import Render, Settings, load_scene, metrics, textures
from renderer.errors import SceneError
from renderer.scene.compile import Scene
from renderer.scene.loader import load_description
from renderer.textures import Where

from common import REFERENCES, builtin_scene, hits_against_mitsuba

SCENE_DIR = Path(__file__).resolve().parent.parent / "scenes" / "tests"


def lookup(texels, uv, **kw):
    return textures.Bitmap(np.asarray(texels, np.float32), **kw).eval(
        np.asarray(uv, np.float32).reshape(2, -1))


# ===================================================================== hand-computed ==

def test_srgb_decoding():
    assert textures.srgb_to_linear(0.0) == 0.0 and textures.srgb_to_linear(1.0) == 1.0
    assert textures.srgb_to_linear(0.04) == pytest.approx(0.04 / 12.92)
    assert textures.srgb_to_linear(0.5) == pytest.approx(((0.5 + 0.055) / 1.055) ** 2.4)
    assert textures.SRGB_LUT[10] == pytest.approx(10 / 255 / 12.92)
    assert textures.SRGB_LUT[128] == pytest.approx(0.2158605, rel=1e-5)


def test_bilinear_between_texel_centres():
    # a 2x2 image: row 0 (top) a b, row 1 c d; v = 0 is the top row, as in Mitsuba
    a, b, c, d = 0.1, 0.3, 0.5, 0.9
    img = np.array([[[a], [b]], [[c], [d]]])
    np.testing.assert_allclose(lookup(img, [0.25, 0.25])[0], a, rtol=1e-6)   # texel centres
    np.testing.assert_allclose(lookup(img, [0.75, 0.25])[0], b, rtol=1e-6)
    np.testing.assert_allclose(lookup(img, [0.25, 0.75])[0], c, rtol=1e-6)
    np.testing.assert_allclose(lookup(img, [0.5, 0.25])[0], (a + b) / 2, rtol=1e-6)
    np.testing.assert_allclose(lookup(img, [0.5, 0.5])[0], (a + b + c + d) / 4, rtol=1e-6)
    # x = 0.4·2 − 0.5 = 0.3, y = 0.6·2 − 0.5 = 0.7
    want = 0.3 * (0.7 * a + 0.3 * b) + 0.7 * (0.7 * c + 0.3 * d)
    np.testing.assert_allclose(lookup(img, [0.4, 0.6]), [[want]] * 3, rtol=1e-6)  # gray -> 3


def test_wrap_modes_and_nearest():
    row = np.array([[[1.0], [2.0], [3.0], [4.0]]] * 2)       # 4 texels wide, 2 high
    # nearest at u = −0.1: x = −0.4, texel −1 -> repeat 3, mirror 0, clamp 0
    for mode, want in (("repeat", 4.0), ("mirror", 1.0), ("clamp", 1.0)):
        assert lookup(row, [-0.1, 0.5], filter_type="nearest", wrap_mode=mode)[0, 0] == want
    # u = 1.3: texel 5 -> repeat 1, mirror 2 (…, 3 | 3, 2, …), clamp 3
    for mode, want in (("repeat", 2.0), ("mirror", 3.0), ("clamp", 4.0)):
        assert lookup(row, [1.3, 0.5], filter_type="nearest", wrap_mode=mode)[0, 0] == want
    # bilinear at u = 0: halfway between texel −1 and texel 0
    for mode, want in (("repeat", 2.5), ("mirror", 1.0), ("clamp", 1.0)):
        assert lookup(row, [0.0, 0.5], wrap_mode=mode)[0, 0] == pytest.approx(want)
    assert lookup(row, [0.3, 0.5], filter_type="nearest")[0, 0] == 2.0      # ⌊1.2⌋ = 1
    assert np.isfinite(lookup(row, [1e30, -1e30])).all()


def test_to_uv_and_checkerboard():
    row = np.array([[[1.0], [2.0], [3.0], [4.0]]] * 2)
    m = np.eye(4)
    m[0, 0], m[0, 3] = 2.0, 0.25                               # u' = 2u + 0.25
    assert lookup(row, [0.2, 0.5], filter_type="nearest", to_uv=m)[0, 0] == 3.0   # u' = 0.65
    huge = np.diag([1e38, 1e38, 1, 1])                       # u' overflows to ±inf (or NaN)
    assert np.isfinite(lookup(row, [[1e3, -1e3], [1e3, 1e3]], to_uv=huge)).all()
    c = textures.Checkerboard([1, 0, 0], [0, 0, 1], np.diag([4.0, 4, 1, 1]))
    uv = np.array([[0.05, 0.2, 0.05, 0.2, -0.05], [0.05, 0.05, 0.2, 0.2, 0.05]], np.float32)
    np.testing.assert_array_equal(c.eval(uv)[0], [1, 0, 0, 1, 0])
    np.testing.assert_allclose(c.mean, [0.5, 0, 0.5])


def test_image_files(tmp_path):
    rgba = np.array([[[255, 0, 10, 7], [128, 64, 0, 255]]], np.uint8)
    Image.fromarray(rgba, "RGBA").save(tmp_path / "a.png")
    Image.fromarray(rgba[..., :3]).save(tmp_path / "a.jpg", quality=100)
    Image.fromarray(rgba[..., 0]).save(tmp_path / "g.png")
    srgb = textures.read_image(str(tmp_path / "a.png"), False, {})
    assert srgb.shape == (1, 2, 3)                             # alpha dropped
    np.testing.assert_allclose(srgb[0, 1], textures.SRGB_LUT[[128, 64, 0]])
    raw = textures.read_image(str(tmp_path / "a.png"), True, {})
    np.testing.assert_allclose(raw[0, 1], [128 / 255, 64 / 255, 0], rtol=1e-6)
    assert textures.read_image(str(tmp_path / "g.png"), False, {}).shape == (1, 2, 1)
    assert textures.read_image(str(tmp_path / "a.jpg"), False, {}).shape == (1, 2, 3)
    import OpenEXR
    hdr = np.array([[[2.5, 0.25, 0.0], [1.0, 7.0, 0.5]]], np.float32)
    with OpenEXR.File({"type": OpenEXR.scanlineimage}, {"RGB": hdr}) as f:
        f.write(str(tmp_path / "h.exr"))
    np.testing.assert_array_equal(textures.read_image(str(tmp_path / "h.exr"), False, {}), hdr)
    # a 1-texel-high image is widened to 2 rows (Mitsuba resamples to at least 2x2)
    assert textures.Bitmap(srgb).height == 2


# ============================================================ against Mitsuba 3 itself ==

def test_bitmap_lookups_match_mitsuba(tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    rng = np.random.default_rng(3)
    Image.fromarray((rng.random((5, 7, 3)) * 255).astype(np.uint8)).save(tmp_path / "r.png")
    m = np.eye(4)
    m[:2, :2], m[:2, 3] = [[1.7, 0.4], [-0.3, 1.2]], [0.25, -0.6]
    uv = (rng.random((2, 60)) * 3 - 1).astype(np.float32)
    for wrap in textures.WRAP_MODES:
        for filt in textures.FILTER_TYPES:
            for raw in (False, True):
                ours = textures.load_bitmap(str(tmp_path / "r.png"), raw, filt, wrap, m, {})
                theirs = mi.load_dict({"type": "bitmap", "filename": str(tmp_path / "r.png"),
                                       "wrap_mode": wrap, "filter_type": filt, "raw": raw,
                                       "to_uv": mi.ScalarTransform4f(m)})
                si = mi.SurfaceInteraction3f()
                want = []
                for k in range(uv.shape[1]):
                    si.uv = mi.Point2f(uv[:, k])
                    want.append(np.array(theirs.eval(si)))
                # Mitsuba keeps 8-bit images as float16: 1e-3 relative
                np.testing.assert_allclose(ours.eval(uv), np.array(want).T, rtol=2e-3,
                                           atol=2e-4, err_msg=f"{wrap} {filt} raw={raw}")


HEADER = """<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm">
<integer name="width" value="4"/><integer name="height" value="4"/><rfilter type="box"/></film>
</sensor><bsdf type="diffuse" id="d"><texture type="checkerboard" name="reflectance"/></bsdf>"""
TO_WORLD = """<transform name="to_world"><scale x="2" y="0.7" z="1.3"/>
<rotate x="0.6" y="0.8" angle="37"/><translate x="0.3" y="-0.2" z="0.1"/></transform>"""
SHAPES = {
    "rectangle": f'<shape type="rectangle"><ref id="d"/>{TO_WORLD}</shape>',
    "disk": f'<shape type="disk"><ref id="d"/>{TO_WORLD}</shape>',
    "cube": f'<shape type="cube"><ref id="d"/>{TO_WORLD}</shape>',
    "sphere": """<shape type="sphere"><ref id="d"/><point name="center" x="0.3" y="0.1" z="-0.2"/>
        <float name="radius" value="1.7"/><transform name="to_world"><rotate x="0.6" y="0.8"
        angle="37"/><translate x="1"/></transform></shape>""",
    "obj": f'<shape type="obj"><string name="filename" value="box.obj"/><ref id="d"/>{TO_WORLD}</shape>',
    "obj_no_flip": f"""<shape type="obj"><string name="filename" value="box.obj"/><ref id="d"/>
        <boolean name="flip_tex_coords" value="false"/>{TO_WORLD}</shape>""",
    "obj_without_uv": f'<shape type="obj"><string name="filename" value="plain.obj"/><ref id="d"/>{TO_WORLD}</shape>',
    "obj_mirrored_flipped": """<shape type="obj"><string name="filename" value="plain.obj"/><ref id="d"/>
        <boolean name="flip_normals" value="true"/><transform name="to_world"><scale x="-1"/>
        </transform></shape>""",
    "ply_binary": f'<shape type="ply"><string name="filename" value="pyramid.ply"/><ref id="d"/>{TO_WORLD}</shape>',
    "ply_ascii_st": f'<shape type="ply"><string name="filename" value="wedge.ply"/><ref id="d"/>{TO_WORLD}</shape>',
}


#: HEADER's material bump-mapped (the scene then needs dp/dv as well)
BUMPED = HEADER.replace('<bsdf type="diffuse" id="d">', '<bsdf type="bumpmap" id="d"><texture '
                        'type="bitmap" name="h"><string name="filename" value="grid.png"/>'
                        '</texture><bsdf type="diffuse">').replace('</bsdf>', '</bsdf></bsdf>')


@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_surface_uv_and_dpdu_match_mitsuba(shape, tmp_path):
    """(u, v), dp/du and dp/dv of the hits of 150 random rays equal Mitsuba 3's si.uv,
    si.dp_du and si.dp_dv (dp/dv: with a bump-mapped material, which needs it)."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    for name in ("box.obj", "pyramid.ply", "wedge.ply"):
        (tmp_path / name).write_bytes((SCENE_DIR / "meshes" / name).read_bytes())
    (tmp_path / "grid.png").write_bytes((SCENE_DIR / "textures" / "grid.png").read_bytes())
    (tmp_path / "plain.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0.3\nf 1 2 3\nf 2 4 3\n")
    path = tmp_path / "scene.xml"
    path.write_text(BUMPED + SHAPES[shape] + "</scene>")
    ours, theirs = Scene(load_description(path)), mi.load_file(str(path))
    rng = np.random.default_rng(1)
    lo, hi = ours.bbox
    d = rng.normal(size=(3, 150))
    d /= np.linalg.norm(d, axis=0)
    o = (lo + hi)[:, None] / 2 + (rng.random((3, 150)) - 0.5) * (hi - lo)[:, None] * 0.9 \
        - 2 * np.linalg.norm(hi - lo) * d
    surf, pairs = hits_against_mitsuba(ours, theirs, o, d)
    for j, si in pairs:
        duv = np.abs(np.array(si.uv) - surf.uv[:, j])
        if shape in ("disk", "sphere"):
            duv = np.minimum(duv, 1 - duv)          # the seam at φ = 0
        # the disk is a 512-gon inside PathLab: its hit points differ by ~1e-5
        assert duv.max() < (3e-4 if shape == "disk" else 1e-5), (shape, j, si.uv, surf.uv[:, j])
        for mine, want in ((surf.dpdu[:, j], np.array(si.dp_du)),
                           (surf.dpdv[:, j], np.array(si.dp_dv))):
            np.testing.assert_allclose(mine, want, rtol=1e-3, atol=1e-3 * np.linalg.norm(want) + 1e-6)
    assert len(pairs) > 40


# ======================================================================== the loader ==

def test_obj_texture_coordinates(tmp_path):
    from renderer.scene.obj import read_obj
    obj = tmp_path / "q.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0 0.5\nvt 1 1\nvt 0 1\n"
                   "vt 0.5 0.5\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\nf 1/5 3/3 4/4\n")
    m = read_obj(obj)
    # one mesh vertex per distinct (position, texture coordinate) pair, as Mitsuba
    np.testing.assert_allclose(m.uv, [[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]])
    np.testing.assert_allclose(m.vertices[4], [0, 0, 0])
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [0, 2, 3], [4, 2, 3]])
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3/1\n")
    assert read_obj(obj).uv is None and len(read_obj(obj).vertices) == 3   # not every corner
    for text, message in [("vt 0.5\n", "'vt' needs 2 numbers"),
                          ("vt 0 nan\n", "non-finite"),
                          ("vt 0 0\nf 1/2 2/1 3/1\n", "texture coordinate index 2 is out of range"),
                          # an '_' in one field, plain integers in the others
                          ("vt 0 0\nf 1/1 2 3/a_b\n", "malformed texture index 'a_b'")]:
        obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n" + text + "f 1 2 3\n")
        with pytest.raises(SceneError, match=message):
            read_obj(obj)


def scene_file(tmp_path, body):
    (tmp_path / "t.png").write_bytes((SCENE_DIR / "textures" / "grid.png").read_bytes())
    path = tmp_path / "scene.xml"
    path.write_text(HEADER.replace('<bsdf type="diffuse" id="d"><texture type="checkerboard" '
                                   'name="reflectance"/></bsdf>', "") + body + "</scene>")
    return path


def test_textures_by_reference_and_inline(tmp_path):
    d = load_description(scene_file(tmp_path, """
        <texture type="bitmap" id="wood"><string name="filename" value="t.png"/></texture>
        <shape type="rectangle"><bsdf type="diffuse"><ref id="wood" name="reflectance"/></bsdf></shape>
        <shape type="cube"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance">
            <rgb name="color0" value="1, 0, 0"/></texture></bsdf></shape>"""))
    a, b = (s.bsdf for s in d.shapes)
    assert isinstance(a.textures["reflectance"], textures.Bitmap)
    np.testing.assert_allclose(a.params["reflectance"], a.textures["reflectance"].mean)
    assert isinstance(b.textures["reflectance"], textures.Checkerboard)
    np.testing.assert_allclose(b.params["reflectance"], [0.6, 0.1, 0.1])
    assert not d.warnings


@pytest.mark.parametrize("body, message", [
    ('<bsdf type="diffuse" id="x"><texture type="checkerboard"/></bsdf>', "needs a 'name'"),
    ('<bsdf type="diffuse" id="x"><texture type="checkerboard" name="reflectance"/>'
     '<rgb name="reflectance" value="0.5"/></bsdf>', "given twice"),
    # roughness and indices of refraction stay constant (Mitsuba textures alpha, PathLab not)
    ('<bsdf type="roughplastic" id="x"><texture type="checkerboard" name="alpha"/>'
     '</bsdf>', r"cannot texture alpha of bsdf 'roughplastic' \(nor can Mitsuba 3\): a texture "
                "may give its diffuse_reflectance, specular_reflectance"),
    ('<bsdf type="diffuse" id="x"><texture type="mesh_attribute" name="reflectance"><string '
     'name="name" value="color"/></texture></bsdf>', "must start with 'vertex_' or 'face_'"),
    ('<bsdf type="diffuse" id="x"><texture type="mesh_attribute" name="reflectance"><string '
     'name="name" value="vertex_color"/></texture></bsdf>',
     "cube shape looks up the mesh attribute 'vertex_color'.*its attributes: none"),
    ('<bsdf type="plastic" id="x"><texture type="checkerboard" name="int_ior"/>'
     '</bsdf>', "cannot texture int_ior"),
    ('<bsdf type="twosided" id="x"><texture type="checkerboard" name="reflectance"/>'
     '</bsdf>', "unknown parameter 'reflectance'"),
    ('<bsdf type="twosided" id="x"><bsdf type="plastic"><texture type="checkerboard" '
     'name="diffuse_reflectance"/></bsdf><bsdf type="diffuse"/></bsdf>',
     "only when it is the only one"),
    ('<shape type="rectangle"><texture type="checkerboard" name="reflectance"/></shape>',
     "unknown parameter 'reflectance'"),
    ('<texture type="checkerboard" id="c"/><emitter type="constant"><ref id="c" '
     'name="radiance"/></emitter>', "cannot texture radiance"),
    ('<texture type="checkerboard" id="c"><texture type="checkerboard" name="color0"/>'
     '</texture>', "cannot texture color0"),
    ('<texture type="bitmap" id="c"><string name="filename" value="t.png"/><string '
     'name="filter_type" value="trilinear"/></texture>', "filter_type = 'trilinear' is invalid"),
    ('<texture type="bitmap" id="c"><string name="filename" value=" "/></texture>', "empty"),
    ('<texture type="bitmap" id="c"/>', "needs a 'filename'"),
])
def test_texture_errors_name_the_place(tmp_path, body, message):
    # a shape uses the object (one that nothing uses is not built)
    top = re.match(r'<(bsdf|texture) type="\w+" id="(\w+)"', body)
    if top:
        tag, ident = top.groups()
        body += '<shape type="cube">' + (
            f'<ref id="{ident}"/>' if tag == "bsdf" else
            f'<bsdf type="diffuse"><ref name="reflectance" id="{ident}"/></bsdf>') + '</shape>'
    with pytest.raises(SceneError, match=message) as e:
        load_description(scene_file(tmp_path, body))
    assert e.value.line is not None and "scene.xml" in str(e.value)


def test_a_textured_bsdf_in_twosided_is_textured_on_both_sides(tmp_path):
    """A plane under a white sky with plain path tracing: every path sees the sky after one
    cosine-sampled bounce, so each sample is exactly the texture at its hit. Twosided around
    the textured diffuse gives the same image from the front, and from the back (flipped
    normals); the one-sided diffuse is black from the back."""
    def render(bsdf, flip):
        path = scene_file(tmp_path, f"""
            <texture type="bitmap" id="t"><string name="filename" value="t.png"/></texture>
            <shape type="rectangle"><boolean name="flip_normals" value="{flip}"/>{bsdf}</shape>
            <emitter type="constant"/>""")
        text = path.read_text().replace('<sensor type="perspective">', '<sensor type="perspective">'
                                        '<transform name="to_world"><lookat origin="0, 0, 3" '
                                        'target="0, 0, 0" up="0, 1, 0"/></transform>')
        path.write_text(text)
        with Render(load_scene(str(path)), Settings(estimator="bsdf", seed=3, width=16,
                                                    height=16)) as r:
            r.step(2)
            return r.mean()
    diffuse = '<bsdf type="diffuse"><ref id="t" name="reflectance"/></bsdf>'
    twosided = f'<bsdf type="twosided">{diffuse}</bsdf>'
    front = render(diffuse, "false")
    assert front.min() > 0
    np.testing.assert_allclose(render(twosided, "false"), front, rtol=1e-6)
    # the flipped winding rounds the barycentrics (and so the uv) differently in float32
    np.testing.assert_allclose(render(twosided, "true"), front, rtol=1e-4)
    assert render(diffuse, "true").max() == 0


def test_untextured_scenes_skip_the_uv_work():
    scene = load_scene(str(SCENE_DIR.parent / "cbox.xml"))
    assert not scene.needs_uv and not hasattr(scene, "tri_uv")
    textured = load_scene(str(SCENE_DIR / "textured.xml"))
    assert textured.needs_uv and textured.tri_uv.shape == (6, textured.n_triangles)


# ============================================================ the scene against Mitsuba ==

def assert_matches_mitsuba(name, spp=64):
    """scenes/tests/NAME.xml rendered with MIS at spp against its Mitsuba 3 reference: the
    image mean within 0.5 %, relMSE at most 1.5x Mitsuba's own at the same spp."""
    meta = json.loads((SCENE_DIR / "references" / f"{name}.json").read_text())
    ref = np.load(SCENE_DIR / "references" / f"{name}.npy")
    with Render(load_scene(str(SCENE_DIR / f"{name}.xml")),
                Settings(estimator="mis", seed=7)) as r:
        r.step(spp)
        image = r.mean()
    res = metrics.check(image, ref, mitsuba_relmse=meta["mitsuba_relmse"][str(spp)])
    print(res.report())
    assert res.passed, res.report()


def test_textured_scene_passes_the_reference_check():
    """scenes/tests/textured.xml (a checkerboard floor; a PNG on PLY and OBJ meshes with UVs,
    a sphere and a disk) at 64 spp against Mitsuba 3's converged render: image mean within
    0.5 %, relMSE at most 1.5x Mitsuba's own at 64 spp."""
    assert_matches_mitsuba("textured")


def test_textured_room_matches_its_reference():
    """The built-in textured room (spot light, sun, sky; a bitmap floor, a checkerboard wall,
    a textured PLY torus) at 64x64 and 64 spp against its 256x256 Mitsuba 3 reference box-
    filtered to 64x64 (exact for the box pixel filter), by the same rule: mean within 0.5 %,
    relMSE at most 1.5x Mitsuba's own at that size and spp (recorded in the JSON)."""
    meta = json.loads((REFERENCES / "textured_room.json").read_text())
    ref = np.load(REFERENCES / "textured_room.npy").reshape(64, 4, 64, 4, 3).mean(axis=(1, 3))
    with Render(builtin_scene("textured_room"),
                Settings(estimator="mis", seed=7, width=64, height=64)) as r:
        r.step(64)
        image = r.mean()
    res = metrics.check(image, ref, mitsuba_relmse=meta["mitsuba_relmse_64x64"]["64"])
    print(res.report())
    assert res.passed, res.report()


# ================================================= textures on every colour parameter ==

#: a colour for every texturable parameter (eta and k within [0, 1], as checkerboard
#: colours must be)
COLOURS = {"reflectance": "0.3, 0.6, 0.9", "diffuse_reflectance": "0.3, 0.6, 0.9",
           "specular_reflectance": "0.9, 0.7, 0.5", "specular_transmittance": "0.6, 0.8, 1",
           "eta": "0.2, 0.9, 0.6", "k": "0.95, 0.7, 0.5"}
#: (BSDF, the one nested in it or None, other parameters)
TEXTURED_BSDFS = [
    ("diffuse", None, ""), ("plastic", None, ""),
    ("plastic", None, '<boolean name="nonlinear" value="true"/>'),
    ("roughplastic", None, '<float name="alpha" value="0.2"/><boolean name="nonlinear" value="true"/>'),
    ("conductor", None, ""), ("roughconductor", None, '<float name="alpha" value="0.3"/>'),
    ("dielectric", None, ""), ("roughdielectric", None, '<float name="alpha" value="0.2"/>'),
    ("thindielectric", None, ""),
    ("twosided", "plastic", ""), ("twosided", "roughconductor", '<float name="alpha" value="0.3"/>'),
]


def bsdf_xml(kind, inner, extra, textured):
    """A BSDF whose every texturable colour is a constant, or a checkerboard of that colour
    on both squares (a constant texture)."""
    from renderer.bsdfs import REGISTRY
    name = inner or kind
    colours = ""
    for p in REGISTRY[name].texturable:
        if textured:
            colours += (f'<texture type="checkerboard" name="{p}"><rgb name="color0" '
                        f'value="{COLOURS[p]}"/><rgb name="color1" value="{COLOURS[p]}"/></texture>')
        else:
            colours += f'<rgb name="{p}" value="{COLOURS[p]}"/>'
    body = f'<bsdf type="{name}">{extra}{colours}</bsdf>'
    return f'<bsdf type="twosided">{body}</bsdf>' if inner else body


@pytest.mark.parametrize("kind, inner, extra", TEXTURED_BSDFS,
                         ids=[f"{k}-{i}" if i else k for k, i, _ in TEXTURED_BSDFS])
def test_a_constant_texture_gives_the_constant_kernel(tmp_path, kind, inner, extra):
    """A BSDF whose colours are all textures that are one colour everywhere samples and
    evaluates exactly as the BSDF with those constant colours: the per-path copy of its
    kernel (Materials.groups) or its per-path tint (diffuse) changes no number."""
    from renderer.bsdfs import make_bsdf
    from renderer.materials import Materials
    d = load_description(scene_file(tmp_path, f"""
        <shape type="rectangle">{bsdf_xml(kind, inner, extra, False)}</shape>
        <shape type="sphere">{bsdf_xml(kind, inner, extra, True)}</shape>"""))
    plain, textured = (s.bsdf for s in d.shapes)
    assert textured.textures or textured.nested[0].textures
    constant = make_bsdf(plain)
    mats = Materials([textured], [make_bsdf(textured)], [0], "cosine")
    assert mats.per_path or mats.any_tinted             # the colours are looked up per path
    rng = np.random.default_rng(4)
    n = 3000
    wo, wi = (rng.normal(size=(3, n)) for _ in range(2))
    wo, wi = (np.asarray(w / np.linalg.norm(w, axis=0), np.float32) for w in (wo, wi))
    u1, u2, u3 = rng.random((3, n), np.float32)
    uv = rng.random((2, n), np.float32) * 3 - 1
    material = np.zeros(n, np.int32)
    where = Where(uv, {})
    groups = mats.groups(material, where)
    tint = mats.tint_at(material, where) if mats.any_tinted else None
    want, got = constant.sample(wo, u1, u2, u3), mats.sample(groups, wo, u1, u2, u3, tint)
    for field in ("wi", "weight", "pdf", "delta", "eta"):
        np.testing.assert_array_equal(getattr(got, field), getattr(want, field), err_msg=field)
    at = mats.smooth(groups, n)
    if at is not None:
        f, pdf = mats.eval(at, wo, wi, tint, with_pdf=True)
        f_want, pdf_want = constant.eval_pdf(wo, wi)
        np.testing.assert_array_equal(f, f_want)
        np.testing.assert_array_equal(pdf, pdf_want)


def test_textures_vary_the_colours_per_path(tmp_path):
    """A checkerboard specular_reflectance on a mirror: each path's weight is the Fresnel
    reflectance times the square's colour at its uv (and the sampling weight of a textured
    plastic comes from the texture's mean, as in Mitsuba 3)."""
    from renderer.bsdfs import make_bsdf
    from renderer.materials import Materials
    d = load_description(scene_file(tmp_path, """
        <shape type="sphere"><bsdf type="conductor"><texture type="checkerboard"
            name="specular_reflectance"><rgb name="color0" value="1, 0.5, 0"/></texture></bsdf></shape>
        <shape type="sphere"><bsdf type="plastic"><texture type="checkerboard"
            name="diffuse_reflectance"><rgb name="color0" value="0.9, 0.9, 0.9"/><rgb
            name="color1" value="0.1, 0.1, 0.1"/></texture></bsdf></shape>"""))
    mirror, plastic = (s.bsdf for s in d.shapes)
    uv = np.array([[0.25, 0.75, 0.25], [0.25, 0.25, 0.75]], np.float32)
    wo = np.tile(np.array([[0.6], [0], [0.8]], np.float32), 3)
    mats = Materials([mirror], [make_bsdf(mirror)], [0], "cosine")
    bs = mats.sample(mats.groups(np.zeros(3, np.int32), Where(uv, {})), wo, *np.full((3, 3), 0.5, np.float32), None)
    F = make_bsdf(replace_params(mirror, specular_reflectance=np.ones(3))).sample(
        wo, *np.full((3, 3), 0.5, np.float32)).weight
    colours = mirror.textures["specular_reflectance"].eval(uv)
    np.testing.assert_allclose(colours, [[1, 0.2, 0.2], [0.5, 0.2, 0.2], [0, 0.2, 0.2]])
    np.testing.assert_allclose(bs.weight, F * colours, rtol=1e-6)
    assert make_bsdf(plastic).w_s == pytest.approx(1 / 1.5)         # s / (d + s), d = 0.5


def replace_params(desc, **params):
    from dataclasses import replace
    return replace(desc, params={**desc.params, **params}, textures={})


def test_textured_materials_scene_passes_the_reference_check():
    """scenes/tests/textured_materials.xml (textures on a plastic's and a roughplastic's
    diffuse and specular reflectance, a mirror's specular reflectance, a rough conductor's
    eta and k, a rough glass's and a thin pane's transmittance) at 64 spp against Mitsuba 3's
    converged render: image mean within 0.5 %, relMSE at most 1.5x Mitsuba's own at 64 spp."""
    assert_matches_mitsuba("textured_materials")


def test_the_viewer_lists_the_textured_test_scenes():
    from server.scenes import SceneCatalog
    listing = {e["name"]: e["has_reference"] for e in SceneCatalog([SCENE_DIR]).listing()}
    assert listing["textured_materials"] and listing["textured"]
