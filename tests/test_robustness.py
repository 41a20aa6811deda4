"""Numerical robustness: scale- and translation-invariance, and random scenes stay finite."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings as hsettings

from renderer import Render, Settings
from renderer.scene.loader import load_description
from renderer.scene.compile import Scene

from common import REFERENCES, SCENES
from scenegen import random_scenes, transformed

SPP = 32


def image_mean_z(r, ref):
    keep = ref.max(-1) <= 1
    img, se = r.mean(), r.stderr()
    n = keep.sum()
    diff = img[keep].mean(0).astype(np.float64) - ref[keep].mean(0)
    sem = np.sqrt((se[keep].astype(np.float64) ** 2).sum(0)) / n
    return diff / ref[keep].mean(0), diff / sem


@pytest.mark.parametrize("scale,offset", [(1e-3, (0, 0, 0)), (1e3, (0, 0, 0)),
                                          (1.0, (1000, 2000, -1500))])
def test_cornell_box_is_invariant_under_scale_and_translation(scale, offset):
    """The scaled (1e-3, 1e3) and moved Cornell boxes render the reference image: the ray
    offsets scale with the coordinates, so there are no leaks and no self-shadowing."""
    desc = transformed(load_description(SCENES / "cbox.xml"), scale, offset)
    r = Render(Scene(desc), Settings(estimator="nee", seed=3))
    r.step(SPP)
    ref = np.load(REFERENCES / "cbox.npy")
    rel, z = image_mean_z(r, ref)
    assert np.all(np.abs(rel) < 0.005), f"image mean off by {100 * rel} %"
    assert np.all(np.abs(z) < 4), z
    # and pixel by pixel: a leak or self-shadowing at contact edges adds error that the
    # untransformed box (same seed, same spp) does not have
    assert rel_mse(r.mean(), ref) < 1.25 * untransformed_rel_mse(), rel_mse(r.mean(), ref)


def rel_mse(x, r):
    return float(np.mean((x.astype(np.float64) - r) ** 2 / (r * r + 1e-2)))


_base = {}


def untransformed_rel_mse():
    if not _base:
        r = Render(Scene(load_description(SCENES / "cbox.xml")), Settings(estimator="nee", seed=3))
        r.step(SPP)
        _base["e"] = rel_mse(r.mean(), np.load(REFERENCES / "cbox.npy"))
    return _base["e"]


@hsettings(max_examples=60, deadline=None, derandomize=True,
           suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(random_scenes())
def test_random_scenes_render_finite_non_negative_images(desc):
    scene = Scene(desc)
    for estimator in ("bsdf", "nee", "mis"):
        r = Render(scene, Settings(estimator=estimator, seed=1, threads=1))
        r.step(2)
        for image in (r.mean(), r.variance(), r.stderr()):
            assert np.isfinite(image).all()
            assert (image >= 0).all()
        r.close()


@pytest.mark.slow
@hsettings(max_examples=1000, deadline=None,
           suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(random_scenes())
def test_random_scenes_nightly(desc):
    test_random_scenes_render_finite_non_negative_images.hypothesis.inner_test(desc)
