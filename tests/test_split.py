"""Sample counts per strategy (settings light_samples and bsdf_samples, integrator.py): the
path tracer is unbiased at every split, and Mitsuba's direct integrator, which takes the
scene's emitter_samples and bsdf_samples, matches Mitsuba 3 at every count.

The path tracer renders the Veach plates at 96 × 64 against the Mitsuba 3 reference of
the plates averaged over 4 × 4 pixels (a box-filtered pixel is the mean of the pixels it
covers at 4× the resolution), the direct integrator scenes/tests/direct_plates.xml (the
plates with a point light and a mirror ball) against Mitsuba 3's render of the same file
at the same counts (at (3, 1) with the point light off: Mitsuba 3's direct integrator adds
every sample of a delta light in full, weight 1 instead of 1/emitter_samples, so that its
point light is emitter_samples times too bright; PathLab's (3, 1) with the point light is
tested against Mitsuba's (1, 3), the same expected image). Each is a z-test with the film's own standard error, the reference's
in quadrature: of the image mean (|z| < 4) and of the means of 4 × 4 blocks of the image
(|z| < 4.5 over 48 values), both over the pixels of the masked mean (the emitters seen
directly left out). Plain BSDF sampling (0 light samples) of the plates' smallest
light has too heavy a tail for its standard error at 64 spp to be trusted block by block:
its image mean is tested, its blocks are not. Mitsuba's relMSE at 64 spp (with the
reference) is the bar for the direct integrator: PathLab at most 1.5× it, at Mitsuba's
choices (power heuristic, uniform light selection).
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from renderer import Render, Settings, load_scene, metrics

from common import REFERENCES, SCENES, builtin_scene

SPP = 64
SEED = 7
TEST_SCENES = SCENES / "tests"
DIRECT = TEST_SCENES / "direct_plates.xml"
#: the counts Mitsuba's references of direct_plates were rendered at, and the point light's
#: intensity (None: the scene's)
DIRECT_SPLITS = [((1, 3), None), ((3, 1), "0"), ((0, 1), None), ((1, 0), None)]


def block_z(image, stderr, reference, reference_stderr, blocks=(4, 4)):
    """z of the means of blocks × blocks of the image against the reference's, over the
    pixels of the masked mean (metrics.mean_mask: the emitters seen directly left out, whose
    pixels a tiny light covers a sliver of, a hit in hundreds of samples)."""
    by, bx = blocks
    H, W, _ = image.shape
    keep = metrics.mean_mask(reference)[..., None].astype(np.float64)

    def total(a):
        return (np.asarray(a, np.float64) * keep).reshape(by, H // by, bx, W // bx, 3).sum((1, 3))

    def var(s):
        s = np.asarray(s, np.float64)
        return total(s * s)

    return (total(image) - total(reference)) / np.sqrt(var(stderr) + var(reference_stderr))


def downsampled(a, k=4):
    a = np.asarray(a, np.float64)
    H, W, C = a.shape
    return a.reshape(H // k, k, W // k, k, C).mean((1, 3))


def downsampled_stderr(s, k=4):
    s = np.asarray(s, np.float64)
    H, W, C = s.shape
    return np.sqrt((s * s).reshape(H // k, k, W // k, k, C).sum((1, 3))) / (k * k)


@pytest.fixture(scope="module")
def plates():
    ref = np.load(REFERENCES / "veach_mis.npy")
    ref_err = np.load(REFERENCES / "veach_mis.stderr.npy")
    return builtin_scene("veach_mis"), downsampled(ref), downsampled_stderr(ref_err)


@pytest.mark.parametrize("split", [(1, 3), (3, 1), (4, 4), (0, 1), (1, 0)])
def test_the_path_tracer_is_unbiased_at_every_split(plates, split):
    scene, ref, ref_err = plates
    n_l, n_b = split
    with Render(scene, Settings(seed=SEED, light_samples=n_l, bsdf_samples=n_b, width=96,
                                height=64, light_selection="uniform")) as r:
        r.step(SPP)
        image, stderr = r.mean(), r.stderr()
    z = metrics.bias_z(image, stderr, ref, ref_err)
    print(split, "relMSE", metrics.relmse(image, ref), "z", z)
    assert np.all(np.abs(z) < 4), f"image mean off by {100 * metrics.mean_difference(image, ref)} % (z = {z})"
    if n_l:
        zb = block_z(image, stderr, ref, ref_err)
        assert np.abs(zb).max() < 4.5, f"block z up to {np.abs(zb).max():.2f}"


def test_the_splits_take_what_they_say(plates):
    """(1, 0) is NEE and (0, 1) plain path tracing, sample for sample; more samples of a
    strategy cost its rays: n_l shadow rays per vertex, n_b − 1 more extension rays from
    each first vertex."""
    scene, _, _ = plates

    def run(**kw):
        with Render(scene, Settings(seed=SEED, width=48, height=32, **kw)) as r:
            r.step(2)
            return r.mean(), r.counters.to_dict()["rays"]

    np.testing.assert_array_equal(run(light_samples=1, bsdf_samples=0)[0], run(estimator="nee")[0])
    np.testing.assert_array_equal(run(light_samples=0, bsdf_samples=1)[0], run(estimator="bsdf")[0])
    _, one = run()
    _, more = run(light_samples=3, bsdf_samples=4, russian_roulette=False, max_depth=2)
    _, base = run(russian_roulette=False, max_depth=2)
    assert more["camera"] == base["camera"] == one["camera"]
    assert more["shadow"] > 2.5 * base["shadow"]
    # every first vertex sends 3 more BSDF rays (fewer where the BSDF sample is 0)
    assert base["extension"] < more["extension"] <= 4 * base["extension"]


# -- Mitsuba's direct integrator -------------------------------------------------------------
def direct_scene(n_l, n_b, point=None):
    return load_scene(str(DIRECT), {"emitter_samples": str(n_l), "bsdf_samples": str(n_b),
                                    **({} if point is None else {"point": point})})


def direct_reference(n_l, n_b):
    name = f"direct_plates_{n_l}_{n_b}"
    meta = json.loads((TEST_SCENES / "references" / f"{name}.json").read_text())
    return (np.load(TEST_SCENES / "references" / f"{name}.npy"),
            np.load(TEST_SCENES / "references" / f"{name}.stderr.npy"), meta["mitsuba_relmse"][str(SPP)])


@pytest.mark.parametrize("split, point", DIRECT_SPLITS)
def test_the_direct_integrator_matches_mitsuba_at_every_count(split, point):
    ref, ref_err, mitsuba = direct_reference(*split)
    with Render(direct_scene(*split, point), Settings(seed=SEED, heuristic="power",
                                               light_selection="uniform")) as r:
        r.step(SPP)
        image, stderr = r.mean(), r.stderr()
    res = metrics.check(image, ref, mitsuba_relmse=mitsuba)
    print(split, res.report())
    z = metrics.bias_z(image, stderr, ref, ref_err)
    assert np.all(np.abs(z) < 4), f"image mean off by {100 * res.mean_difference} % (z = {z})"
    if split[0]:
        zb = block_z(image, stderr, ref, ref_err)
        assert np.abs(zb).max() < 4.5, f"block z up to {np.abs(zb).max():.2f}"
    assert res.ratio <= metrics.RATIO_TOLERANCE, res.report()


def test_a_strategy_without_samples_leaves_black_what_only_it_reaches():
    """Mitsuba's image: the point light's light is there only with light samples, the
    mirror ball's reflections only with BSDF samples; the references at (1, 0) and (0, 1)
    differ there (and the matches above are PathLab's at those counts)."""
    light_only, _, _ = direct_reference(1, 0)
    bsdf_only, _, _ = direct_reference(0, 1)
    assert np.abs(metrics.mean_difference(light_only, bsdf_only)).max() > 0.02


def test_settings_override_the_scenes_counts():
    """Settings(light_samples=3, bsdf_samples=1) on the scene's (1, 1), point light on: the
    image of every split that samples both strategies, Mitsuba's (1, 3)."""
    ref, ref_err, _ = direct_reference(1, 3)
    with Render(direct_scene(1, 1), Settings(seed=SEED + 1, light_samples=3, bsdf_samples=1,
                                             light_selection="uniform")) as r:
        r.step(32)
        image, stderr = r.mean(), r.stderr()
    z = metrics.bias_z(image, stderr, ref, ref_err)
    assert np.all(np.abs(z) < 4), z
