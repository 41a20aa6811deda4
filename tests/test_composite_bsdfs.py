"""BSDFs made of others: blendbsdf (two BSDFs mixed by a number or a texture), normalmap
and bumpmap (the nested BSDF in a frame turned per hit by a texture); the mask's own tests
are in test_mask.py, its χ² beside the blend's here.

* Against Mitsuba 3 itself (skipped without the `mitsuba` package): f·cosθ and the pdf of
  the same <bsdf> element at random uv and directions (the frame x = dp/du, y = dp/dv).
* Sampling: χ² of the blend's (and the mask's) directions against its mixture pdf (a
  negative control with the weight misread), and each sample's weight is f·cosθ / p of the same pair.
* The test scene against its converged Mitsuba 3 reference.
"""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from renderer import vec
from renderer.bsdfs import make_bsdf
from renderer.errors import SceneError
from renderer.scene.loader import load_description

from test_bsdfs_against_mitsuba import (SCENE, eval_pdf_match_mitsuba, flat_where, local_dir,
                                        random_dirs)
from test_textures import assert_matches_mitsuba

try:
    from . import stats
except ImportError:
    import stats

LEVEL = dict(alpha=0.01, n_tests=60)


def image(tmp_path, name, pixels):
    path = tmp_path / name
    Image.fromarray(np.asarray(pixels, np.uint8)).save(path)
    return path


def normal_png(tmp_path):
    """8x8 normals in the frame, tilted up to 60° (some past the horizon of a grazing wo),
    as 8-bit (x + 1) / 2."""
    g = np.random.default_rng(5)
    theta, phi = np.radians(g.uniform(0, 60, (8, 8))), g.uniform(0, 2 * np.pi, (8, 8))
    n = np.stack((np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)), -1)
    return image(tmp_path, "normals.png", np.round((n + 1) / 2 * 255))


def height_png(tmp_path):
    g = np.random.default_rng(6)
    return image(tmp_path, "height.png", g.integers(0, 256, (8, 8)))


def composites(tmp_path):
    """<bsdf> elements (id "m") that both renderers load, by name: (xml, two-sided pairs)."""
    noise = image(tmp_path, "noise.png", np.random.default_rng(7).integers(0, 256, (8, 8, 3)))
    rough = ('<bsdf type="roughconductor"><string name="distribution" value="ggx"/>'
             '<float name="alpha" value="0.25"/><string name="material" value="Cu"/></bsdf>')
    plastic = ('<bsdf type="roughplastic"><string name="distribution" value="ggx"/>'
               '<float name="alpha" value="0.3"/><rgb name="diffuse_reflectance" value="0.2, 0.5, 0.8"/></bsdf>')
    tex = lambda name, path, raw=True: (f'<texture type="bitmap" name="{name}"><boolean name="raw" '  # noqa: E731
                                        f'value="{str(raw).lower()}"/><string name="filename" value="{path}"/></texture>')
    return {
        "blend_constant": (f'<bsdf type="blendbsdf" id="m"><float name="weight" value="0.3"/>'
                           f'<bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.4, 0.2"/></bsdf>'
                           f'{rough}</bsdf>', False),
        "blend_textured": (f'<bsdf type="blendbsdf" id="m">{tex("weight", noise, False)}{plastic}{rough}'
                           f'</bsdf>', False),
        "blend_glass": (f'<bsdf type="blendbsdf" id="m"><float name="weight" value="0.6"/>'
                        f'<bsdf type="roughdielectric"><float name="alpha" value="0.2"/><string '
                        f'name="distribution" value="ggx"/></bsdf>{rough}</bsdf>', True),
        "normalmap_plastic": (f'<bsdf type="normalmap" id="m">{tex("normalmap", normal_png(tmp_path))}'
                              f'{plastic}</bsdf>', False),
        "normalmap_no_shadowing": (f'<bsdf type="normalmap" id="m">{tex("normalmap", normal_png(tmp_path))}'
                                   f'<boolean name="use_shadowing_function" value="false"/>'
                                   f'<boolean name="flip_invalid_normals" value="false"/>{rough}</bsdf>', False),
        "bumpmap_plastic": (f'<bsdf type="bumpmap" id="m"><float name="scale" value="0.05"/>'
                            f'{tex("anything", height_png(tmp_path))}{plastic}</bsdf>', False),
        "bumpmap_diffuse": (f'<bsdf type="bumpmap" id="m"><float name="scale" value="0.3"/>'
                            f'{tex("h", height_png(tmp_path))}<bsdf type="diffuse"/></bsdf>', False),
    }


