"""The samplers in renders: images as deterministic as the independent sampler's, unbiased
against the references with every estimator, and better where they should be.

Stratified and Sobol samples are not independent across a pixel's passes, so a film's own
standard error (from the spread of its samples, as for independent ones) does not measure
their error. The bias tests therefore use independent replications: R renders with
different seeds (each seed scrambles every pixel anew), whose per-pixel spread is the error
of their mean (randomised quasi-Monte Carlo); the z-test of the image mean against the
reference is then metrics.bias_z with that standard error.
"""
from __future__ import annotations

import numpy as np
import pytest

from pathlab.bench import slope
from renderer import Render, Settings, load_scene, metrics
from renderer.samplers import SAMPLERS

from common import REFERENCES, SCENES, builtin_scene
from test_closed_forms import images, room
from test_filters import SPP as FILTER_SPP, edges_check, edges_scene

QMC = ("stratified", "sobol")


# -- deterministic -----------------------------------------------------------------------
@pytest.mark.parametrize("sampler", QMC)
def test_deterministic_however_the_passes_are_grouped_chunked_and_threaded(sampler):
    sc = room()
    a = images(sc, [8], sampler=sampler)
    assert a[2] == 8 and np.isfinite(a[0]).all() and a[0].max() > 0
    for steps, kw in (([1] * 8, {}), ([3, 5], {}), ([2, 6], dict(threads=1)),
                      ([8], dict(threads=2, wave_size=256)), ([5, 3], dict(threads=1, wave_size=1000))):
        b = images(sc, steps, sampler=sampler, **kw)
        assert np.array_equal(a[0], b[0]), (steps, kw, np.abs(a[0] - b[0]).max())
        assert np.array_equal(a[1], b[1]), (steps, kw)
    assert not np.array_equal(a[0], images(sc, [8], sampler=sampler, seed=13)[0])
    assert not np.array_equal(a[0], images(sc, [8], sampler="independent")[0])


@pytest.mark.parametrize("sampler", QMC)
def test_a_gaussian_film_splats_where_the_sampler_put_the_ray(sampler):
    """The gaussian filter's splat takes the pixel jitter from the same sampler as the
    camera ray (render.py): the image is the same however the passes are chunked."""
    sc = load_scene(SCENES / "tests" / "filter_edges.xml")
    a = images(sc, [6], sampler=sampler, width=20, height=16)
    for steps, kw in (([1, 5], dict(threads=1)), ([6], dict(threads=2, wave_size=256))):
        b = images(sc, steps, sampler=sampler, width=20, height=16, **kw)
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]), (steps, kw)


def test_a_gaussian_film_with_sobol_samples_matches_mitsuba():
    """The test of tests/test_filters.py (relMSE at most 1.5× Mitsuba's at 64 spp, where a
    splat at the wrong place blurs the edges and fails) with Sobol samples."""
    with Render(edges_scene(rfilter="gaussian"), Settings(estimator="mis", light_selection="uniform",
                                                           seed=7, sampler="sobol")) as r:
        r.step(FILTER_SPP)
        assert edges_check(r.mean()).passed


@pytest.mark.parametrize("plugin,sampler", [("independent", "independent"), ("stratified", "stratified"),
                                            ("multijitter", "stratified"), ("orthogonal", "stratified"),
                                            ("ldsampler", "sobol")])
def test_the_scene_files_sampler_where_the_setting_is_none(tmp_path, plugin, sampler):
    """Settings(sampler=None) follows the scene's <sampler>, Mitsuba's plugin mapped onto
    PathLab's sampler (renderer.samplers.MITSUBA_SAMPLERS); a sampler named in the settings
    overrides it."""
    xml = (SCENES / "cbox.xml").read_text()
    assert xml.count('<sampler type="independent">') == 1
    path = tmp_path / "cbox.xml"
    path.write_text(xml.replace('<sampler type="independent">', f'<sampler type="{plugin}">'))
    sc = load_scene(path)
    assert sc.sensor.sampler.type == plugin
    assert Settings(sampler=None).resolved(sc).sampler == sampler
    assert Settings(sampler="independent").resolved(sc).sampler == "independent"
    if plugin == "ldsampler":           # the render itself: the scene's sampler, bit for bit
        a = images(sc, [3], sampler=None, width=12, height=8)
        b = images(sc, [3], sampler="sobol", width=12, height=8)
        assert np.array_equal(a[0], b[0])
        assert not np.array_equal(a[0], images(sc, [3], sampler="independent", width=12, height=8)[0])


