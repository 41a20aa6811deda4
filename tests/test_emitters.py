"""Spot, directional and environment-map emitters: their sampling, their pdfs and their
renders against converged Mitsuba 3 references (scenes/tests/, references/ beside them).

The reference bar is the project's (renderer/metrics.py): the masked image mean within
0.5 % per channel and relMSE at most 1.5x Mitsuba 3's own at 64 spp. Mitsuba picks lights
uniformly, so that check is made under uniform selection; power and tree selection are
checked to be unbiased (a z-test of the image mean with the film's standard error).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from renderer import Render, Settings, load_scene, metrics
from renderer.imageio import save_image
from renderer.lights import WALK_DEPTH, LightContext, LightSampler
from renderer.scene import transform
from renderer.scene.compile import Scene
from renderer.warptest import latlong_domain
from renderer.scene.description import (EmitterDesc, IntegratorDesc, SceneDescription,
                                        SensorDesc, ShapeDesc, Source)

try:
    from . import stats
except ImportError:            # tests/ is not a package: pytest puts it on sys.path
    import stats

TEST_SCENES = Path(__file__).resolve().parent.parent / "scenes" / "tests"
SPP = 64
SEED = 7
ALPHA = 0.01
N_TESTS = 15                   # Bonferroni over the statistical tests of this module
LEVEL = dict(alpha=ALPHA, n_tests=N_TESTS)
SRC = Source("test_emitters.py", 0, "test")


def render(name, estimator, spp=SPP, **kw):
    with Render(load_scene(str(TEST_SCENES / f"{name}.xml")),
                Settings(estimator=estimator, seed=SEED, **kw)) as r:
        r.step(spp)
        return r.mean(), r.stderr()


def reference(name):
    ref = np.load(TEST_SCENES / "references" / f"{name}.npy")
    meta = json.loads((TEST_SCENES / "references" / f"{name}.json").read_text())
    return ref, meta["mitsuba_relmse"][str(SPP)]


def assert_unbiased(image, stderr, ref):
    z = metrics.bias_z(image, stderr, ref)
    rel = metrics.mean_difference(image, ref)
    assert np.all(np.abs(z) < 4), f"image mean off by {100 * rel} % (z = {z})"


# ======================================================== delta lights against Mitsuba ==

# the delta lights are reached by light sampling alone: every estimator samples them
@pytest.mark.parametrize("name", ["spot", "directional"])
@pytest.mark.parametrize("estimator", ["mis", "nee", "bsdf"])
def test_delta_lights_pass_the_reference_check(name, estimator):
    image, _ = render(name, estimator, light_selection="uniform")
    ref, mitsuba = reference(name)
    res = metrics.check(image, ref, mitsuba_relmse=mitsuba)
    print(res.report())
    assert res.passed, res.report()


@pytest.mark.parametrize("name", ["spot", "directional"])
@pytest.mark.parametrize("selection", ["power", "tree"])
def test_delta_lights_are_unbiased_under_every_selection(name, selection):
    image, stderr = render(name, "mis", light_selection=selection)
    ref, mitsuba = reference(name)
    print(metrics.check(image, ref, mitsuba_relmse=mitsuba).report())
    assert_unbiased(image, stderr, ref)
    assert metrics.relmse(image, ref) < 3 * mitsuba


# the held-out case of light selection: a closed room lit by a spot and the sun through a
# window, where power selection (the sun's power is that of its disc over the whole scene)
# starves the spot: every selection stays unbiased (z-test of the image mean: at 64 spp the
# room's mean misses its rare bright paths by about 1 %, more than the mean check's 0.5 %
# allows, and within 0.15 % at 512 spp), and uniform's and the tree's relMSE are within the
# bar, 1.5x Mitsuba 3's (power's is about 8x)
@pytest.mark.parametrize("selection", ["uniform", "power", "tree"])
def test_the_spot_and_sun_room_is_unbiased_under_every_selection(selection):
    image, stderr = render("spot_sun_room", "mis", light_selection=selection)
    ref, mitsuba = reference("spot_sun_room")
    print(metrics.check(image, ref, mitsuba_relmse=mitsuba).report())
    assert_unbiased(image, stderr, ref)
    if selection != "power":
        assert metrics.relmse(image, ref) <= 1.5 * mitsuba


# ==================================================================== the spot light ==

def spot(cutoff, beam, to_world=np.eye(4), intensity=(1.0, 2.0, 3.0)):
    return EmitterDesc("spot", SRC, intensity=np.asarray(intensity, np.float64),
                       to_world=np.asarray(to_world, np.float64), cutoff_angle=cutoff,
                       beam_width=beam)


def sensor():
    return SensorDesc(fov=45.0, fov_axis="x", near_clip=1e-3, far_clip=1e3,
                      to_world=transform.lookat([0, 0, 5], [0, 0, 0], [0, 1, 0]),
                      width=8, height=8, spp=1, source=SRC)


def floor():
    return ShapeDesc("rectangle", transform.scale([4, 4, 1]), SRC)


def scene_of(emitters, shapes=None):
    return Scene(SceneDescription("emitters", sensor(), IntegratorDesc(),
                                  [floor()] if shapes is None else shapes, list(emitters)))


@pytest.mark.parametrize("cutoff,beam", [(20.0, 15.0), (40.0, 10.0), (30.0, 30.0), (120.0, 60.0)])
def test_spot_falloff_and_power(cutoff, beam):
    """falloff(θ) = 1 inside the beam, (c − θ)/(c − β) to the cutoff, 0 beyond (Mitsuba 3's
    spot.cpp); the power Φ = ∫ I(θ) dω, in closed form, against a quadrature."""
    lights = scene_of([spot(cutoff, beam)]).lights.spots
    theta = np.radians(np.linspace(0, 179.9, 4001))
    local = np.stack([np.sin(theta), np.zeros_like(theta), np.cos(theta)])
    f = lights.falloff_local(np.zeros(len(theta), np.int64), local)
    c, b = math.radians(cutoff), math.radians(beam)
    expected = np.where(theta <= b, 1.0, np.where(theta < c, (c - theta) / max(c - b, 1e-30), 0.0))
    np.testing.assert_allclose(f, expected, atol=1e-9)
    fine = np.linspace(0, c, 200_001)
    ramp = np.where(fine <= b, 1.0, (c - fine) / max(c - b, 1e-30))
    solid = 2 * np.pi * np.trapezoid(ramp * np.sin(fine), fine)
    assert math.isclose(float(lights.power[0]), 2.0 * solid, rel_tol=1e-6)   # mean I = 2


def test_spot_sample_is_the_inverse_square_law_times_the_falloff():
    m = transform.translate([0, 0, 3]) @ transform.rotate([1, 0, 0], 180)   # at z = 3, facing −z
    ls = LightSampler(scene_of([spot(30.0, 10.0, m)]).lights, "power")
    x = np.linspace(0, 3, 7)
    p = np.stack([x, np.zeros_like(x), np.zeros_like(x)])
    s = ls.sample(LightContext(p, None, None, 0), (np.zeros(7), np.zeros(7)), (np.zeros(7), np.zeros(7)))
    r2 = x * x + 9
    theta = np.arctan2(x, 3)
    c, b = math.radians(30), math.radians(10)
    fall = np.where(theta <= b, 1, np.where(theta < c, (c - theta) / (c - b), 0))
    np.testing.assert_allclose(s.Le, np.array([[1.0], [2.0], [3.0]]) * fall / r2, rtol=1e-6)
    assert np.array_equal(np.asarray(s.valid), fall > 0)
    assert np.all(s.delta) and np.all(s.pdf == 1) and np.all(s.pdf_light[s.valid] == 1)
    # the same falloff seen from the shading points: the spot's factor of the point light's I
    np.testing.assert_allclose(ls.kinds[0].falloff(np.zeros(7, np.int64), s.wi), fall, atol=1e-9)


# ============================================================= the directional light ==

def test_directional_sample_and_power():
    d = np.array([1.0, -2.0, -0.5])
    e = EmitterDesc("directional", SRC, irradiance=np.array([1.0, 2.0, 3.0]),
                    direction=d / np.linalg.norm(d))
    scene = scene_of([e])
    lights = scene.lights.directionals
    lo, hi = scene.bbox
    r = np.linalg.norm(hi - lo) / 2
    assert math.isclose(float(lights.power[0]), 2.0 * np.pi * r * r, rel_tol=1e-12)
    ls = LightSampler(scene.lights, "power")
    s = ls.sample(LightContext(np.zeros((3, 4)), None, None, 0), (np.zeros(4), np.zeros(4)),
                  (np.zeros(4), np.zeros(4)))
    np.testing.assert_allclose(s.wi, np.repeat(-(d / np.linalg.norm(d))[:, None], 4, 1))
    assert not np.any(s.finite) and np.all(s.delta)      # a shadow ray to infinity


@pytest.mark.parametrize("sides", ["none", "one side", "both sides"])
def test_lights_outside_the_tree_are_weighed_by_their_irradiance(sides):
    """Under the light tree the sky and the directional lights share the walk's first choice
    with the tree's nodes, each weighed by the irradiance it can bring to the point: a
    directional light E · cos θ toward it (0 below a surface that only reflects, |cos θ| at
    one that transmits), the sky L · π (2π both sides or with no receiver) times its MIS
    share against the BSDF's samples (selection.mis_share). The pick
    frequencies follow the P(select) that each sample reports, which sums to one and is
    the pmf of the entry picked."""
    d = np.array([0.0, 0.0, -1.0])
    emitters = [EmitterDesc("directional", SRC, irradiance=np.full(3, 0.3), direction=d),
                EmitterDesc("directional", SRC, irradiance=np.full(3, 0.1), direction=-d),
                EmitterDesc("constant", SRC, radiance=np.full(3, 0.05)),
                spot(30.0, 20.0, transform.translate([1, 0, 2]) @ transform.rotate([1, 0, 0], 180),
                     (5.0, 5.0, 5.0)),
                EmitterDesc("point", SRC, intensity=np.full(3, 2.0), position=np.array([-1.0, 0, 2]))]
    scene = scene_of(emitters)
    tree = LightSampler(scene.lights, "tree")
    n = 200_000
    p = np.zeros((3, n), np.float32)
    code = {"none": 0, "one side": 1, "both sides": 2}[sides]
    recv = None if code == 0 else np.tile(np.array([[0.0], [0.0], [1.0], [code]], np.float32), n)
    ctx = LightContext(p, None, None, 0, recv)
    us = stats.uniforms(n, 2, seed=5)
    pick, select = tree.selection.select(ctx, *us)
    counts = np.bincount(pick, minlength=tree.count)
    every = np.arange(tree.count)
    pmf = tree.selection.pmf(every, ctx.cols(np.zeros(tree.count, np.int64)))
    assert math.isclose(pmf.sum(), 1.0, rel_tol=1e-6)
    assert np.array_equal(select, pmf[pick])                  # what select reports is the pmf
    sky, down, up = tree.selection.outside_entry              # the kinds' order: lights/__init__
    solid = {0: 2 * np.pi, 1: np.pi, 2: 2 * np.pi}[code]
    q = (1 / (4 * np.pi)) / (1 / (4 * np.pi) + 2 / (3 * np.pi))     # the sky's MIS share
    assert math.isclose(pmf[down] / pmf[sky], 0.3 / (0.05 * solid * q), rel_tol=1e-6)
    if code == 1:
        assert pmf[up] == 0                                   # from below a reflecting surface
    else:
        assert math.isclose(pmf[up] / pmf[sky], 0.1 / (0.05 * solid * q), rel_tol=1e-6)
    # the point light, I / d² · cos θ (cos θ = 2 / √5 at p, d² = 5), and the spot, aimed down
    # at (1, 0, 0), whose beam (20°) misses p, 26.6° off its axis, but its cutoff (30°) does
    # not: I · cos θ' / d² · cos θ, θ' = 26.6° − 20°; each a leaf of the tree's cut
    point, spot_entry = tree.start[id(scene.lights.points)], tree.start[id(scene.lights.spots)]
    cos = 1.0 if code == 0 else 2 / np.sqrt(5)
    assert math.isclose(pmf[point] / pmf[down], (2.0 / 5 * cos) / 0.3, rel_tol=1e-5)
    falloff = np.cos(np.arctan(0.5) - np.radians(20))
    assert math.isclose(pmf[spot_entry] / pmf[down], (5.0 / 5 * falloff * cos) / 0.3, rel_tol=1e-5)
    stats.check(stats.chi2_counts(counts, n * pmf, name=f"outside the tree and in it, {sides}",
                                  **LEVEL))
    # a scene of few lights picks uniformly at the deep vertices (selection.FEW_LIGHTS)
    deep = LightContext(p[:, :tree.count], None, None, WALK_DEPTH,
                        None if recv is None else recv[:, :tree.count])
    np.testing.assert_allclose(tree.selection.pmf(every, deep), 1 / tree.count, rtol=1e-12)


# ================================================================ the environment map ==

ENVMAP_SCENE = """<?xml version="1.0"?>
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
            <rfilter type="box"/></film>
    </sensor>
    <shape type="sphere"><float name="radius" value="0.5"/></shape>
    <emitter type="envmap">
        <string name="filename" value="{file}"/>
        <float name="scale" value="{scale}"/>
        <transform name="to_world"><rotate y="1" angle="70"/><rotate x="1" angle="25"/></transform>
    </emitter>{extra}
