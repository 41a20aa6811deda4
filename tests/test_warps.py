"""Statistical tests of the warps (renderer/sampling.py) against their pdf: χ² goodness of
fit (Nori-style) of the hemisphere, sphere, cone, triangle and disk warps, and their edges.
Fixed seeds; every test at the level stats.SAMPLING_LEVEL."""
from __future__ import annotations

import numpy as np
import pytest

from renderer import sampling, vec

try:
    from . import stats
except ImportError:            # tests/ is not a package: pytest puts it on sys.path
    import stats

LEVEL = stats.SAMPLING_LEVEL


def test_uniform_hemisphere():
    r = stats.chi2_test_2d(sampling.square_to_uniform_hemisphere, sampling.pdf_uniform_hemisphere,
                           stats.hemisphere_domain(), n=400_000, bins=(10, 20), seed=11,
                           name="uniform hemisphere", **LEVEL)
    stats.check(r)


def test_cosine_hemisphere():
    r = stats.chi2_test_2d(sampling.square_to_cosine_hemisphere, sampling.pdf_cosine_hemisphere,
                           stats.hemisphere_domain(), n=400_000, bins=(10, 20), seed=12,
                           name="cosine hemisphere", **LEVEL)
    stats.check(r)


def test_negative_control_cosine_samples_vs_uniform_pdf():
    """The χ² test must reject a wrong pdf: cosine-weighted samples against p = 1/(2π)."""
    r = stats.chi2_test_2d(sampling.square_to_cosine_hemisphere, sampling.pdf_uniform_hemisphere,
                           stats.hemisphere_domain(), n=400_000, bins=(10, 20), seed=12,
                           name="NEGATIVE CONTROL cosine vs uniform pdf", **LEVEL)
    stats.check_rejects(r)


def test_negative_control_subtle():
    """...and a subtly wrong one: cosine samples against the normalised Phong lobe
    (n + 1)/(2π) cosⁿθ with n = 1.05 instead of 1 (a few percent near the horizon)."""
    n_exp = 1.05

    def pdf(w):
        return np.maximum(np.asarray(w[2], np.float64), 0) ** n_exp * (n_exp + 1) / (2 * np.pi)
    r = stats.chi2_test_2d(sampling.square_to_cosine_hemisphere, pdf, stats.hemisphere_domain(),
                           n=400_000, bins=(10, 20), seed=13,
                           name="NEGATIVE CONTROL cosine vs cos^1.05", **LEVEL)
    stats.check_rejects(r)


def test_uniform_sphere():
    r = stats.chi2_test_2d(sampling.square_to_uniform_sphere, sampling.pdf_uniform_sphere,
                           stats.sphere_domain(), n=400_000, bins=(20, 20), seed=14,
                           name="uniform sphere", **LEVEL)
    stats.check(r)


@pytest.mark.parametrize("omc", [2.0, 1.0, 0.3, 1e-2, 1e-4, 1e-6, 1e-9])
def test_uniform_cone(omc):
    """Cones from the whole sphere (1 − cosθmax = 2) to tiny ones, binned in the rescaled
    coordinate s = (1 − cosθ)/(1 − cosθmax): a tiny cone must still be uniform inside."""
    pdf = sampling.pdf_uniform_cone(omc)

    def pdf_fn(w):
        return np.full(np.shape(w)[1:], pdf)
    r = stats.chi2_test_2d(lambda u1, u2: sampling.square_to_uniform_cone(u1, u2, omc), pdf_fn,
                           stats.cone_domain(omc), n=300_000, bins=(10, 20), seed=15,
                           name=f"uniform cone 1-cos={omc:g}", **LEVEL)
    stats.check(r)


@pytest.mark.parametrize("omc", [0.3, 1e-4, 1e-6, 1e-9])
def test_uniform_cone_float32(omc):
    """Given a float32 1 − cosθmax per direction (as the sphere lights give it), the cone is
    sampled in float32, and stays uniform inside however small it is."""
    def warp(u1, u2):
        w = sampling.square_to_uniform_cone(np.asarray(u1, np.float32), np.asarray(u2, np.float32),
                                            np.full(np.shape(u1), omc, np.float32))
        assert w.dtype == np.float32
        return w.astype(np.float64)
    pdf = sampling.pdf_uniform_cone(float(np.float32(omc)))
    r = stats.chi2_test_2d(warp, lambda w: np.full(np.shape(w)[1:], pdf),
                           stats.cone_domain(float(np.float32(omc))), n=300_000, bins=(10, 20), seed=18,
                           name=f"uniform cone float32 1-cos={omc:g}", **LEVEL)
    stats.check(r)