# -- unbiased ------------------------------------------------------------------------------
def downsample(a, k):
    h, w = a.shape[0] // k, a.shape[1] // k
    return a.reshape(h, k, w, k, -1).mean(axis=(1, 3))


def reference(name, scale):
    """The reference box-filtered to 1/scale of its resolution, and its standard error."""
    ref = np.load(REFERENCES / f"{name}.npy")
    se = REFERENCES / f"{name}.stderr.npy"
    return downsample(ref, scale), (np.sqrt(downsample(np.load(se) ** 2, scale)) / scale if se.exists() else None)


def replicated(scene, ref, replications, spp, **settings):
    """The mean of `replications` renders of `spp` passes (seeds 1, 2, ...) and its standard
    error from their spread."""
    h, w = ref.shape[:2]
    runs = []
    for seed in range(1, replications + 1):
        with Render(scene, Settings(seed=seed, width=w, height=h, threads=1, **settings)) as r:
            r.step(spp)
            runs.append(r.mean())
    runs = np.stack(runs)
    return runs.mean(0), runs.std(0, ddof=1) / np.sqrt(replications)


def bias_z(scene_name, scale, replications, spp, **settings):
    ref, ref_se = reference(scene_name, scale)
    mean, se = replicated(builtin_scene(scene_name), ref, replications, spp, **settings)
    z = metrics.bias_z(mean, se, ref, ref_se)
    print(f"{scene_name} {settings}: z = {np.round(z, 2)}, mean off by "
          f"{np.round(100 * metrics.mean_difference(mean, ref), 3)} %")
    return z


CASES = [(s, e, q) for s in ("cbox", "veach_mis") for e in ("bsdf", "nee", "mis") for q in SAMPLERS]
#: quick: a quarter of the resolution, 6 × 8 spp; the heavy-tailed estimators of the Veach
#: plates (bsdf, nee: rare bright samples, whose few replications underestimate the spread)
#: and the independent sampler (tests/test_references.py has it) in the slow profile, at half
#: the resolution and 8 × 32 spp
QUICK = {(s, e, q) for s, e, q in CASES if q != "independent" and (s, e) != ("veach_mis", "bsdf")
         and (s, e) != ("veach_mis", "nee")}


@pytest.mark.parametrize("scene_name,estimator,sampler",
                         [c if c in QUICK else pytest.param(*c, marks=pytest.mark.slow) for c in CASES])
def test_every_sampler_is_unbiased(scene_name, estimator, sampler):
    """z of the image mean against the reference from independent replications: |z| < 4 in
    every channel (as tests/test_references.py asks)."""
    scale, replications, spp = (4, 6, 8) if (scene_name, estimator, sampler) in QUICK else (2, 8, 32)
    z = bias_z(scene_name, scale, replications, spp, estimator=estimator, sampler=sampler)
    assert np.all(np.abs(z) < 4), z


def test_a_biased_estimator_is_caught_the_same_way():
    """The negative control: a mistake that loses energy fails the same z-test."""
    z = bias_z("cbox", 4, 6, 8, estimator="mis", sampler="sobol", mistake="rr-no-compensation")
    assert np.any(np.abs(z) > 8), z


# -- better where they should be ----------------------------------------------------------
def test_stratified_and_sobol_beat_independent_on_the_cornell_box():
    """relMSE at 64 spp (a quarter of the resolution, MIS): Sobol and stratified below
    independent, and the error of Sobol falls faster than 1/N."""
    ref, _ = reference("cbox", 4)
    h, w = ref.shape[:2]
    err, slopes = {}, {}
    for sampler in SAMPLERS:
        with Render(builtin_scene("cbox"), Settings(seed=1, width=w, height=h, threads=1,
                                                    sampler=sampler)) as r:
            e = []
            for n in (4, 16, 64):
                r.step(n - r.spp)
                e.append(metrics.relmse(r.mean(), ref))
        err[sampler], slopes[sampler] = e[-1], np.polyfit(np.log([4, 16, 64]), np.log(e), 1)[0]
    print(err, slopes)
    assert err["sobol"] < 0.8 * err["independent"] and err["stratified"] < 0.9 * err["independent"], err
    assert slopes["sobol"] < slopes["independent"] - 0.05, slopes


def test_the_convergence_slope():
    spp = [1, 2, 4, 8, 16, 32]
    assert slope(spp, [3.0 / n for n in spp]) == pytest.approx(-1)
    assert slope(spp, [3.0 / n ** 1.5 for n in spp]) == pytest.approx(-1.5)
    assert slope(spp, [1.0 / n for n in spp][:3]) is None          # too few points
    assert slope([1, 2, 2, 3], [1, 0.5, 0.5, 0.3]) is None          # less than a factor of 4