NAMES = ["blend_constant", "blend_textured", "blend_glass", "normalmap_plastic",
         "normalmap_no_shadowing", "bumpmap_plastic", "bumpmap_diffuse"]


@pytest.mark.parametrize("name", NAMES)
def test_eval_and_pdf_match_mitsuba(name, tmp_path):
    xml, two_sided = composites(tmp_path)[name]
    eval_pdf_match_mitsuba(xml, tmp_path, (31, 32), two_sided, textured=True)


def ours(xml, tmp_path, n, seed=1):
    path = tmp_path / "scene.xml"
    path.write_text(SCENE.format(bsdf=xml))
    uv = np.random.default_rng(seed).random((2, n)).astype(np.float32)
    return make_bsdf(load_description(path).shapes[0].bsdf).at(flat_where(uv))


@pytest.mark.parametrize("name", NAMES)
def test_weight_is_eval_over_pdf(name, tmp_path):
    """Each sample at its own hit: weight = f·cosθ / p and pdf = p of the same pair (the
    blend's mixture, the perturbed frame's), finite and ≥ 0 everywhere."""
    xml, two_sided = composites(tmp_path)[name]
    n = 6000
    bsdf = ours(xml, tmp_path, n)
    wo = random_dirs(n, 8, lower=two_sided)
    s = bsdf.sample(wo, *stats.uniforms(n, 3, seed=9))
    assert np.isfinite(s.weight).all() and (s.weight >= 0).all() and (s.pdf >= 0).all()
    f, p = bsdf.eval_pdf(wo, s.wi)
    ok = ~s.delta & (s.pdf > 1e-2) & (np.abs(wo[2]) > 0.05)
    assert ok.mean() > 0.3
    np.testing.assert_allclose(p[ok], s.pdf[ok], rtol=2e-3)
    np.testing.assert_allclose(s.weight[:, ok], f[:, ok] / p[ok], rtol=5e-3, atol=1e-5)


def blend_sampler(bsdf, wo, n):
    wob = np.repeat(np.asarray(wo, np.float32).reshape(3, 1), n, axis=1)

    def sample(u1, u2, u3):
        s = bsdf.sample(wob, u1, u2, u3)
        return s.wi, (vec.max_component(s.weight) > 0) & ~s.delta

    def pdf(wi):
        return bsdf.pdf(np.repeat(np.asarray(wo, np.float32).reshape(3, 1), wi.shape[1], 1),
                        wi.astype(np.float32))
    return sample, pdf


BLEND = ('<bsdf type="blendbsdf" id="m"><float name="weight" value="{w}"/><bsdf type="diffuse"/>'
         '<bsdf type="roughconductor"><string name="distribution" value="ggx"/>'
         '<float name="alpha" value="0.2"/></bsdf></bsdf>')


def directions_chi2(bsdf, theta, seed, density=None, name=""):
    """χ² of the smooth directions that `bsdf` samples from wo at θo = theta (φ 30°) against
    the pdf of `density` (the same BSDF by default); its samples of Dirac lobes fall in the
    remainder cell, which expects N (1 − ∫p)."""
    n = 300_000
    sample, pdf = blend_sampler(bsdf, local_dir(theta, 30), n)
    if density is not None:
        _, pdf = blend_sampler(density, local_dir(theta, 30), n)
    return stats.chi2_test_2d(sample, pdf, stats.hemisphere_domain(), n=n, bins=(20, 40), dims=3,
                              seed=seed, name=name, **LEVEL)


#: BSDFs that mix densities, each at its parameter {w}: a blend of a diffuse and a GGX
#: conductor (weight), a mask around a GGX conductor (opacity: its null lobe takes 1 − α)
MIXTURES = {
    "blendbsdf": BLEND,
    "mask": ('<bsdf type="mask" id="m"><float name="opacity" value="{w}"/><bsdf type="roughconductor">'
             '<string name="distribution" value="ggx"/><float name="alpha" value="0.2"/></bsdf></bsdf>'),
}


@pytest.mark.parametrize("name, theta", [("blendbsdf", 20.0), ("blendbsdf", 65.0),
                                         ("mask", 25.0), ("mask", 70.0)])
def test_mixture_sampling_chi2(name, theta, tmp_path):
    """The blend's directions follow its mixture pdf (1 − w) p_diffuse + w p_ggx; the mask's
    follow α p_ggx, its null lobe taking the rest."""
    bsdf = ours(MIXTURES[name].format(w=0.35), tmp_path, 1)
    stats.check(directions_chi2(bsdf, theta, 40 + int(theta), name=f"{name} θo={theta}"))


