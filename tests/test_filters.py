"""The film's reconstruction filters (renderer/filters.py) and the splatting film
(renderer/film.py): Mitsuba 3's gaussian, its default, and its tent, mitchell, catmullrom and
lanczos (their tables against Mitsuba's, χ² of the tent's sample_border with a negative
control, scenes/tests/filters.xml under each against its reference).

* χ² tests that with sample_border the camera's film positions of a pixel follow the whole
  normalised filter, and a negative control (the uniform jitter); without it they are the
  uniform jitter, and the film splats them.
* The splat against the sum Σ w(x_i − p) L_i written out; bit-identical images whatever the
  threads, wave size and steps; the reported stderr, of each pixel and of the image mean
  (the filter's variance inflation), against the spread of independent renders; merging
  the sums of several renders.
* The loader: no <rfilter> is Mitsuba's gaussian (stddev 0.5), stddev is read and checked.
* scenes/tests/filter_edges.xml (no <rfilter>; thin bars, a disk, a ball) against its
  converged Mitsuba 3 reference: relMSE at most 1.5x Mitsuba's own at equal spp; the box
  filter fails the same test.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pathlab import batch
from renderer import Render, Settings, metrics
from renderer.camera import Camera
from renderer.film import WEIGHT_PLANES, Film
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


def pixel_sampler(filt, col, row, sample_border=True):
    """The film positions a camera with this filter gives pixel (col, row)."""
    def sample(u1, u2):
        n = len(u1)
        return (filt.positions(np.full(n, col), u1, SIZE, sample_border),
                filt.positions(np.full(n, row), u2, SIZE, sample_border))
    return sample


def pixel_pdf(filt, col, row):
    """The normalised filter around the pixel's centre."""
    def pdf(p):
        return filt.eval(p[0] - col - 0.5) * filt.eval(p[1] - row - 0.5)
    return pdf


def chi2_pixel(filt, col, row, sampler=None, name="", seed=5):
    return stats.chi2_test_2d(sampler or pixel_sampler(filt, col, row),
                              pixel_pdf(filt, col, row),
                              film_domain(col + 0.5, row + 0.5, filt.radius), n=300_000,
                              bins=(31, 31), seed=seed, name=name, **LEVEL)


# ===================================================================== sampling (χ²) ==

@pytest.mark.parametrize("stddev, seed", [(0.5, 1), (0.3, 2), (1.0, 3)])
def test_sample_border_follows_the_filter(stddev, seed):
    filt = GaussianFilter(stddev)
    stats.check(chi2_pixel(filt, 11, 12, name=f"gaussian {stddev} sample_border", seed=seed))


def test_sample_border_corner_pixel_keeps_the_whole_filter():
    filt = GaussianFilter(0.5)
    stats.check(chi2_pixel(filt, 0, SIZE - 1, name="gaussian corner pixel, sample_border"))


def test_negative_control_uniform_jitter():
    filt = GaussianFilter(0.5)
    r = chi2_pixel(filt, 11, 12, sampler=pixel_sampler(BoxFilter(), 11, 12),
                   name="NEGATIVE CONTROL uniform jitter vs the gaussian")
    stats.check_rejects(r)


def test_without_sample_border_positions_are_the_uniform_jitter():
    """As Mitsuba's independent sampler: index + u, the film then splats the sample."""
    u = np.linspace(0, 1, 101, endpoint=False, dtype=np.float32)
    for col in (0, 5, SIZE - 1):
        assert np.array_equal(GaussianFilter(0.5).positions(np.full(u.shape, col), u, SIZE),
                              BoxFilter().positions(np.full(u.shape, col), u, SIZE))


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


def test_positions_stay_within_the_filter_and_are_finite():
    u = np.linspace(0, 1, 1001, endpoint=False, dtype=np.float32)
    for stddev in (1e-300, 0.01, 0.5, 100.0):
        filt = GaussianFilter(stddev)
        for col in (0, 5, SIZE - 1):
            x = filt.positions(np.full(u.shape, col), u, SIZE, sample_border=True)
            assert np.all(np.isfinite(x)) and np.all(np.abs(x - col - 0.5) <= filt.radius + 1e-12), stddev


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
    with pytest.raises(SceneError, match="supported: box, gaussian, tent, mitchell, catmullrom, "
                                         "lanczos"):
        load_description(scene_with_film(tmp_path, '<rfilter type="blackman"/>'))