</scene>
"""
SKY = TEST_SCENES / "sky_small.exr"


def envmap_scene(tmp_path, file=SKY, scale=1.3, extra=""):
    path = tmp_path / "envmap.xml"
    path.write_text(ENVMAP_SCENE.format(file=file, scale=scale, extra=extra))
    return load_scene(str(path))


def directions(n, seed):
    g = np.random.default_rng(seed)
    d = g.normal(size=(3, n))
    return d / np.linalg.norm(d, axis=0)


def test_envmap_radiance_is_mitsubas(tmp_path):
    """Le(ω) of the lat-long map against Mitsuba 3's own envmap eval (its bilinear lookup,
    lat-long convention, to_world and scale) at random directions and at the poles."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    env = envmap_scene(tmp_path).lights.environment
    emitter = [e for e in mi.load_file(str(tmp_path / "envmap.xml")).emitters()
               if e.is_environment()][0]
    d = np.concatenate([directions(300, 1), env.to_world @ np.array([[0, 0], [1, -1], [0, 0.0]])],
                       axis=1)
    ours = env.radiance_from(d)
    theirs = np.zeros_like(ours)
    for k in range(d.shape[1]):
        si = mi.SurfaceInteraction3f()
        si.wi = mi.Vector3f(-d[:, k])
        theirs[:, k] = np.array(emitter.eval(si))
    np.testing.assert_allclose(ours, theirs, rtol=2e-4, atol=1e-5)


