"""The film's reconstruction filters (renderer/filters.py): Mitsuba 3's gaussian, its default.

* χ² tests that the camera's film positions of a pixel follow the normalised, truncated
  filter (an interior pixel, a corner pixel whose filter the film cuts, sample_border), and
  negative controls: the uniform jitter, and the untruncated filter at the corner.
* The loader: no <rfilter> is Mitsuba's gaussian (stddev 0.5), stddev is read and checked.
* scenes/tests/filter_edges.xml (no <rfilter>; thin bars, a disk, a ball) against its
  converged Mitsuba 3 reference; the box filter fails the same test.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from renderer import Render, Settings, metrics
from renderer.camera import Camera
from renderer.errors import SceneError
from renderer.filters import BoxFilter, GaussianFilter, make_filter
from renderer.scene import Scene
from renderer.scene.loader import load_description

try:
    from . import stats
except ImportError:            # tests/ is not a package: pytest puts it on sys.path
    import stats

ALPHA = 0.01
N_TESTS = 10
LEVEL = dict(alpha=ALPHA, n_tests=N_TESTS)
SCENE_DIR = Path(__file__).resolve().parent.parent / "scenes" / "tests"
SIZE = 24                                   # the film of the χ² tests, SIZE x SIZE pixels


def film_domain(cx: float, cy: float, radius: float) -> stats.Domain:
    """Film positions (x, y) around a pixel centre, within the filter's radius."""
    def to(p):
        return p[0], p[1], np.ones(np.shape(p[0]), bool)

    def frm(x, y):
        return (x, y), np.ones_like(x)
    return stats.Domain("film", ((cx - radius, cx + radius), (cy - radius, cy + radius)),
                        to, frm, ("x", "y"))


def pixel_sampler(filt, col, row, sample_border=False):
    """The film positions a camera with this filter gives pixel (col, row)."""
    def sample(u1, u2):
        n = len(u1)
        return (filt.positions(np.full(n, col), u1, SIZE, sample_border),
                filt.positions(np.full(n, row), u2, SIZE, sample_border))
    return sample


def pixel_pdf(filt, col, row, sample_border=False):
    """The normalised filter around the pixel's centre, cut to the film."""
    cx, lox, hix = filt.bounds(np.array(col), SIZE, sample_border)
    cy, loy, hiy = filt.bounds(np.array(row), SIZE, sample_border)

    def pdf(p):
        return filt.pdf(p[0] - cx, lox, hix) * filt.pdf(p[1] - cy, loy, hiy)
    return pdf


def chi2_pixel(filt, col, row, sampler=None, sample_border=False, name="", seed=5):
    return stats.chi2_test_2d(sampler or pixel_sampler(filt, col, row, sample_border),
                              pixel_pdf(filt, col, row, sample_border),
                              film_domain(col + 0.5, row + 0.5, filt.radius), n=300_000,
                              bins=(31, 31), seed=seed, name=name, **LEVEL)


# ===================================================================== sampling (χ²) ==

@pytest.mark.parametrize("stddev, seed", [(0.5, 1), (0.3, 2), (1.0, 3)])
def test_interior_pixel_follows_the_filter(stddev, seed):
    filt = GaussianFilter(stddev)
    stats.check(chi2_pixel(filt, 11, 12, name=f"gaussian {stddev} interior pixel", seed=seed))


def test_corner_pixel_follows_the_truncated_filter():
    """Pixel (0, 0): the film cuts its filter at x, y = 0; Mitsuba's hdrfilm then weights it
    by the part of the filter on the film, and so must the samples."""
    filt = GaussianFilter(0.5)
    stats.check(chi2_pixel(filt, 0, 0, name="gaussian corner pixel"))


def test_sample_border_keeps_the_whole_filter():
    filt = GaussianFilter(0.5)
    stats.check(chi2_pixel(filt, 0, SIZE - 1, sample_border=True,
                           name="gaussian corner pixel, sample_border"))


def test_negative_control_uniform_jitter():
    filt = GaussianFilter(0.5)
    r = chi2_pixel(filt, 11, 12, sampler=pixel_sampler(BoxFilter(), 11, 12),
                   name="NEGATIVE CONTROL uniform jitter vs the gaussian")
    stats.check_rejects(r)


def test_negative_control_corner_without_truncation():
    """Samples of the whole filter at the corner pixel (some fall off the film) against
    the cut filter: the test must see the difference."""
    filt = GaussianFilter(0.5)
    r = chi2_pixel(filt, 0, 0, sampler=pixel_sampler(filt, 0, 0, sample_border=True),
                   name="NEGATIVE CONTROL untruncated filter at the corner")
    stats.check_rejects(r)


def test_filter_shape_is_mitsubas_table():
    """The density is Mitsuba's tabulated gaussian: 31 steps of w(k·r/31) over [0, r),
    w(t) = exp(−t²/(2σ²)) − exp(−r²/(2σ²)), normalised; zero from r on."""
    stddev = 0.7
    filt = GaussianFilter(stddev)
    r = 4 * stddev
    w = lambda t: np.exp(-t * t / (2 * stddev ** 2)) - np.exp(-r * r / (2 * stddev ** 2))
    h = r / 31
    k = np.arange(31)
    t = (k + 0.5) * h
    total = 2 * h * w(k * h).sum()
    np.testing.assert_allclose(filt.eval(t), w(k * h) / total, rtol=1e-12)
    np.testing.assert_allclose(filt.eval(-t), w(k * h) / total, rtol=1e-12)
    assert filt.eval(r) == 0 and filt.eval(-r - 1e-9) == 0
    assert filt.cumulative(-r) == 0 and filt.cumulative(r) == pytest.approx(1.0)


