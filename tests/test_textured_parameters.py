"""Parameters that textures give beside colours: a rough BSDF's roughness (alpha, alpha_u,
alpha_v, where Mitsuba 3 allows a texture), and the mesh_attribute texture (a mesh's vertex
and face values by name).

* Against Mitsuba 3 itself (skipped without the `mitsuba` package): f·cosθ and the pdf of
  the same <bsdf> element at random uv; the attributes at the hits of random rays.
* Each sample's weight is f·cosθ / p of the same pair at the same hit.
* The two test scenes against their converged Mitsuba 3 references.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from renderer.bsdfs import make_bsdf
from renderer.errors import SceneError
from renderer.scene.loader import load_description
from renderer.textures import MeshAttribute, Where

from test_bsdfs_against_mitsuba import SCENE, eval_pdf_match_mitsuba, flat_where, random_dirs
from test_textures import assert_matches_mitsuba

try:
    from . import stats
except ImportError:
    import stats

SCENE_DIR = Path(__file__).resolve().parent.parent / "scenes" / "tests"


def checker(name, a, b, scale=4):
    return (f'<texture type="checkerboard" name="{name}"><float name="color0" value="{a}"/>'
            f'<float name="color1" value="{b}"/><transform name="to_uv"><scale x="{scale}" '
            f'y="{scale}"/></transform></texture>')


#: rough BSDFs with textured roughness, and whether they are two-sided
ROUGH = {
    "roughconductor_ggx_alpha": (
        f'<bsdf type="roughconductor" id="m"><string name="distribution" value="ggx"/>'
        f'{checker("alpha", 0.05, 0.4)}<string name="material" value="Au"/></bsdf>', False),
    "roughconductor_beckmann_uv": (
        f'<bsdf type="roughconductor" id="m"><string name="distribution" value="beckmann"/>'
        f'{checker("alpha_u", 0.05, 0.3)}{checker("alpha_v", 0.3, 0.05)}'
        f'<string name="material" value="a-C"/></bsdf>', False),
    "roughconductor_ggx_u_only": (
        f'<bsdf type="roughconductor" id="m"><string name="distribution" value="ggx"/>'
        f'{checker("alpha_u", 0.1, 0.5)}<float name="alpha_v" value="0.2"/></bsdf>', False),
    "roughdielectric_ggx_alpha": (
        f'<bsdf type="roughdielectric" id="m"><string name="distribution" value="ggx"/>'
        f'{checker("alpha", 0.08, 0.4)}<float name="int_ior" value="1.5"/></bsdf>', True),
    "roughdielectric_ggx_uv": (
        f'<bsdf type="roughdielectric" id="m"><string name="distribution" value="ggx"/>'
        f'{checker("alpha_u", 0.1, 0.3)}{checker("alpha_v", 0.25, 0.1)}</bsdf>', True),
}


@pytest.mark.parametrize("name", sorted(ROUGH))
def test_textured_roughness_matches_mitsuba(name, tmp_path):
    """f·cosθ and pdf at 400 random (uv, wo, wi) equal Mitsuba's (Beckmann: f only, PathLab
    samples its normals from D cosθ, Mitsuba the visible ones)."""
    xml, two_sided = ROUGH[name]
    mine = eval_pdf_match_mitsuba(xml, tmp_path, (21, 22), two_sided, textured=True,
                                  pdf="beckmann" not in name)
    assert np.ndim(mine.dist.alpha if hasattr(mine.dist, "alpha") else mine.dist.au) == 1


def test_bitmap_roughness_is_its_luminance(tmp_path):
    """A bitmap gives a number as Mitsuba's eval_1: the luminance of its (linear) colour."""
    from PIL import Image
    rng = np.random.default_rng(3)
    Image.fromarray(rng.integers(0, 256, (8, 8, 3)).astype(np.uint8)).save(tmp_path / "a.png")
    xml = ('<bsdf type="roughconductor" id="m"><string name="distribution" value="ggx"/>'
           f'<texture type="bitmap" name="alpha"><string name="filename" value="{tmp_path / "a.png"}"/></texture>'
           '<string name="material" value="Cu"/></bsdf>')
    eval_pdf_match_mitsuba(xml, tmp_path, (23, 24), False, textured=True)


