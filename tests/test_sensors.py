"""The thin lens and orthographic cameras (renderer/camera.py), the samplers' sample counts and
the direct integrator as the loader reads them.

* The lens: the points where a pixel's rays leave the lens are uniform on its disk (χ², with
  a negative control), and all of them meet on the plane of focus.
* The rays of every camera type are Mitsuba 3's for the same film and lens samples.
* The two test scenes against their converged Mitsuba 3 references at 64 spp: the image
  mean unbiased (a z-test with the film's standard error) and the relMSE at most 1.5× Mitsuba's.
* Sample counts are rounded as Mitsuba's samplers round them; `direct` renders as MIS at
  max_depth 2 where that has Mitsuba's expected image, and is refused where it has not.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from renderer import Render, Settings, load_scene, metrics
from renderer.camera import ThinLensCamera, make_camera
from renderer.errors import SceneError
from renderer.scene.loader import SAMPLE_COUNT, load_description

import stats
from test_include import scene, write

TESTS = Path(__file__).resolve().parent.parent / "scenes" / "tests"
LEVEL = stats.SAMPLING_LEVEL


def thin_lens(width=8, height=6):
    return make_camera(load_description(TESTS / "thinlens.xml").sensor, width, height)


def lens_points(camera: ThinLensCamera, u1, u2, pixel=21, jx=0.3, jy=0.7):
    """Where the rays of one film point leave the lens plane (z = 0), over the radius."""
    n = len(u1)
    o, d, _ = camera.generate_rays(np.full(n, pixel), np.full(n, jx), np.full(n, jy), (u1, u2))
    o_local = camera.axes.T @ (o.astype(np.float64) - camera.origin[:, None])
    d_local = camera.axes.T @ d.astype(np.float64)
    a = o_local - d_local * (o_local[2] / d_local[2])
    return a[:2] / camera.aperture_radius, o_local, d_local


def test_lens_points_are_uniform_on_the_disk():
    cam = thin_lens()
    r = stats.chi2_test_2d(lambda u1, u2: lens_points(cam, u1, u2)[0],
                           lambda p: np.full(p[0].shape, 1 / np.pi), stats.disk_domain(),
                           n=200_000, bins=(10, 20), seed=5, name="thin lens aperture", **LEVEL)
    stats.check(r)


def test_negative_control_lens_points_by_radius():
    """Points uniform in the radius (not in the area) must be rejected."""
    cam = thin_lens()

    def by_radius(u1, u2):
        x, y = lens_points(cam, u1, u2)[0]
        r = np.hypot(x, y)
        return x * r, y * r
    r = stats.chi2_test_2d(by_radius, lambda p: np.full(p[0].shape, 1 / np.pi),
                           stats.disk_domain(), n=200_000, bins=(10, 20), seed=5,
                           name="NEGATIVE CONTROL lens points uniform in r", **LEVEL)
    stats.check_rejects(r)


def test_the_rays_of_a_film_point_meet_on_the_plane_of_focus():
    cam = thin_lens()
    u = stats.uniforms(1000, 2, seed=3)
    _, o, d = lens_points(cam, *u)
    focus = o + d * ((cam.focus_distance - o[2]) / d[2])
    assert np.ptp(focus[:2], axis=1).max() < 1e-5 * cam.focus_distance
    assert np.ptp(o[:2], axis=1).min() > cam.aperture_radius          # the lens is sampled


@pytest.mark.parametrize("sensor", [
    '<sensor type="thinlens"><float name="fov" value="40"/><float name="aperture_radius" '
    'value="0.3"/><float name="focus_distance" value="3"/>{to_world}{film}</sensor>',
    '<sensor type="orthographic">{scaled}{film}</sensor>',
    '<sensor type="perspective"><float name="fov" value="50"/><string name="fov_axis" '
    'value="smaller"/><float name="focus_distance" value="3"/>{to_world}{film}</sensor>',
])
def test_rays_are_mitsubas(tmp_path, sensor):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    lookat = '<lookat origin="1, 2, 5" target="0, 0.5, 0" up="0, 1, 0"/>'
    text = sensor.format(
        to_world=f'<transform name="to_world">{lookat}</transform>',
        scaled=f'<transform name="to_world"><scale x="2" y="2"/>{lookat}</transform>',
        film='<film type="hdrfilm"><integer name="width" value="12"/><integer name="height" '
             'value="8"/><rfilter type="box"/></film>')
    path = write(tmp_path / "s.xml", f'<scene version="3.0.0">{text}</scene>')
    cam = make_camera(load_description(path).sensor)
    theirs = mi.load_file(str(path)).sensors()[0]
    rng = np.random.default_rng(2)
    pixel = rng.integers(0, 96, 50)
    jx, jy, u1, u2 = rng.random((4, 50))
    o, d, tfar = cam.generate_rays(pixel, jx, jy, (u1, u2) if cam.needs_lens else None)
    for k in range(50):
        film = [((pixel[k] % 12) + jx[k]) / 12, ((pixel[k] // 12) + jy[k]) / 8]
        ray, _ = theirs.sample_ray(0.0, 0.5, film, [u1[k], u2[k]])
        np.testing.assert_allclose(o[:, k], np.array(ray.o), atol=2e-5)
        np.testing.assert_allclose(d[:, k], np.array(ray.d), atol=2e-5)
        assert tfar[k] == pytest.approx(ray.maxt, rel=1e-5)


@pytest.mark.parametrize("name", ["thinlens", "orthographic"])
def test_cameras_against_the_mitsuba_reference(name):
    with Render(load_scene(TESTS / f"{name}.xml"), Settings(seed=7)) as r:
        r.step(64)
        image, stderr = r.mean(), r.stderr()
    ref = np.load(TESTS / "references" / f"{name}.npy")
    mitsuba = json.loads((TESTS / "references" / f"{name}.json").read_text())["mitsuba_relmse"]
    res = metrics.check(image, ref, mitsuba_relmse=mitsuba["64"])
    print(res.report())
    z = metrics.bias_z(image, stderr, ref)
    assert np.all(np.abs(z) < 4), (z, res.report())
    assert res.ratio is not None and res.ratio <= 1.5, res.report()


# ============================================================== loader: sensors ==

@pytest.mark.parametrize("sensor, message", [
    ('<sensor type="thinlens"/>', "needs a 'aperture_radius' parameter"),
    ('<sensor type="thinlens"><float name="aperture_radius" value="-1"/></sensor>',
     "aperture_radius = -1 is invalid"),
    ('<sensor type="perspective"><float name="focus_distance" value="0"/></sensor>',
     "focus_distance = 0 is invalid"),
    ('<sensor type="orthographic"><float name="fov" value="30"/></sensor>',
     "unknown parameter 'fov' for sensor 'orthographic'"),
    ('<sensor type="orthographic"><transform name="to_world"><matrix value="1 0 0 0 0 1 0 0 0 0 '
     '1 0 0 0 1 1"/></transform></sensor>', "only affine matrices"),
])
def test_bad_sensors(tmp_path, sensor, message):
    with pytest.raises(SceneError, match=message):
        load_description(write(tmp_path / "s.xml", f'<scene version="3.0.0">{sensor}</scene>'))


def test_sample_counts_are_rounded_as_mitsuba_rounds_them(tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    for kind, rounding in SAMPLE_COUNT.items():
        for n in (1, 2, 3, 5, 10, 15, 17, 26, 50, 100):
            assert rounding(n) == mi.load_dict({"type": kind, "sample_count": n}).sample_count()
    d = load_description(write(tmp_path / "s.xml", scene("", sensor=(
        '<sensor type="perspective"><sampler type="ldsampler"><integer name="sample_count" '
        'value="20"/><integer name="seed" value="3"/></sampler></sensor>'))))
    assert (d.sensor.sampler.type, d.sensor.spp, d.sensor.sampler.seed) == ("ldsampler", 64, 3)
    assert any("takes 64 samples per pixel for sample_count 20" in w for w in d.warnings)


# ========================================================= loader: direct integrator ==

def direct(tmp_path, params, body='<shape type="sphere"/>'):
    return load_description(write(tmp_path / "s.xml", scene(
        f'<integrator type="direct">{params}</integrator>{body}')))


def test_direct_keeps_its_sample_counts(tmp_path):
    d = direct(tmp_path, '<boolean name="hide_emitters" value="true"/>')
    i = d.integrator
    assert (i.type, i.max_depth, i.emitter_samples, i.bsdf_samples, i.hide_emitters) == \
        ("direct", 2, 1, 1, True)
    assert d.warnings == []
    d = direct(tmp_path, '<integer name="shading_samples" value="4"/>')
    assert (d.integrator.emitter_samples, d.integrator.bsdf_samples) == (4, 4)
    assert d.warnings == []
    # the render takes them: the settings resolved for the scene have them as the split
    loaded = load_scene(write(tmp_path / "c.xml", scene(
        '<integrator type="direct"><integer name="emitter_samples" value="3"/>'
        '<integer name="bsdf_samples" value="0"/></integrator><shape type="sphere"/>')))
    eff = Settings().resolved(loaded)
    assert (eff.light_samples, eff.bsdf_samples, eff.split()) == (3, 0, (3, 0))
    assert Settings(light_samples=2).resolved(loaded).split() == (2, 0)
    assert Settings(estimator="bsdf", bsdf_samples=2).resolved(loaded).split() == (0, 2)
    assert direct(tmp_path, '<integer name="bsdf_samples" value="0"/>').integrator.bsdf_samples == 0


@pytest.mark.parametrize("params, body, message", [
    ('<integer name="bsdf_samples" value="0"/>',
     '<shape type="sphere"><bsdf type="dielectric"/></shape>', "bsdf_samples=0 leaves the "
     "dielectric BSDF at line 2 without its mirror or glass lobe, as in Mitsuba"),
    ('<integer name="emitter_samples" value="0"/>', '<emitter type="point"/>',
     "emitter_samples=0 leaves the point light at line 2 black, as in Mitsuba"),
    ('<integer name="emitter_samples" value="3"/>', '<emitter type="spot"/>',
     "Mitsuba 3 adds each of its 3 samples of that light in full"),
])
def test_direct_says_what_a_strategy_without_samples_leaves_black(tmp_path, params, body, message):
    d = direct(tmp_path, params, body)
    assert any(message in w for w in d.warnings), d.warnings


@pytest.mark.parametrize("params, body, message", [
    ('<integer name="emitter_samples" value="0"/><integer name="bsdf_samples" value="0"/>', "",
     "at least one emitter or BSDF sample"),
    ('<integer name="shading_samples" value="2"/><integer name="bsdf_samples" value="1"/>', "",
     "either shading_samples or emitter_samples"),
])
def test_direct_refused_where_mitsuba_refuses(tmp_path, params, body, message):
    with pytest.raises(SceneError, match=message):
        direct(tmp_path, params, body)
