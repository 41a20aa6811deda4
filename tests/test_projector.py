"""Lights shaped by images: the projector (a perspective camera run backwards, its irradiance
an image or a colour on the plane z = 1 of its frame) and the spot light's texture.

* Against Mitsuba 3 itself (skipped without the `mitsuba` package): what each light of
  scenes/tests/projector.xml (a BMP slide at aspect 1.5, a colour with its field of view
  along y, a textured spot) sends to 3000 random points, Le / pdf, equals Mitsuba's
  sample_direction weight; so does the textured spot of a scene whose cookie is a
  high-frequency JPEG.
* Φ, what light selection weighs, is the integral of the intensity over the sphere
  (Monte Carlo over uniform directions, a z-test).
* Both are delta lights, found by light sampling alone: no direction is sampled, so there
  is no χ² test; the scene test renders them (null where the image ends, behind the light).
* Errors: a texture where Mitsuba wants one, a projector's image that has no size, a
  projector whose frame scales.
* The test scene against its converged Mitsuba 3 reference.
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer import sampling
from renderer.errors import SceneError
from renderer.lights.projector import ProjectorLights
from renderer.lights.spot import SpotLights
from renderer.scene.loader import load_description

from test_textures import SCENE_DIR, assert_matches_mitsuba

try:
    from . import stats
except ImportError:
    import stats

SCENE = SCENE_DIR / "projector.xml"


def our_lights():
    d = load_description(SCENE)
    return (ProjectorLights.from_descs([e for e in d.emitters if e.type == "projector"]),
            SpotLights.from_descs([e for e in d.emitters if e.type == "spot"]))


def points(n=3000, seed=1):
    g = np.random.default_rng(seed)
    return np.stack([g.uniform(-3, 3, n), g.uniform(-0.5, 3.5, n), g.uniform(-3, 3, n)])


def arriving(lights, k, p):
    """Le / p(y) that light k of `lights` sends to the points p (3, n)."""
    s = lights.sample(p, np.full(p.shape[1], k), None, None)
    return np.asarray(s.Le, np.float64) / s.pdf


def mitsuba_arriving(emitter, p, mi):
    out = []
    for j in range(p.shape[1]):
        it = mi.Interaction3f()
        it.p = mi.Point3f(*map(float, p[:, j]))
        _, w = emitter.sample_direction(it, mi.Point2f(0.5, 0.5))
        out.append(np.array(w))
    return np.array(out).T


def mitsuba_emitters(path, word):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    return mi, [e for e in mi.load_file(str(path)).emitters() if str(e).startswith(word)]


@pytest.mark.parametrize("kind, k", [("Projector", 0), ("Projector", 1), ("SpotLight", 0)])
def test_what_the_lights_send_equals_mitsubas(kind, k):
    mi, theirs = mitsuba_emitters(SCENE, kind)
    projectors, spots = our_lights()
    p = points()
    ours = arriving(projectors if kind == "Projector" else spots, k, p)
    ref = mitsuba_arriving(theirs[k], p, mi)
    lit = ref.max(0) > 0
    assert lit.sum() > 150                        # the light reaches some of the points
    np.testing.assert_array_equal(ours.max(0) > 0, lit)     # the same edges of the image
    np.testing.assert_allclose(ours[:, lit], ref[:, lit], rtol=2e-4, atol=1e-7)


def test_a_textured_spot_of_a_fine_texture_equals_mitsubas(tmp_path):
    """A 256² cookie of texel noise (every texel its own value, bilinear): the colour of each
    direction as Mitsuba's within float32's rounding of uv on such a texture (1e-3 of the
    value at the 99.5th percentile, the sum within 1e-5)."""
    from PIL import Image
    Image.fromarray(np.random.default_rng(3).integers(0, 256, (256, 256), np.uint8)).save(
        tmp_path / "noise.png")
    xml = SCENE.read_text()
    start = xml.index('<emitter type="projector">')
    xml = xml[:start] + xml[xml.index('<emitter type="spot">'):]
    xml = xml.replace("textures/cookie.png", str(tmp_path / "noise.png"))
    (tmp_path / "spot.xml").write_text(xml)
    mi, theirs = mitsuba_emitters(tmp_path / "spot.xml", "SpotLight")
    d = load_description(tmp_path / "spot.xml")
    spots = SpotLights.from_descs([e for e in d.emitters if e.type == "spot"])
    p = points(seed=2)
    ours, ref = arriving(spots, 0, p), mitsuba_arriving(theirs[0], p, mi)
    lit = ref.max(0) > 0
    assert lit.sum() > 300
    rel = np.abs(ours[:, lit] - ref[:, lit]) / ref[:, lit]
    assert np.percentile(rel, 99.5) < 1e-3, np.percentile(rel, [50, 99, 99.5, 100])
    assert abs(ours[:, lit].sum() / ref[:, lit].sum() - 1) < 1e-5


@pytest.mark.parametrize("k", [0, 1])
def test_projector_power_is_the_integral_of_its_intensity(k):
    """Φ = π · scale · mean(E) · (2 tan(fov/2))² / a against 4π · mean I(ω) over 2·10⁶
    uniform directions (z-test); I(ω) is Le · r² of a point at r = 1 along ω."""
    projectors, _ = our_lights()
    n = 2_000_000
    u = stats.uniforms(n, 2, seed=20 + k)
    w = sampling.square_to_uniform_sphere(*u).astype(np.float64)
    pos = projectors.position[:, k:k + 1]
    intensity = arriving(projectors, k, pos + w).mean(0)          # at r = 1: Le = I
    est = 4 * np.pi * intensity
    r = stats.z_test(est.mean(), float(projectors.power[k]), est.std() / np.sqrt(n),
                     name=f"projector {k} power", alpha=0.01, n_tests=2)
    stats.check(r)


HEADER = """<?xml version="1.0"?>
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>
        <integer name="height" value="4"/><rfilter type="box"/></film></sensor>
    {emitter}
    <shape type="sphere"/>