def test_positions_stay_on_the_film_and_are_finite():
    u = np.linspace(0, 1, 1001, endpoint=False, dtype=np.float32)
    for stddev in (1e-300, 0.01, 0.5, 100.0):
        filt = GaussianFilter(stddev)
        for col in (0, 5, SIZE - 1):
            x = filt.positions(np.full(u.shape, col), u, SIZE)
            assert np.all(np.isfinite(x)) and np.all((x >= 0) & (x <= SIZE)), stddev


def test_stddev_eighth_is_the_box_filter():
    """Mitsuba treats any filter of radius ½ pixel as the box (is_box_filter)."""
    assert isinstance(make_filter("gaussian", 0.125), BoxFilter)
    assert isinstance(make_filter("gaussian", 0.5), GaussianFilter)
    assert isinstance(make_filter("box", 0.5), BoxFilter)


# ============================================================================ loader ==

def scene_with_film(tmp_path, film_body: str) -> Path:
    path = tmp_path / "scene.xml"
    path.write_text(f"""<scene version="3.0.0"><sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/>
        {film_body}</film></sensor></scene>""")
    return path


def test_no_rfilter_is_mitsubas_gaussian(tmp_path):
    d = load_description(scene_with_film(tmp_path, ""))
    s = d.sensor
    assert (s.rfilter, s.rfilter_stddev, s.sample_border) == ("gaussian", 0.5, False)
    assert not any("rfilter" in w for w in d.warnings)
    assert isinstance(Camera(s).filter, GaussianFilter)


def test_gaussian_stddev_and_sample_border(tmp_path):
    d = load_description(scene_with_film(tmp_path, """<boolean name="sample_border" value="true"/>
        <rfilter type="gaussian"><float name="stddev" value="0.3"/></rfilter>"""))
    s = d.sensor
    assert (s.rfilter, s.rfilter_stddev, s.sample_border) == ("gaussian", 0.3, True)
    cam = Camera(s)
    assert cam.filter.radius == pytest.approx(1.2) and cam.sample_border


def test_box_rfilter(tmp_path):
    s = load_description(scene_with_film(tmp_path, '<rfilter type="box"/>')).sensor
    assert s.rfilter == "box" and isinstance(Camera(s).filter, BoxFilter)


@pytest.mark.parametrize("value, message", [("0", "stddev = 0 is invalid"),
                                            ("-1", "stddev = -1 is invalid"),
                                            ("1000", "stddev = 1000 is invalid")])
def test_bad_stddev_is_a_clear_error(tmp_path, value, message):
    path = scene_with_film(tmp_path, f'<rfilter type="gaussian"><float name="stddev" '
                                     f'value="{value}"/></rfilter>')
    with pytest.raises(SceneError, match=message) as e:
        load_description(path)
    assert "scene.xml:3" in str(e.value)


def test_unsupported_rfilter_names_the_supported_ones(tmp_path):
    with pytest.raises(SceneError, match="supported: box, gaussian"):
        load_description(scene_with_film(tmp_path, '<rfilter type="lanczos"/>'))


# ========================================================== against Mitsuba 3 itself ==

SPP = 256


def render_edges(rfilter: str):
    """scenes/tests/filter_edges.xml at SPP (mis, lights picked uniformly as Mitsuba does),
    with its own filter (the gaussian: it has no <rfilter>) or another one."""
    d = load_description(SCENE_DIR / "filter_edges.xml")
    assert d.sensor.rfilter == "gaussian"
    d.sensor.rfilter = rfilter
    with Render(Scene(d), Settings(estimator="mis", light_selection="uniform", seed=7)) as r:
        r.step(SPP)
        return r.mean(), r.stderr()


def edges_check(image, stderr):
    """The yardstick's mean test (the masked image mean within 0.5 % of Mitsuba's), and
    the error per pixel: relMSE against the reference at most 1.5x what the render's own
    noise and the reference's explain. That second half is where a wrong filter shows: the
    box filter's edges are sharper than the reference's everywhere."""
    ref = np.load(SCENE_DIR / "references" / "filter_edges.npy")
    ref_se = np.load(SCENE_DIR / "references" / "filter_edges.stderr.npy")
    meta = json.loads((SCENE_DIR / "references" / "filter_edges.json").read_text())
    res = metrics.check(image, ref)
    noise = metrics.relmse_estimate(image, stderr) + metrics.relmse_estimate(ref, ref_se)
    error = metrics.relmse(image, ref)
    # figures for the log: Mitsuba splats each sample into ~16 pixels, so at equal spp its
    # own relMSE is several times lower than that of one filter-sampled sample per pixel
    print(res.report(), f"\nrelMSE {error:.3g}, explained by noise {noise:.3g} "
          f"(ratio {error / noise:.2f}); Mitsuba's at 64 spp {meta['mitsuba_relmse']['64']:.3g}")
    return res.passed and error <= 1.5 * noise, res


def test_gaussian_filter_matches_mitsuba():
    image, stderr = render_edges("gaussian")
    ok, res = edges_check(image, stderr)
    assert ok, res.report()
    assert np.all(np.abs(metrics.bias_z(image, stderr, np.load(
        SCENE_DIR / "references" / "filter_edges.npy"))) < 4)


def test_box_filter_fails_the_same_test():
    image, stderr = render_edges("box")
    ok, _ = edges_check(image, stderr)
    assert not ok