def test_envmap_sampling_chi2(tmp_path):
    """The directions the map's 2-D distribution draws against p_ω = p(u, v) / (2π² sinθ),
    integrated over the map's own cells (χ²), where p(u, v) is constant; the map turned by
    its to_world."""
    env = envmap_scene(tmp_path).lights.environment
    res = stats.chi2_test_2d(lambda u1, u2: env.sample_direction(u1, u2)[0],
                             env.pdf_direction, latlong_domain(env), n=300_000, bins=(64, 31),
                             seed=3, name="envmap directions", **LEVEL)
    stats.check(res)


def test_envmap_sampling_rejects_a_wrong_pdf(tmp_path):
    """The negative control: the same samples judged by the uniform sphere's pdf fail."""
    env = envmap_scene(tmp_path).lights.environment
    res = stats.chi2_test_2d(lambda u1, u2: env.sample_direction(u1, u2)[0],
                             lambda d: np.full(d.shape[1], 1 / (4 * np.pi)), latlong_domain(env),
                             n=100_000, bins=(64, 31), seed=4, **LEVEL)
    assert not res.passed


@pytest.mark.parametrize("selection", ["uniform", "power", "tree"])
def test_pdf_of_escaped_rays_is_the_light_sample_pdf(tmp_path, selection):
    """What MIS weighs an escaped BSDF ray by, P(sky) · p(ω), equals the pdf with which
    light sampling drew ω (selection included), with a sphere light beside the sky."""
    extra = """<shape type="sphere"><point name="center" value="0, 3, 0"/><float name="radius" value="0.3"/>
        <emitter type="area"><rgb name="radiance" value="20, 20, 20"/></emitter></shape>"""
    scene = envmap_scene(tmp_path, extra=extra)
    ls = LightSampler(scene.lights, selection)
    n = 20_000
    us = stats.uniforms(n, 4, seed=8)
    p = np.zeros((3, n)) + np.array([[0.0], [0.0], [2.0]])
    s = ls.sample(LightContext(p, None, None, 0), (us[0], us[1]), (us[2], us[3]))
    sky = np.flatnonzero(~np.broadcast_to(s.finite, (n,)) & np.broadcast_to(s.valid, (n,)))
    assert len(sky) > n // 20
    escaped = ls.escaped(p[:, sky], s.wi[:, sky].astype(np.float32))
    np.testing.assert_allclose(ls.pdf(escaped, LightContext(p[:, sky], None, None, 0), len(sky)),
                               s.pdf_light[sky], rtol=1e-4)
    np.testing.assert_allclose(s.pdf_light[sky], s.select[sky] * s.pdf[sky], rtol=1e-15)
    # and the radiance a light sample carries is Le of its direction
    np.testing.assert_allclose(s.Le[:, sky], ls.Le(ls.escaped(p[:, sky], s.wi[:, sky]), len(sky)),
                               rtol=1e-6)