# ==================================================================== the splat film ==

def edges_scene(**sensor):
    d = load_description(SCENE_DIR / "filter_edges.xml")
    assert d.sensor.rfilter == "gaussian"
    for k, v in sensor.items():
        setattr(d.sensor, k, v)
    return Scene(d)


def test_splat_is_the_weighted_sum_written_out():
    """One pass: N(p) = Σ_i w(x_i − p) L_i and D(p) = Σ_i w(x_i − p), w(dx)·w(dy) from the
    table, over the samples i of all pixels (x_i = pixel + jitter), the image N / D."""
    W, H = 7, 5
    filt = GaussianFilter(0.6)
    gen = np.random.default_rng(1)
    L = gen.random((3, W * H))
    jx, jy = gen.random(W * H).astype(np.float32), gen.random(W * H).astype(np.float32)
    film = Film(W, H, ("direct",), rfilter=filt)
    film.splat(L, jx, jy, {"direct": 2 * L})
    film.spp = 1
    col, row = np.arange(W * H) % W + jx, np.arange(W * H) // W + jy
    N, D = np.zeros((3, H, W)), np.zeros((H, W))
    for y in range(H):
        for x in range(W):
            w = filt.eval(col - x - 0.5) * filt.eval(row - y - 0.5)
            N[:, y, x], D[y, x] = L @ w, w.sum()
    np.testing.assert_allclose(film.mean(), (N / D).transpose(1, 2, 0), rtol=1e-6)
    np.testing.assert_allclose(film.buffer("direct"), 2 * film.mean(), rtol=1e-6)
    np.testing.assert_allclose(film.weight.reshape(H, W), D, rtol=1e-12)


def render_sums(scene, spp_steps, **settings):
    with Render(scene, Settings(estimator="mis", seed=3, width=24, height=20, **settings)) as r:
        for n in spp_steps:
            r.step(n)
        return [r.mean(), r.stderr(), r.buffer("direct")] + list(r.sums()[:2])


def test_splat_film_is_bit_identical_whatever_the_batching():
    scene = edges_scene()
    base = render_sums(scene, [6], threads=1, buffers=("direct", "bounces"))
    for steps, extra in [([6], dict(threads=2)), ([1, 2, 3], dict(threads=2, wave_size=256)),
                         ([4, 2], dict(threads=1, wave_size=1000)), ([5, 1], dict(threads=2, wave_size=2048))]:
        other = render_sums(scene, steps, buffers=("direct", "bounces"), **extra)
        assert all(np.array_equal(a, b) for a, b in zip(base, other)), (steps, extra)


def independent_renders(scene, count: int, spp: int, seed: int):
    """The means and stderrs of `count` renders of the scene at spp, seeds seed, seed + 1, ..."""
    means, errs = [], []
    for k in range(count):
        with Render(scene, Settings(estimator="mis", light_selection="uniform", seed=seed + k)) as r:
            r.step(spp)
            means.append(r.mean())
            errs.append(r.stderr())
    return means, errs


def test_stderr_matches_the_spread_of_independent_renders():
    """The delta-method stderr of the ratio estimator against the standard deviation of
    the means of 30 renders with different seeds, pixel by pixel: the mean of the reported
    variances over the mean of the observed ones (each observed variance has 29 degrees
    of freedom, so over 1,440 pixel channels the ratio is good to a few per cent)."""
    means, errs = independent_renders(edges_scene(width=16, height=10), 30, spp=8, seed=200)
    observed = np.var(np.array(means, np.float64), axis=0, ddof=1)
    reported = np.mean(np.square(np.array(errs, np.float64)), axis=0)
    ratio = reported.mean() / observed.mean()
    print(f"reported / observed variance of the mean: {ratio:.3f}")
    assert 0.85 < ratio < 1.15