@pytest.mark.parametrize("name", sorted(ROUGH))
def test_textured_roughness_weight_is_eval_over_pdf(name, tmp_path):
    """Each path's sample at its own α: weight = f·cosθ / p of the same pair there."""
    xml, two_sided = ROUGH[name]
    path = tmp_path / "scene.xml"
    path.write_text(SCENE.format(bsdf=xml))
    n = 4000
    uv = np.random.default_rng(1).random((2, n)).astype(np.float32)
    bsdf = make_bsdf(load_description(path).shapes[0].bsdf).at(flat_where(uv))
    wo = random_dirs(n, 5, lower=two_sided)
    s = bsdf.sample(wo, *stats.uniforms(n, 3, seed=6))
    ok = (s.pdf > 1e-2) & (np.abs(wo[2]) > 0.05)
    f, p = bsdf.eval_pdf(wo, s.wi)
    assert ok.mean() > 0.5
    np.testing.assert_allclose(p[ok], s.pdf[ok], rtol=2e-3)
    np.testing.assert_allclose(s.weight[:, ok], f[:, ok] / p[ok], rtol=5e-3, atol=1e-5)


def test_textured_roughness_scene_passes_the_reference_check():
    """scenes/tests/textured_roughness.xml (checkerboard α on gold and glass, checkerboard
    α_u and α_v on carbon, a bitmap α on the floor) at 64 spp against Mitsuba 3's converged
    render: image mean within 0.5 %, relMSE at most 1.5x Mitsuba's own at 64 spp."""
    assert_matches_mitsuba("textured_roughness")


# ==================================================================== mesh_attribute ==

PAINTED = SCENE_DIR / "meshes" / "painted.ply"


def painted_scene(tmp_path, name, transform='<scale x="-1"/><rotate y="1" angle="30"/>'):
    """The painted ball (mirrored: its corners are reordered) with a material that looks
    up the attribute `name`."""
    path = tmp_path / "scene.xml"
    path.write_text(SCENE.format(bsdf="").replace(
        '<shape type="sphere"><ref id="m"/></shape>',
        f'<shape type="ply"><string name="filename" value="{PAINTED}"/>'
        f'<transform name="to_world">{transform}</transform><bsdf type="diffuse">'
        f'<texture type="mesh_attribute" name="reflectance"><string name="name" value="{name}"/>'
        f'</texture></bsdf></shape>'))
    return path


@pytest.mark.parametrize("name", ["vertex_color", "face_color", "vertex_gloss"])
def test_mesh_attributes_at_hits_match_mitsuba(name, tmp_path):
    """The attribute at the hits of 200 random rays (interpolated over the triangle, or the
    face's) equals Mitsuba 3's mesh_attribute texture there; a one-channel one is a gray."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    from renderer.scene.compile import Scene
    from common import hits_against_mitsuba
    path = painted_scene(tmp_path, name)
    ours, theirs = Scene(load_description(path)), mi.load_file(str(path))
    texture = mi.load_dict({"type": "mesh_attribute", "name": name})
    g = np.random.default_rng(2)
    d = g.normal(size=(3, 200))
    d /= np.linalg.norm(d, axis=0)
    o = g.normal(size=(3, 200)) * 0.3 - 4 * d
    surf, pairs = hits_against_mitsuba(ours, theirs, o, d)
    mine = MeshAttribute(name).at(surf.where((surf.ns, surf.ns)))
    assert len(pairs) > 100
    for j, si in pairs:
        np.testing.assert_allclose(mine[:, j], np.array(texture.eval(si)), rtol=2e-4, atol=2e-5)


def test_mesh_attribute_errors_name_the_shape(tmp_path):
    """An attribute the mesh lacks is refused at the shape, with the ones it has; so is a
    mesh_attribute texture on a plastic's colour (its lobe weights need a mean)."""
    with pytest.raises(SceneError, match=r"mesh attribute 'vertex_shine'.*its attributes: "
                                         r"face_color, vertex_color, vertex_gloss"):
        load_description(painted_scene(tmp_path, "vertex_shine"))
    path = painted_scene(tmp_path, "vertex_color")
    path.write_text(path.read_text().replace('<bsdf type="diffuse"><texture type="mesh_attribute" '
                                             'name="reflectance">', '<bsdf type="plastic"><texture '
                                             'type="mesh_attribute" name="diffuse_reflectance">'))
    with pytest.raises(SceneError, match="plastic cannot take a mesh_attribute texture as its "
                                         "diffuse_reflectance.*Mitsuba 3 refuses it too"):
        load_description(path)


def test_mesh_attribute_scene_passes_the_reference_check():
    """scenes/tests/mesh_attribute.xml (a PLY ball's vertex colours as a diffuse reflectance
    and as a rough metal's specular reflectance, its face colours scaled on a two-sided
    diffuse) at 64 spp against Mitsuba 3's converged render: image mean within 0.5 %,
    relMSE at most 1.5x Mitsuba's own at 64 spp."""
    assert_matches_mitsuba("mesh_attribute")