@pytest.mark.parametrize("omc", [1.0, 1e-6])
def test_uniform_cone_unit_and_inside(omc):
    u1, u2 = stats.uniforms(100_000, 2, seed=16)
    w = sampling.square_to_uniform_cone(u1, u2, omc)
    assert w.dtype == np.float64
    np.testing.assert_allclose(vec.length(w), 1.0, atol=1e-12)
    one_minus_z = (w[0] ** 2 + w[1] ** 2) / (1 + w[2])
    assert one_minus_z.max() <= omc * (1 + 1e-9)
    assert np.isclose(sampling.pdf_uniform_cone(omc), 1 / (2 * np.pi * omc))


def test_uniform_triangle():
    r = stats.chi2_test_2d(sampling.square_to_uniform_triangle,
                           lambda b: np.full(np.shape(b[0]), 2.0),   # 1 / area of the unit triangle
                           stats.triangle_domain(), n=400_000, bins=(20, 20), seed=17,
                           name="uniform triangle", **LEVEL)
    stats.check(r)


def test_uniform_triangle_barycentric_grid():
    """Histogram on a plain K×K grid of (b1, b2): cells inside the triangle expect 2h²·N,
    the cells that the diagonal b1 + b2 = 1 halves expect h²·N, the others nothing."""
    n, K = 400_000, 16
    u1, u2 = stats.uniforms(n, 2, seed=18)
    b1, b2 = sampling.square_to_uniform_triangle(u1, u2)
    assert np.all((b1 >= 0) & (b2 >= 0) & (b1 + b2 <= 1))
    hist, _, _ = np.histogram2d(b1, b2, bins=K, range=((0, 1), (0, 1)))
    i, j = np.meshgrid(np.arange(K), np.arange(K), indexing="ij")
    h2 = 1.0 / K ** 2
    expected = n * np.where(i + j < K - 1, 2 * h2, np.where(i + j == K - 1, h2, 0.0))
    outside = hist[i + j > K - 1].sum()
    assert outside == 0
    r = stats.chi2_counts(hist[i + j <= K - 1], expected[i + j <= K - 1],
                          name="uniform triangle, barycentric grid", **LEVEL)
    stats.check(r)


def test_concentric_disk():
    r = stats.chi2_test_2d(sampling.square_to_concentric_disk,
                           lambda p: np.full(np.shape(p[0]), 1 / np.pi), stats.disk_domain(),
                           n=400_000, bins=(10, 24), seed=19, name="concentric disk", **LEVEL)
    stats.check(r)


def test_concentric_disk_in_xy_bins():
    """The disk again on a Cartesian grid (cells cut by the rim are integrated adaptively)."""
    dom = stats.Domain("disk xy", ((-1.0, 1.0), (-1.0, 1.0)),
                       lambda p: (np.asarray(p[0], np.float64), np.asarray(p[1], np.float64),
                                  np.ones(np.shape(p[0]), bool)),
                       lambda x, y: ((x, y), np.ones_like(x)), ("x", "y"))
    r = stats.chi2_test_2d(sampling.square_to_concentric_disk,
                           lambda p: np.where(p[0] ** 2 + p[1] ** 2 <= 1, 1 / np.pi, 0.0), dom,
                           n=400_000, bins=(16, 16), seed=20, name="concentric disk xy", **LEVEL)
    stats.check(r)


def test_warp_outputs_are_unit_and_pdfs_constant():
    u1, u2 = stats.uniforms(50_000, 2, seed=21)
    for warp in (sampling.square_to_uniform_hemisphere, sampling.square_to_cosine_hemisphere,
                 sampling.square_to_uniform_sphere):
        w = warp(u1, u2)
        assert w.shape == (3, len(u1))
        np.testing.assert_allclose(vec.length(w.astype(np.float64)), 1.0, atol=2e-6)
    w = sampling.square_to_uniform_hemisphere(u1, u2)
    assert np.all(w[2] >= 0)
    np.testing.assert_allclose(sampling.pdf_uniform_hemisphere(w)[w[2] > 0], 1 / (2 * np.pi), rtol=1e-6)
    np.testing.assert_allclose(sampling.pdf_uniform_sphere(w), 1 / (4 * np.pi), rtol=1e-6)
    below = -w
    assert np.all(sampling.pdf_uniform_hemisphere(below)[w[2] > 0] == 0)
    assert np.all(sampling.pdf_cosine_hemisphere(below) == 0)
    x, y = sampling.square_to_concentric_disk(u1, u2)
    assert np.all(x * x + y * y <= 1 + 1e-6)
    x0, y0 = sampling.square_to_concentric_disk(np.float32([0.5]), np.float32([0.5]))
    assert x0[0] == 0 and y0[0] == 0