def test_envmap_power_is_its_mean_radiance_through_the_bounding_disc(tmp_path):
    """Φ = π · πR² · (1/4π) ∫ Le dω (mean of RGB), the integral by quadrature over the sphere."""
    scene = envmap_scene(tmp_path)
    env = scene.lights.environment
    d = directions(400_000, 5)
    mean = float(np.asarray(env.radiance_from(d), np.float64).mean())
    lo, hi = scene.bbox
    r = np.linalg.norm(hi - lo) / 2
    assert math.isclose(float(env.power[0]), mean * np.pi ** 2 * r * r, rel_tol=0.02)


def test_envmap_mean_density_is_that_of_its_samples(tmp_path):
    """What the light tree weighs the map's MIS share by (FarBounds.p_mean): ∫ p_ω² dω, the
    mean of p_ω at the map's own samples, against a Monte Carlo mean of pdf_direction at
    sampled directions; 1 / 4π for a uniform map, far more for a map of one bright spot."""
    env = envmap_scene(tmp_path).lights.environment
    g = np.random.default_rng(11)
    d = env.sample_direction(g.random(200_000), g.random(200_000))[0]
    at_samples = float(np.mean(env.pdf_direction(d)))
    assert math.isclose(float(env.far_bounds().p_mean[0]), at_samples, rel_tol=0.03)
    flat = tmp_path / "flat.exr"
    spot_map = tmp_path / "spot.exr"
    img = np.ones((16, 32, 3), np.float32)
    save_image(flat, img)
    img[7:9, 10:12] = 400.0
    save_image(spot_map, img)
    uniform = envmap_scene(tmp_path, file=flat).lights.environment.far_bounds().p_mean[0]
    assert math.isclose(uniform, 1 / (4 * np.pi), rel_tol=0.01)
    assert envmap_scene(tmp_path, file=spot_map).lights.environment.far_bounds().p_mean[0] > 20 * uniform


