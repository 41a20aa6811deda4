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
from renderer.lights import LightSampler
from renderer.scene import transform
from renderer.scene.compile import Scene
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
N_TESTS = 10                   # Bonferroni over the statistical tests of this module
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
    f = lights.falloff(np.zeros(len(theta), np.int64), local)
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
    s = ls.sample(p, (np.zeros(7), np.zeros(7)), (np.zeros(7), np.zeros(7)))
    r2 = x * x + 9
    theta = np.arctan2(x, 3)
    c, b = math.radians(30), math.radians(10)
    fall = np.where(theta <= b, 1, np.where(theta < c, (c - theta) / (c - b), 0))
    np.testing.assert_allclose(s.Le, np.array([[1.0], [2.0], [3.0]]) * fall / r2, rtol=1e-6)
    assert np.array_equal(np.asarray(s.valid), fall > 0)
    assert np.all(s.delta) and np.all(s.pdf == 1)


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
    s = ls.sample(np.zeros((3, 4)), (np.zeros(4), np.zeros(4)), (np.zeros(4), np.zeros(4)))
    np.testing.assert_allclose(s.wi, np.repeat(-(d / np.linalg.norm(d))[:, None], 4, 1))
    assert not np.any(s.finite) and np.all(s.delta)      # a shadow ray to infinity


def test_lights_outside_the_tree_keep_their_power_share():
    """Under the light tree the sky and the directional lights are picked first, each with
    its share of the power; the tree gets the rest. The pick frequencies follow the
    P(select) that each sample reports."""
    d = np.array([0.0, 0.0, -1.0])
    emitters = [EmitterDesc("directional", SRC, irradiance=np.full(3, 0.3), direction=d),
                EmitterDesc("directional", SRC, irradiance=np.full(3, 0.1), direction=-d),
                EmitterDesc("constant", SRC, radiance=np.full(3, 0.05)),
                spot(30.0, 20.0, transform.translate([1, 0, 2]) @ transform.rotate([1, 0, 0], 180),
                     (5.0, 5.0, 5.0)),
                EmitterDesc("point", SRC, intensity=np.full(3, 2.0), position=np.array([-1.0, 0, 2]))]
    scene = scene_of(emitters)
    tree, power = LightSampler(scene.lights, "tree"), LightSampler(scene.lights, "power")
    n = 200_000
    p = np.zeros((3, n), np.float32)
    us = stats.uniforms(n, 2, seed=5)
    pick, select = tree.select(p, us)
    counts = np.bincount(pick, minlength=tree.count)
    pmf = np.zeros(tree.count)
    pmf[pick] = select                                   # each entry's P(select | p)
    assert math.isclose(pmf.sum(), 1.0, rel_tol=1e-6)
    far = tree.outside_entry
    np.testing.assert_allclose(pmf[far], power.table.pmf[far], rtol=1e-12)
    stats.check(stats.chi2_counts(counts, n * pmf, name="outside the tree and in it", **LEVEL))