def test_stderr_of_the_image_mean_counts_the_pixels_the_splats_share():
    """The standard error of a gaussian film's image mean (metrics.stderr_of_mean with the
    filter's variance inflation, 3.3 at stddev 0.5) against the spread of the means of 100
    renders with different seeds: neighbouring pixels share each sample's error, so summing
    the pixels' variances as if they were independent falls short about 3.3x. 99 degrees of
    freedom put the observed variance within ±30 % at 2.5σ."""
    inflation = GaussianFilter(0.5).variance_inflation()
    assert 3.2 < inflation < 3.45 and BoxFilter().variance_inflation() == 1
    means, errs = independent_renders(edges_scene(width=32, height=24), 100, spp=4, seed=500)
    keep = metrics.mean_mask(np.mean(means, axis=0))
    observed = np.var([metrics.masked_mean(m, keep) for m in means], axis=0, ddof=1)
    reported = np.mean([metrics.stderr_of_mean(e, keep, inflation) ** 2 for e in errs], axis=0)
    independent = np.mean([metrics.stderr_of_mean(e, keep) ** 2 for e in errs], axis=0)
    print("reported / observed variance of the image mean:", reported / observed,
          "as if independent:", independent / observed)
    assert np.all((0.7 < reported / observed) & (reported / observed < 1.4))
    assert np.all(independent / observed < 0.45)


def test_merged_sums_of_gaussian_renders():
    """pathlab's merge of independent renders (sums() → Film.add_sums) keeps the weights:
    one render merged is that render bit for bit, two are ΣN / ΣD over both; the weight
    sums are no buffers of the result; a box render's sums do not merge into a gaussian's."""
    scene = edges_scene(width=12, height=8)
    chunks = []
    for seed in (1, 2):
        with Render(scene, Settings(estimator="nee", seed=seed, buffers=("direct", "bounces"))) as r:
            r.step(3)
            total, total_sq, buffers, spp = r.sums()
            chunks.append({"sum": total, "sumsq": total_sq, "buffers": buffers, "spp": spp,
                           "width": r.width, "height": r.height, "mean": r.mean(), "stderr": r.stderr()})
    one = batch.merge_chunks(chunks[:1])
    assert np.array_equal(one["mean"], chunks[0]["mean"]) and np.array_equal(one["stderr"], chunks[0]["stderr"])
    assert not set(WEIGHT_PLANES) & set(one["buffers"]) and "direct" in one["buffers"]
    both = batch.merge_chunks(chunks)
    n = sum(c["sum"] for c in chunks)
    d = sum(c["buffers"][WEIGHT_PLANES[0]][0] for c in chunks)
    np.testing.assert_allclose(both["mean"], (n / d).T.reshape(8, 12, 3), rtol=1e-6)
    assert both["spp"] == 6
    box = Film(12, 8)
    with pytest.raises(ValueError, match="cannot merge"):
        box.add_sums(chunks[0]["sum"], chunks[0]["sumsq"], chunks[0]["buffers"], 3)


# ========================================================== against Mitsuba 3 itself ==

SPP = 64                # the spp of Mitsuba's relMSE in the reference's JSON


def render_edges(rfilter: str):
    """scenes/tests/filter_edges.xml at SPP (mis, lights picked uniformly as Mitsuba does),
    with its own filter (the gaussian: it has no <rfilter>) or another one."""
    scene = edges_scene(rfilter=rfilter)
    with Render(scene, Settings(estimator="mis", light_selection="uniform", seed=7)) as r:
        r.step(SPP)
        return r.mean(), r.stderr()


def edges_check(image):
    """The yardstick: the masked image mean within 0.5 % of Mitsuba's, and relMSE against
    the reference at most 1.5x Mitsuba's own at equal spp. The second half is where a wrong
    filter shows: the box filter's edges are sharper than the reference's everywhere."""
    ref = np.load(SCENE_DIR / "references" / "filter_edges.npy")
    meta = json.loads((SCENE_DIR / "references" / "filter_edges.json").read_text())
    res = metrics.check(image, ref, mitsuba_relmse=meta["mitsuba_relmse"][str(SPP)])
    print(res.report())
    return res


def test_gaussian_filter_matches_mitsuba():
    image, stderr = render_edges("gaussian")
    res = edges_check(image)
    assert res.passed, res.report()
    assert np.all(np.abs(metrics.bias_z(image, stderr, np.load(
        SCENE_DIR / "references" / "filter_edges.npy"), inflation=GaussianFilter(0.5).variance_inflation())) < 4)