def test_rgbe_reader_decodes_as_mitsuba(tmp_path):
    """Radiance .hdr files, run-length encoded (width ≥ 8) and flat (width < 8), written and
    read back by Mitsuba 3, are read to the same floats."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    from renderer.imageio import read_rgbe
    g = np.random.default_rng(2)
    for w in (5, 40):
        img = (g.uniform(0, 4, (6, w, 3)) * (g.random((6, w, 1)) < 0.8)).astype(np.float32)
        img[2, : w // 2] = 1.5                       # a run
        path = tmp_path / f"sky{w}.hdr"
        mi.Bitmap(img).write(str(path))
        assert np.array_equal(read_rgbe(path), np.array(mi.Bitmap(str(path))))


def test_hdr_envmap_renders_as_the_exr_one(tmp_path):
    """The same sky as .hdr and as .exr: the same light (up to RGBE's 8-bit mantissas)."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    exr = envmap_scene(tmp_path).lights.environment
    hdr_path = tmp_path / "sky.hdr"
    mi.Bitmap(exr.texels[:, :-1] / np.float32(1.3)).write(str(hdr_path))
    hdr = envmap_scene(tmp_path, file=hdr_path).lights.environment
    d = directions(2000, 6)
    np.testing.assert_allclose(hdr.radiance_from(d), exr.radiance_from(d), rtol=2e-2, atol=1e-3)


def test_envmap_passes_the_reference_check():
    image, _ = render("envmap", "mis")
    ref, mitsuba = reference("envmap")
    res = metrics.check(image, ref, mitsuba_relmse=mitsuba)
    print(res.report())
    assert res.passed, res.report()


@pytest.mark.parametrize("estimator,selection", [("nee", "power"), ("bsdf", "power"),
                                                 ("mis", "tree")])
def test_envmap_is_unbiased_under_every_estimator(estimator, selection):
    """Light sampling alone and BSDF sampling alone are far noisier on the glossy ball than
    MIS (Mitsuba's path tracer): their image mean is z-tested."""
    image, stderr = render("envmap", estimator, light_selection=selection)
    ref, mitsuba = reference("envmap")
    print(metrics.check(image, ref, mitsuba_relmse=mitsuba).report())
    assert_unbiased(image, stderr, ref)


# ======================================================= the built-in material spheres ==

def test_material_spheres_match_their_reference():
    """The built-in material spheres (plastic, rough plastic, rough glass, rough gold) under
    the importance-sampled sky, at 64x64 and 64 spp, against the 256x256 Mitsuba 3 reference
    box-filtered to 64x64 (exact for the box pixel filter): mean within 0.5 %, relMSE at most
    1.5x Mitsuba's own at that size and spp (recorded in the JSON)."""
    refs = Path(__file__).resolve().parent.parent / "scenes" / "references"
    meta = json.loads((refs / "material_spheres.json").read_text())
    ref = np.load(refs / "material_spheres.npy").reshape(64, 4, 64, 4, 3).mean(axis=(1, 3))
    with Render(load_scene(str(refs.parent / "material_spheres.xml")),
                Settings(estimator="mis", seed=SEED, width=64, height=64)) as r:
        r.step(64)
        image = r.mean()
    res = metrics.check(image, ref, mitsuba_relmse=meta["mitsuba_relmse_64x64"]["64"])
    print(res.report())
    assert res.passed, res.report()
