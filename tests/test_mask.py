"""The opacity mask (mask): the nested BSDF with probability α, a null interaction (the ray
goes on, unchanged) with probability 1 − α; α a number or a texture's luminance.

* Against Mitsuba 3 itself (skipped without the `mitsuba` package): f·cosθ and the pdf of
  the same <bsdf> element, α f and α p, at random uv and directions; the sampled null and
  mirror lobes, same random numbers, same directions, weights and densities.
* Sampling (test_composite_bsdfs.py, beside the blend's): χ² of the nested directions
  against α p, whose remainder cell (the null lobe's share, 1 − α) is counted too; a
  negative control with α misread.
* Its errors (no BSDF to mask, a mask in twosided): test_composite_bsdfs.py.
* The test scene against its converged Mitsuba 3 reference (null interactions counted in
  max_depth as Mitsuba counts them).
"""
from __future__ import annotations

import numpy as np
import pytest

from test_bsdfs_against_mitsuba import eval_pdf_match_mitsuba, random_dirs, theirs
from test_composite_bsdfs import image, ours
from test_textures import assert_matches_mitsuba

PLASTIC = '<bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.7, 0.2, 0.1"/></bsdf>'
ROUGH = ('<bsdf type="roughconductor"><string name="distribution" value="ggx"/>'
         '<float name="alpha" value="0.3"/><string name="material" value="Cu"/></bsdf>')
MASK = '<bsdf type="mask" id="m"><float name="opacity" value="{a}"/>{nested}</bsdf>'


def masks(tmp_path):
    noise = image(tmp_path, "opacity.png", np.random.default_rng(8).integers(0, 256, (8, 8)))
    return {
        "diffuse": (MASK.format(a=0.35, nested='<bsdf type="diffuse"/>'), False),
        "rough_textured": (f'<bsdf type="mask" id="m"><texture type="bitmap" name="opacity">'
                           f'<string name="filename" value="{noise}"/></texture>{ROUGH}</bsdf>', True),
        "twosided_plastic": (MASK.format(a=0.6, nested=f'<bsdf type="twosided">{PLASTIC}</bsdf>'), False),
    }


@pytest.mark.parametrize("name", ["diffuse", "rough_textured", "twosided_plastic"])
def test_eval_and_pdf_match_mitsuba(name, tmp_path):
    xml, textured = masks(tmp_path)[name]
    eval_pdf_match_mitsuba(xml, tmp_path, (41, 42), name == "twosided_plastic", textured=textured)


@pytest.mark.parametrize("opacity", [0.0, 0.4, 1.0])
def test_null_and_mirror_lobes_match_mitsuba(opacity, tmp_path):
    """The same (u1, u2, u3): where Mitsuba passes through (or takes the plastic's coating)
    so do we, along the same direction, with the same weight and density."""
    xml = MASK.format(a=opacity, nested=PLASTIC)
    mi, theirs_ = theirs(xml)
    mine = ours(xml, tmp_path, 1)
    n = 300
    wo = random_dirs(n, 12)
    g = np.random.default_rng(13)
    u1, u2, u3 = (g.random(n, dtype=np.float32) for _ in range(3))
    s = mine.sample(wo, u1, u2, u3)
    ctx = mi.BSDFContext()
    null = 0
    for j in range(n):
        si = mi.SurfaceInteraction3f()
        si.wi = mi.Vector3f(*map(float, wo[:, j]))
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        bs, w = theirs_.sample(ctx, si, float(u3[j]), mi.Point2f(float(u1[j]), float(u2[j])))
        theirs_delta = mi.has_flag(bs.sampled_type, mi.BSDFFlags.Delta)
        assert bool(s.delta[j]) == theirs_delta, j
        if theirs_delta:
            null += mi.has_flag(bs.sampled_type, mi.BSDFFlags.Null)
            np.testing.assert_allclose(np.array(bs.wo), s.wi[:, j], atol=1e-5)
            np.testing.assert_allclose(np.array(w), s.weight[:, j], rtol=1e-4, atol=1e-6)
            np.testing.assert_allclose(bs.pdf, s.pdf[j], rtol=1e-4)
    np.testing.assert_array_equal(s.wi[:, (u3 >= opacity)], -wo[:, (u3 >= opacity)])
    assert null == (u3 >= opacity).sum()
    assert opacity == 1 or null > 100


def test_mask_scene_passes_the_reference_check():
    """scenes/tests/mask.xml (leaves cut out of a quad by a bitmap opacity, a ball of plastic
    at opacity 0.35, max_depth 5) at 64 spp against Mitsuba 3's converged render: image mean
    within 0.5 %, relMSE at most 1.5x Mitsuba's own at 64 spp."""
    assert_matches_mitsuba("mask")