def test_box_filter_fails_the_same_test():
    image, _ = render_edges("box")
    assert not edges_check(image).passed


# ============================================== tent, mitchell, catmullrom, lanczos ==

NEW_FILTERS = [("tent", {}), ("tent", {"radius": 1.5}), ("mitchell", {}),
               ("mitchell", {"B": 0.5, "C": 0.25}), ("catmullrom", {}), ("lanczos", {}),
               ("lanczos", {"lobes": 2})]


@pytest.mark.parametrize("name, params", NEW_FILTERS)
def test_filter_tables_are_mitsubas(name, params):
    """The weight of a sample at every offset is Mitsuba's eval_discretized (up to the
    normalisation, which the film's ratio cancels)."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    ours = make_filter(name, **params)
    theirs = mi.load_dict({"type": name, **params})
    assert ours.radius == theirs.radius()
    t = np.linspace(-1.1 * ours.radius, 1.1 * ours.radius, 2001)
    scale = 2 * ours.profile(np.arange(31)).sum() * ours.radius / 31
    np.testing.assert_allclose(ours.eval(t) * scale,
                               [theirs.eval_discretized(float(x)) for x in t], atol=1e-6)
    assert ours.negative == (name != "tent") and ours.negative == bool((ours.steps < 0).any())


@pytest.mark.parametrize("radius, seed", [(1.0, 4), (1.5, 5)])
def test_tent_sample_border_follows_the_filter(radius, seed):
    filt = make_filter("tent", radius=radius)
    stats.check(chi2_pixel(filt, 11, 12, name=f"tent {radius} sample_border", seed=seed))


def test_negative_control_tent_against_the_gaussian():
    """Positions drawn from the tent judged against the gaussian of the same radius."""
    tent = make_filter("tent", radius=2.0)
    r = chi2_pixel(GaussianFilter(0.5), 11, 12, sampler=pixel_sampler(tent, 11, 12),
                   name="NEGATIVE CONTROL tent positions vs the gaussian")
    stats.check_rejects(r)


def test_a_tent_of_half_a_pixel_is_the_box():
    assert isinstance(make_filter("tent", radius=0.5), BoxFilter)


@pytest.mark.parametrize("body, message", [
    ('<rfilter type="tent"><float name="radius" value="0"/></rfilter>', "radius = 0 is invalid"),
    ('<rfilter type="lanczos"><integer name="lobes" value="0"/></rfilter>', "lobes = 0 is invalid"),
    ('<boolean name="sample_border" value="true"/><rfilter type="mitchell"/>',
     "sample_border with the mitchell filter is not supported"),
])
def test_bad_new_filters(tmp_path, body, message):
    path = tmp_path / "f.xml"
    path.write_text(f'<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm">'
                    f'{body}</film></sensor></scene>')
    with pytest.raises(SceneError, match=message):
        load_description(path)


@pytest.mark.parametrize("name", ["tent", "mitchell", "lanczos"])
def test_new_filters_match_mitsuba(name):
    """scenes/tests/filters.xml (the edges of filter_edges.xml under another filter) at 64
    spp against its Mitsuba 3 reference: the image mean unbiased (a z-test with the film's
    standard error, its filter's variance inflation) and relMSE within 1.5x Mitsuba's."""
    d = load_description(SCENE_DIR / "filters.xml", {"rfilter": name})
    with Render(Scene(d), Settings(estimator="mis", light_selection="uniform", seed=7)) as r:
        r.step(SPP)
        image, stderr = r.mean(), r.stderr()
        inflation = r.tracer.camera.filter.variance_inflation()
    ref = np.load(SCENE_DIR / "references" / f"filters_{name}.npy")
    meta = json.loads((SCENE_DIR / "references" / f"filters_{name}.json").read_text())
    res = metrics.check(image, ref, mitsuba_relmse=meta["mitsuba_relmse"][str(SPP)])
    print(res.report())
    assert np.all(np.abs(metrics.bias_z(image, stderr, ref, inflation=inflation)) < 4), res.report()
    assert res.ratio is not None and res.ratio <= 1.5, res.report()