@pytest.mark.parametrize("name", sorted(MIXTURES))
def test_mixture_sampling_negative_control(name, tmp_path):
    """Samples of w = 0.35 against the pdf of w = 0.45 (the mask's α: 0.4) are rejected."""
    bsdf = ours(MIXTURES[name].format(w=0.35), tmp_path, 1)
    wrong = ours(MIXTURES[name].format(w=0.45 if name == "blendbsdf" else 0.4), tmp_path, 1)
    stats.check_rejects(directions_chi2(bsdf, 40, 45, density=wrong))


@pytest.mark.parametrize("body, message", [
    ('<bsdf type="blendbsdf" id="m"><bsdf type="diffuse"/></bsdf>', "needs two nested <bsdf>"),
    ('<bsdf type="normalmap" id="m"><bsdf type="diffuse"/></bsdf>', "needs a 'normalmap' parameter"),
    ('<bsdf type="bumpmap" id="m"><bsdf type="diffuse"/></bsdf>', "needs one nested bitmap <texture>"),
    ('<bsdf type="bumpmap" id="m"><texture type="checkerboard" name="h"/><bsdf type="diffuse"/>'
     '</bsdf>', "not a checkerboard texture"),
    ('<bsdf type="normalmap" id="m"><rgb name="normalmap" value="0.5, 0.5, 1"/></bsdf>',
     "needs a nested <bsdf>"),
    ('<bsdf type="mask" id="m"><float name="opacity" value="0.5"/></bsdf>', "mask needs a nested <bsdf>"),
    ('<bsdf type="mask" id="m"><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf>', "at most one <bsdf>"),
    ('<bsdf type="twosided" id="m"><bsdf type="mask"><bsdf type="diffuse"/></bsdf></bsdf>',
     "mask cannot be nested in twosided"),
    ('<bsdf type="mask" id="m"><rgb name="opacity" value="0.5"/><bsdf type="diffuse"/></bsdf>',
     "'opacity' of bsdf 'mask' must be given as <float>"),
])
def test_composite_errors_name_the_place(body, message, tmp_path):
    path = tmp_path / "scene.xml"
    path.write_text(SCENE.format(bsdf=body))
    with pytest.raises(SceneError, match=message) as e:
        load_description(path)
    assert e.value.line is not None


def test_blend_and_maps_scene_passes_the_reference_check():
    """scenes/tests/blend_and_maps.xml (a bitmap-weighted blend of rough plastic and a
    mirror, a normal-mapped and a bump-mapped rough plastic) at 64 spp against Mitsuba 3's
    converged render: image mean within 0.5 %, relMSE at most 1.5x Mitsuba's own at 64 spp."""
    assert_matches_mitsuba("blend_and_maps")


def test_a_blend_with_a_mirror_is_the_mixture_of_its_parts():
    """scenes/tests/blend_mirror.xml: a ball that sees only the light and the sky, so its
    image is exactly 0.5 · (its image in plastic + its image in gold). PathLab's blend at
    64 spp against that mixture of Mitsuba 3's converged renders of the two parts: every
    channel mean within 0.5 % and |z| < 4 (the standard errors of both). (Mitsuba 3.9.1's
    own blend of the two is 10.6 % darker in red than that mixture: it weighs a sample of
    the mirror's Dirac lobe with the plastic's value and density in its direction.)"""
    from renderer import Render, Settings, load_scene, metrics
    from test_textures import SCENE_DIR
    refs = SCENE_DIR / "references"
    parts = [np.load(refs / f"blend_mirror_{p}.npy").astype(np.float64) for p in ("plastic", "gold")]
    errs = [np.load(refs / f"blend_mirror_{p}.stderr.npy").astype(np.float64) for p in ("plastic", "gold")]
    mixture, mixture_se = 0.5 * (parts[0] + parts[1]), 0.5 * np.hypot(errs[0], errs[1])
    with Render(load_scene(str(SCENE_DIR / "blend_mirror.xml")), Settings(estimator="mis", seed=7)) as r:
        r.step(64)
        image, stderr = r.mean(), r.stderr()
    res = metrics.check(image, mixture)
    z = metrics.bias_z(image, stderr, mixture, mixture_se)
    print(res.report(), z)
    assert res.passed, res.report()
    assert np.all(np.abs(z) < 4), z