</scene>"""


@pytest.mark.parametrize("emitter, message", [
    ('<emitter type="spot"><rgb name="texture" value="0.5"/></emitter>',
     "a spot light's texture must vary over the beam"),
    ('<emitter type="projector"><texture type="checkerboard" name="irradiance"/></emitter>',
     "a projector's irradiance must be a bitmap or a colour"),
    ('<emitter type="projector"/>', "needs a 'irradiance' parameter"),
    ('<emitter type="projector"><rgb name="irradiance" value="1"/><transform name="to_world">'
     '<scale value="2"/></transform></emitter>', "may only rotate and translate"),
    ('<emitter type="projector"><rgb name="irradiance" value="1"/><float name="fov" value="180"/>'
     '</emitter>', "fov = 180 is invalid"),
    ('<emitter type="point"><texture type="bitmap" name="intensity"><string name="filename" '
     'value="x.png"/></texture></emitter>', "cannot texture intensity of emitter 'point'"),
])
def test_light_texture_errors_name_the_place(emitter, message, tmp_path):
    path = tmp_path / "scene.xml"
    path.write_text(HEADER.format(emitter=emitter))
    with pytest.raises(SceneError, match=message) as e:
        load_description(path)
    assert e.value.line is not None


def test_projector_scene_passes_the_reference_check():
    """scenes/tests/projector.xml (two projectors, a textured spot, a dim sky, max_depth 3)
    at 64 spp against Mitsuba 3's converged render: image mean within 0.5 %, relMSE at
    most 1.5x Mitsuba's own at 64 spp."""
    assert_matches_mitsuba("projector")


@pytest.mark.parametrize("estimator, selection", [("nee", "power"), ("mis", "uniform"),
                                                  ("mis", "tree")])
def test_projector_scene_is_unbiased(estimator, selection):
    """The same scene under each light-selection policy: the masked image mean at 64 spp
    against the converged Mitsuba 3 reference, a z-test with both films' standard errors
    (|z| < 4 per channel; the policies weigh the projectors and the textured spot by the
    power their images and cookie carry)."""
    import json

    from renderer import Render, Settings, load_scene, metrics
    refs = SCENE_DIR / "references"
    ref, ref_se = np.load(refs / "projector.npy"), np.load(refs / "projector.stderr.npy")
    with Render(load_scene(str(SCENE)), Settings(estimator=estimator, seed=11,
                                                 light_selection=selection)) as r:
        r.step(64)
        image, stderr = r.mean(), r.stderr()
    z = metrics.bias_z(image, stderr, ref, ref_se)
    rel = metrics.mean_difference(image, ref)
    print(f"{estimator}/{selection}: mean {100 * rel} %, z = {z}")
    assert json.loads((refs / "projector.json").read_text())["spp"] >= 4096
    assert np.all(np.abs(z) < 4), f"image mean off by {100 * rel} % (z = {z})"
