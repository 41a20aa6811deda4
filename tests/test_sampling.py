"""Statistical tests of every sampling routine against its pdf.

Warps (renderer/sampling.py), the GGX visible-normal distribution and the BSDFs' sample()
against their pdf() (χ² goodness of fit, Nori-style), closed-form checks of the Fresnel
terms, the alias table of light selection and the light sampler's points and pdfs.

All random numbers come from fixed seeds, so every run sees the same samples. Each χ² or
mean test runs at level ALPHA / N_TESTS (Bonferroni over the statistical tests of this
module), so a correct sampler fails the module with probability below ALPHA.
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer import sampling, vec
from renderer.scene import transform
from renderer.bsdfs import make_bsdf
from renderer.bsdfs.fresnel import fresnel_conductor, fresnel_dielectric
from renderer.bsdfs.microfacet import GGX
from renderer.scene.description import (BSDFDesc, EmitterDesc, IntegratorDesc, SceneDescription,
                                  SensorDesc, ShapeDesc, Source)
from renderer.lights.selection import AliasTable, selection_weights
from renderer.lights import LightSampler
from renderer.scene.compile import Scene

try:
    from . import stats
except ImportError:            # tests/ is not a package: pytest puts it on sys.path
    import stats

ALPHA = 0.01
#: an upper bound on the number of statistical tests in this module (Bonferroni)
N_TESTS = 200
LEVEL = dict(alpha=ALPHA, n_tests=N_TESTS)

SRC = Source("test_sampling.py", 0, "test")


def local_dir(theta_deg, phi_deg=0.0):
    t, p = np.radians(theta_deg), np.radians(phi_deg)
    return np.array([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])


def batch(w, n):
    """A single direction repeated as an (3, n) float32 batch."""
    return np.repeat(np.asarray(w, np.float32).reshape(3, 1), n, axis=1)


# ============================================================================================
# Warps
# ============================================================================================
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


# ============================================================================================
# GGX: distribution, visible normals
# ============================================================================================
ALPHAS = [0.01, 0.1, 0.3, 0.7, 1.0]
THETAS = [0.0, 30.0, 60.0, 80.0]


@pytest.mark.parametrize("alpha", ALPHAS)
def test_ggx_projected_area_normalised(alpha):
    """∫ D(m) cosθm dωm = 1 (the microsurface projects onto the macrosurface)."""
    g = GGX(alpha)
    dom = stats.ggx_domain(alpha)
    total = stats.integrate(stats.domain_density(dom, lambda m: g.D(m) * m[2]), dom.bounds)
    assert abs(total - 1) < 1e-5, total


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("theta", [0.0, 60.0, 89.0])
def test_ggx_visible_normals_normalised(alpha, theta):
    """∫ D_v(m) dωm = 1: G1 is the Smith masking of GGX, the visible pdf a density."""
    g = GGX(alpha)
    v = local_dir(theta, 20.0).reshape(3, 1)
    dom = stats.ggx_domain(alpha)
    total = stats.integrate(stats.domain_density(dom, lambda m: g.pdf_visible(v, m)), dom.bounds,
                            rtol=1e-5)
    assert abs(total - 1) < (1e-5 if theta < 85 else 1e-4), total


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("theta", THETAS)
def test_ggx_visible_normal_sampling(alpha, theta):
    n = 300_000
    g = GGX(alpha)
    v = local_dir(theta, 35.0)
    vb = batch(v, n)
    v1 = v.reshape(3, 1)
    r = stats.chi2_test_2d(lambda u1, u2: g.sample_visible(vb, u1, u2),
                           lambda m: g.pdf_visible(v1, m), stats.ggx_domain(alpha), n=n,
                           bins=(16, 24), seed=100 + int(theta) + int(1000 * alpha),
                           name=f"GGX visible normals α={alpha} θo={theta}", **LEVEL)
    stats.check(r)


def test_ggx_negative_control_wrong_alpha():
    """Visible normals of α = 0.3 against the pdf of α = 0.33 must be rejected."""
    n = 300_000
    v = local_dir(60.0)
    r = stats.chi2_test_2d(lambda u1, u2: GGX(0.3).sample_visible(batch(v, n), u1, u2),
                           lambda m: GGX(0.33).pdf_visible(v.reshape(3, 1), m),
                           stats.ggx_domain(0.3), n=n, bins=(16, 24), seed=7,
                           name="NEGATIVE CONTROL GGX α 0.3 vs 0.33", **LEVEL)
    stats.check_rejects(r)


# ============================================================================================
# BSDFs
# ============================================================================================
def rough(alpha, fresnel_none=False):
    return make_bsdf(BSDFDesc("roughconductor", dict(
        alpha=alpha, eta=np.array([0.2, 0.9, 1.1]), k=np.array([3.9, 2.4, 2.2]),
        specular_reflectance=np.ones(3), fresnel_none=fresnel_none), SRC))


def rough_sampler(bsdf, wo, n):
    wob = batch(wo, n)

    def sample(u1, u2, u3):
        s = bsdf.sample(wob, u1, u2, u3)
        valid = vec.max_component(s.weight) > 0
        return s.wi, valid
    return sample


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("theta", THETAS)
def test_roughconductor_sampling_half_vector_bins(alpha, theta):
    """sample() against pdf() in wi, binned through the half vector (stretched GGX
    coordinates) so that every α is resolved. Samples that leave the hemisphere (weight 0)
    go to the remainder cell, which expects N·(1 − ∫pdf)."""
    n = 300_000
    bsdf = rough(alpha, fresnel_none=True)   # F does not change the pdf
    wo = local_dir(theta, -50.0)
    r = stats.chi2_test_2d(rough_sampler(bsdf, wo, n),
                           lambda wi: bsdf.pdf(np.repeat(wo.reshape(3, 1), wi.shape[1], axis=1), wi),
                           stats.halfvector_domain(wo, alpha), n=n, bins=(16, 24), dims=3,
                           seed=200 + int(theta) + int(1000 * alpha),
                           name=f"roughconductor α={alpha} θo={theta} (half-vector bins)", **LEVEL)
    stats.check(r)
    # the pdf's mass over the hemisphere (the share of valid samples, which the remainder
    # cell has just compared with the sampler's)
    assert r.expected.sum() / n <= 1 + 1e-4


@pytest.mark.parametrize("alpha", [0.3, 0.7, 1.0])
@pytest.mark.parametrize("theta", THETAS)
def test_roughconductor_sampling_hemisphere_bins(alpha, theta):
    """The same in plain (cosθi, φi) bins of the hemisphere, for the wider lobes."""
    n = 300_000
    bsdf = rough(alpha, fresnel_none=True)
    wo = local_dir(theta, 10.0)
    r = stats.chi2_test_2d(rough_sampler(bsdf, wo, n),
                           lambda wi: bsdf.pdf(np.repeat(wo.reshape(3, 1), wi.shape[1], axis=1), wi),
                           stats.hemisphere_domain(), n=n, bins=(20, 40), dims=3,
                           seed=300 + int(theta) + int(1000 * alpha),
                           name=f"roughconductor α={alpha} θo={theta} (hemisphere bins)", **LEVEL)
    stats.check(r)


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("theta", [88.0])
def test_roughconductor_pdf_mass_at_most_one(alpha, theta):
    """∫_{H²} pdf(wo, wi) dωi ≤ 1, and it equals the share of valid samples (binomial), at
    grazing incidence (the χ² tests above check the same through their remainder cell)."""
    bsdf = rough(alpha, fresnel_none=True)
    wo = local_dir(theta)
    dom = stats.halfvector_domain(wo, alpha)
    mass = stats.integrate(stats.domain_density(
        dom, lambda wi: bsdf.pdf(np.repeat(wo.reshape(3, 1), wi.shape[1], axis=1), wi)), dom.bounds,
        bins=(16, 16), rtol=1e-5)
    assert 0 < mass <= 1 + 1e-5, mass
    n = 200_000
    _, valid = rough_sampler(bsdf, wo, n)(*stats.uniforms(n, 3, seed=400 + int(theta)))
    stats.check(stats.binomial_test(int(valid.sum()), n, min(mass, 1.0),
                                    name=f"valid share α={alpha} θo={theta}", **LEVEL))


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("theta", THETAS + [88.0])
def test_roughconductor_weight_is_eval_over_pdf(alpha, theta):
    n = 50_000
    bsdf = rough(alpha)
    wo = batch(local_dir(theta, 77.0), n)
    s = bsdf.sample(wo, *stats.uniforms(n, 3, seed=500 + int(theta)))
    valid = vec.max_component(s.weight) > 0
    assert valid.sum() > n // 4
    assert np.all(np.isfinite(s.weight)) and np.all(s.weight >= 0)
    assert np.all(s.pdf[~valid] == 0) and not s.delta.any()
    f, pdf = bsdf.eval_pdf(wo[:, valid], s.wi[:, valid])
    np.testing.assert_allclose(pdf, s.pdf[valid], rtol=1e-3)
    np.testing.assert_allclose(f / pdf, s.weight[:, valid], rtol=1e-3, atol=1e-7)
    np.testing.assert_allclose(bsdf.eval(wo[:, valid], s.wi[:, valid]), f, rtol=1e-6)
    np.testing.assert_allclose(bsdf.pdf(wo[:, valid], s.wi[:, valid]), pdf, rtol=1e-6)
    # below the surface: nothing
    below = s.wi[:, valid] * np.float32([[1], [1], [-1]])
    assert np.all(bsdf.eval(wo[:, valid], below) == 0)
    assert np.all(bsdf.pdf(wo[:, valid], below) == 0)
    assert np.all(bsdf.sample(-wo, *stats.uniforms(n, 3, seed=9)).weight == 0)


def test_roughconductor_fresnel_none_is_G1():
    """With material 'none' (F = 1) the weight of a valid sample is exactly G1(wi)."""
    n = 20_000
    bsdf = rough(0.4, fresnel_none=True)
    wo = batch(local_dir(45.0), n)
    s = bsdf.sample(wo, *stats.uniforms(n, 3, seed=22))
    valid = s.weight[0] > 0
    m = vec.normalize(wo[:, valid] + s.wi[:, valid])
    g1 = bsdf.dist.G1(s.wi[:, valid], m)
    np.testing.assert_allclose(s.weight[:, valid], np.broadcast_to(g1, (3, valid.sum())), rtol=1e-4)


def diffuse(hemisphere, rho=(0.2, 0.5, 0.9)):
    return make_bsdf(BSDFDesc("diffuse", {"reflectance": np.array(rho)}, SRC), hemisphere)


@pytest.mark.parametrize("hemisphere", ["cosine", "uniform"])
@pytest.mark.parametrize("theta", [0.0, 50.0])
def test_diffuse_sampling(hemisphere, theta):
    n = 300_000
    bsdf = diffuse(hemisphere)
    wo = local_dir(theta, 5.0)
    r = stats.chi2_test_2d(lambda u1, u2, u3: bsdf.sample(batch(wo, n), u1, u2, u3).wi,
                           lambda wi: bsdf.pdf(np.repeat(wo.reshape(3, 1), wi.shape[1], axis=1), wi),
                           stats.hemisphere_domain(), n=n, bins=(10, 20), dims=3,
                           seed=600 + int(theta) + (hemisphere == "cosine"),
                           name=f"diffuse {hemisphere} θo={theta}", **LEVEL)
    stats.check(r)


@pytest.mark.parametrize("hemisphere", ["cosine", "uniform"])
def test_diffuse_weight_eval_pdf(hemisphere):
    n = 50_000
    rho = np.array([0.2, 0.5, 0.9])
    bsdf = diffuse(hemisphere, rho)
    wo = batch(local_dir(30.0), n)
    s = bsdf.sample(wo, *stats.uniforms(n, 3, seed=23))
    ok = s.wi[2] > 0
    assert ok.mean() > 0.999
    f, pdf = bsdf.eval_pdf(wo[:, ok], s.wi[:, ok])
    np.testing.assert_allclose(pdf, s.pdf[ok], rtol=1e-5)
    np.testing.assert_allclose(f / pdf, s.weight[:, ok], rtol=1e-5, atol=1e-7)
    # eval = ρ/π cosθi, the pdf as named
    np.testing.assert_allclose(f, rho[:, None] / np.pi * s.wi[2, ok], rtol=1e-5)
    expected_pdf = s.wi[2, ok] / np.pi if hemisphere == "cosine" else np.full(ok.sum(), 1 / (2 * np.pi))
    np.testing.assert_allclose(pdf, expected_pdf, rtol=1e-5)
    if hemisphere == "cosine":
        np.testing.assert_allclose(s.weight[:, ok], np.broadcast_to(rho[:, None], (3, ok.sum())), rtol=1e-6)
    # one-sided: from below, no sample, no value
    sb = bsdf.sample(-wo, *stats.uniforms(n, 3, seed=24))
    assert np.all(sb.weight == 0)
    assert np.all(bsdf.eval(-wo, s.wi) == 0) and np.all(bsdf.pdf(-wo, s.wi) == 0)
    # the albedo: E[weight] = ρ (a t-test for uniform sampling; cosine sampling gives ρ exactly)
    if hemisphere == "uniform":
        for c in range(3):
            stats.check(stats.t_test_mean(s.weight[c], rho[c],
                                          name=f"diffuse {hemisphere} albedo[{c}]", **LEVEL))


# -- Fresnel ---------------------------------------------------------------------------------
def fresnel_dielectric_ref(cos_i, eta):
    """Unpolarised Fresnel reflectance in float64 from Snell's law (cos_i signed)."""
    cos_i = np.asarray(cos_i, np.float64)
    e = np.where(cos_i >= 0, eta, 1 / eta)
    ci = np.abs(cos_i)
    sin_t2 = (1 - ci * ci) / (e * e)
    ct = np.sqrt(np.maximum(0, 1 - sin_t2))
    rs = (ci - e * ct) / (ci + e * ct)
    rp = (e * ci - ct) / (e * ci + ct)
    return np.where(sin_t2 >= 1, 1.0, 0.5 * (rs * rs + rp * rp))


def fresnel_conductor_ref(cos_i, eta, k):
    """Unpolarised reflectance of a conductor with complex IOR η + ik (complex arithmetic)."""
    n = eta + 1j * k
    c = np.asarray(cos_i, np.complex128)
    ct = np.sqrt(n * n - (1 - c * c))                      # n cosθt
    rs = (c - ct) / (c + ct)
    rp = (n * n * c - ct) / (n * n * c + ct)
    return 0.5 * (np.abs(rs) ** 2 + np.abs(rp) ** 2)


@pytest.mark.parametrize("eta", [1.33, 1.5, 2.4])
def test_fresnel_dielectric_normal_incidence(eta):
    F, cos_t, eta_it, eta_ti = fresnel_dielectric(np.float32([1.0, -1.0]), np.float32(eta))
    np.testing.assert_allclose(F, ((eta - 1) / (eta + 1)) ** 2, rtol=1e-5)
    np.testing.assert_allclose(cos_t, [-1, 1], atol=1e-6)
    np.testing.assert_allclose(eta_it, [eta, 1 / eta], rtol=1e-6)
    np.testing.assert_allclose(eta_ti, [1 / eta, eta], rtol=1e-6)


@pytest.mark.parametrize("eta", [1.33, 1.5, 2.4])
def test_fresnel_dielectric_total_internal_reflection(eta):
    crit = np.sqrt(1 - 1 / eta ** 2)                      # cosθ at the critical angle (inside)
    cos_beyond = np.linspace(0.0, crit * 0.999, 50).astype(np.float32)
    F, cos_t, _, _ = fresnel_dielectric(-cos_beyond, np.float32(eta))
    assert np.all(F == 1)
    cos_within = np.linspace(crit * 1.01, 1.0, 50).astype(np.float32)
    F2, _, _, _ = fresnel_dielectric(-cos_within, np.float32(eta))
    assert np.all(F2 < 1)
    # from outside there is no total reflection (except at exact grazing)
    F3, _, _, _ = fresnel_dielectric(np.linspace(0.01, 1, 50).astype(np.float32), np.float32(eta))
    assert np.all(F3 < 1)


@pytest.mark.parametrize("eta", [1.33, 1.5, 2.4])
def test_fresnel_dielectric_against_reference(eta):
    c = np.linspace(-1, 1, 2001).astype(np.float32)
    F, cos_t, eta_it, _ = fresnel_dielectric(c, np.float32(eta))
    # float32 rounding: near the critical angle F' ∝ 1/cosθt, so the tolerance grows there
    ct_ref = np.sqrt(np.maximum(0, 1 - (1 - c.astype(np.float64) ** 2) / np.where(c >= 0, eta, 1 / eta) ** 2))
    tol = 2e-6 + 5e-7 / np.maximum(ct_ref, 1e-3)
    err = np.abs(F - fresnel_dielectric_ref(c, eta))
    assert np.all(err <= tol), (c[np.argmax(err - tol)], err.max())
    # Snell: sinθt = sinθi / η_it, and cosθt lies on the other side of the interface
    ok = F < 1
    sin_t = np.sqrt(np.maximum(0, 1 - cos_t.astype(np.float64) ** 2))
    sin_i = np.sqrt(1 - c.astype(np.float64) ** 2)
    np.testing.assert_allclose(sin_t[ok], sin_i[ok] / eta_it[ok], atol=2e-6)
    assert np.all(np.sign(cos_t[ok & (c != 0)]) == -np.sign(c[ok & (c != 0)]))
    # reciprocity: the reflectance is the same seen from either side of the same pair
    # (away from grazing, where the rounding of cosθt is amplified near the critical angle)
    pair = ok & (c > 0.1)
    inside = fresnel_dielectric(cos_t[pair], np.float32(eta))[0]
    np.testing.assert_allclose(inside, F[pair], atol=1e-5)


@pytest.mark.parametrize("eta", [1.2, 1.5, 3.0])
def test_fresnel_conductor_k0_is_dielectric(eta):
    c = np.linspace(0, 1, 1001).astype(np.float32)
    e = np.full((3, 1), eta, np.float32)
    Fc = fresnel_conductor(c, e, np.zeros((3, 1), np.float32))
    Fd = fresnel_dielectric(c, np.float32(eta))[0]
    np.testing.assert_allclose(Fc, np.broadcast_to(Fd, Fc.shape), atol=2e-6)


def test_fresnel_conductor_against_reference():
    c = np.linspace(0, 1, 1001)
    eta = np.array([0.2, 0.27, 1.1])          # gold-like, copper-like, a poor metal
    k = np.array([3.9, 2.8, 0.9])
    F = fresnel_conductor(c.astype(np.float32), eta.reshape(3, 1).astype(np.float32),
                          k.reshape(3, 1).astype(np.float32))
    for ch in range(3):
        np.testing.assert_allclose(F[ch], fresnel_conductor_ref(c, eta[ch], k[ch]), atol=2e-5)
    np.testing.assert_allclose(F[:, 0], 1.0, atol=1e-5)            # grazing: total reflection
    np.testing.assert_allclose(F[:, -1], ((eta - 1) ** 2 + k ** 2) / ((eta + 1) ** 2 + k ** 2), rtol=1e-5)


# -- smooth dielectric -----------------------------------------------------------------------
def glass(eta=1.5, R=(1.0, 1.0, 1.0), T=(1.0, 1.0, 1.0)):
    return make_bsdf(BSDFDesc("dielectric", dict(int_ior=eta, ext_ior=1.0,
                                                 specular_reflectance=np.array(R),
                                                 specular_transmittance=np.array(T)), SRC))


@pytest.mark.parametrize("eta", [1.5, 1.33])
@pytest.mark.parametrize("cos_o", [1.0, 0.7, 0.3, 0.05, -1.0, -0.9, -0.75, -0.3])
def test_dielectric_sampling(eta, cos_o):
    n = 100_000
    R, T = np.array([0.9, 0.8, 0.7]), np.array([0.6, 0.5, 0.4])
    bsdf = glass(eta, R, T)
    sin_o = np.sqrt(1 - cos_o ** 2)
    wo = batch([sin_o * np.cos(0.4), sin_o * np.sin(0.4), cos_o], n)
    s = bsdf.sample(wo, *stats.uniforms(n, 3, seed=700 + int(100 * cos_o)))
    F = float(fresnel_dielectric_ref(cos_o, eta))
    assert bsdf.is_delta and s.delta.all()
    refl = s.wi[2] * cos_o > 0
    # which lobe: reflection with probability F
    stats.check(stats.binomial_test(int(refl.sum()), n, F, name=f"P(reflect) η={eta} cos={cos_o}",
                                    **LEVEL))
    # reflection: the mirror direction, weight R, pdf F, eta 1
    np.testing.assert_allclose(s.wi[:, refl], (wo * np.float32([[-1], [-1], [1]]))[:, refl], atol=1e-6)
    np.testing.assert_allclose(s.weight[:, refl], np.broadcast_to(R[:, None], (3, refl.sum())), rtol=1e-6)
    np.testing.assert_allclose(s.pdf[refl], F, atol=1e-5)
    assert np.all(s.eta[refl] == 1)
    tr = ~refl
    if F >= 1:
        assert not tr.any()
        return
    eta_it = eta if cos_o > 0 else 1 / eta
    # refraction: Snell's law, the opposite side, azimuth turned by π, unit length
    wt = s.wi[:, tr].astype(np.float64)
    np.testing.assert_allclose(vec.length(wt), 1, atol=2e-6)
    sin_t = np.hypot(wt[0], wt[1])
    np.testing.assert_allclose(sin_t, sin_o / eta_it, atol=2e-6)
    if sin_o > 0:
        np.testing.assert_allclose(np.arctan2(wt[1], wt[0]), 0.4 - np.pi, atol=1e-4)
    # radiance is scaled by 1/η_it² across the interface: T/η² entering, T·η² leaving
    np.testing.assert_allclose(s.weight[:, tr], np.broadcast_to((T / eta_it ** 2)[:, None], (3, tr.sum())),
                               rtol=1e-5)
    np.testing.assert_allclose(s.pdf[tr], 1 - F, atol=1e-5)
    np.testing.assert_allclose(s.eta[tr], eta_it, rtol=1e-6)


@pytest.mark.parametrize("cos_o", [0.9, 0.2, -0.95, -0.5])
def test_dielectric_energy(cos_o):
    """With R = T = 1 the interface conserves energy: E[weight · η_it²] = F + (1 − F) = 1
    (the 1/η² radiance scaling undone), and E[weight] = F + (1 − F)/η_it²."""
    n = 200_000
    eta = 1.5
    bsdf = glass(eta)
    sin_o = np.sqrt(1 - cos_o ** 2)
    wo = batch([sin_o, 0.0, cos_o], n)
    s = bsdf.sample(wo, *stats.uniforms(n, 3, seed=800 + int(100 * cos_o)))
    e2 = s.eta.astype(np.float64) ** 2
    np.testing.assert_allclose(s.weight[0] * e2, 1.0, rtol=1e-5)
    F = float(fresnel_dielectric_ref(cos_o, eta))
    eta_it = eta if cos_o > 0 else 1 / eta
    stats.check(stats.t_test_mean(s.weight[0], F + (1 - F) / eta_it ** 2,
                                  name=f"glass throughput cos={cos_o}", **LEVEL))


def test_dielectric_eval_pdf_zero():
    bsdf = glass()
    w = batch(local_dir(30), 4)
    assert np.all(bsdf.eval(w, w) == 0) and np.all(bsdf.pdf(w, w) == 0)


# ============================================================================================
# Light selection
# ============================================================================================
@pytest.mark.parametrize("n_entries,n_draws", [(10, 200_000), (1000, 1_000_000), (10_000, 2_000_000)])
def test_alias_table_distribution(n_entries, n_draws):
    g = np.random.default_rng(n_entries)
    w = 10.0 ** g.uniform(0, 3, n_entries)                # powers over three decades
    table = AliasTable(w)
    np.testing.assert_allclose(table.pmf, w / w.sum(), rtol=1e-12)
    u1, u2 = stats.uniforms(n_draws, 2, seed=900 + n_entries)
    idx = table.sample(u1, u2)
    assert idx.min() >= 0 and idx.max() < n_entries
    counts = np.bincount(idx, minlength=n_entries)
    stats.check(stats.chi2_counts(counts, n_draws * table.pmf,
                                  name=f"alias table {n_entries} entries", **LEVEL))


@pytest.mark.parametrize("n_entries", [10, 1000, 10_000])
def test_alias_table_implied_pmf(n_entries):
    """The table's own probabilities: P(i) = (prob_i + Σ_{alias_j = i} (1 − prob_j)) / n."""
    g = np.random.default_rng(n_entries + 1)
    w = 10.0 ** g.uniform(0, 3, n_entries)
    w[g.choice(n_entries, n_entries // 10 + 1, replace=False)] = 0
    t = AliasTable(w)
    prob = t.prob.astype(np.float64)
    implied = prob.copy()
    np.add.at(implied, t.alias, 1 - prob)
    implied /= n_entries
    np.testing.assert_allclose(implied, t.pmf, atol=1e-6 / n_entries)
    assert np.all(implied[w == 0] <= 1e-7 / n_entries)


def test_alias_table_zero_weights_never_drawn():
    g = np.random.default_rng(5)
    n = 1000
    w = 10.0 ** g.uniform(0, 3, n)
    zero = np.zeros(n, bool)
    zero[[0, 1, 500, n - 1]] = True
    zero[g.choice(n, 200, replace=False)] = True
    w[zero] = 0
    t = AliasTable(w)
    idx = t.sample(*stats.uniforms(2_000_000, 2, seed=6))
    assert not np.any(zero[idx]), np.flatnonzero(zero & (np.bincount(idx, minlength=n) > 0))
    # extreme uniforms too
    edge = np.float32([0.0, 1 - 2 ** -24])
    u1, u2 = np.meshgrid(np.concatenate((edge, np.arange(n, dtype=np.float32) / n)), edge)
    idx = t.sample(u1.ravel(), u2.ravel())
    assert not np.any(zero[idx])
    # a single positive weight
    one = np.zeros(10)
    one[7] = 2.0
    assert np.all(AliasTable(one).sample(*stats.uniforms(10_000, 2, seed=7)) == 7)


def test_alias_table_rejects_bad_weights():
    for bad in ([], [0, 0], [1, -1], [1, np.nan], [1, np.inf], [[1, 2]]):
        with pytest.raises(ValueError):
            AliasTable(np.asarray(bad, np.float64))


def test_selection_weights_semantics():
    power = np.array([1.0, 3.0, 6.0, 10.0])
    emitter = np.array([0, 0, 0, 1])           # a mesh of three triangles and a sphere
    share = np.array([0.2, 0.3, 0.5, 1.0])
    u = selection_weights(power, emitter, share, "uniform")
    np.testing.assert_allclose(u / u.sum(), [0.1, 0.15, 0.25, 0.5])
    p = selection_weights(power, emitter, share, "power")
    np.testing.assert_allclose(p / p.sum(), power / power.sum())
    # all black: power falls back to uniform
    z = selection_weights(np.zeros(4), emitter, share, "power")
    np.testing.assert_allclose(z / z.sum(), [0.1, 0.15, 0.25, 0.5])
    with pytest.raises(ValueError):
        selection_weights(power, emitter, share, "random")


# ============================================================================================
# Lights
# ============================================================================================
def sensor():
    return SensorDesc(fov=45.0, fov_axis="x", near_clip=1e-3, far_clip=1e3,
                      to_world=transform.lookat([0, 0, 5], [0, 0, 0], [0, 1, 0]),
                      width=8, height=8, spp=1, source=SRC)


def rect_light(center, half, radiance, facing_down=True):
    m = transform.translate(center) @ (transform.rotate([1, 0, 0], 180) if facing_down else np.eye(4)) \
        @ transform.scale([half[0], half[1], 1])
    return ShapeDesc("rectangle", m, SRC, emitter=EmitterDesc("area", SRC, radiance=np.full(3, radiance)))


def sphere_light(center, radius, radiance):
    return ShapeDesc("sphere", np.eye(4), SRC, emitter=EmitterDesc("area", SRC, radiance=np.full(3, radiance)),
                     center=np.asarray(center, np.float64), radius=float(radius))


def point_light(pos, intensity):
    return EmitterDesc("point", SRC, intensity=np.full(3, intensity), position=np.asarray(pos, np.float64))


def build(shapes, emitters=()):
    return Scene(SceneDescription("lights", sensor(), IntegratorDesc(), list(shapes), list(emitters)))


def solid_angle_triangle(p, a, b, c):
    """Van Oosterom & Strackee (1983): the solid angle of triangle abc seen from p."""
    a, b, c = a - p, b - p, c - p
    la, lb, lc = np.linalg.norm(a), np.linalg.norm(b), np.linalg.norm(c)
    num = abs(np.dot(a, np.cross(b, c)))
    den = la * lb * lc + np.dot(a, b) * lc + np.dot(a, c) * lb + np.dot(b, c) * la
    return 2 * np.arctan2(num, den)


def polygon_irradiance_factor(p, n, verts):
    """Lambert's formula: ∫_polygon cosθ dω = ½ Σ_edges γ_i (n · unit(v_i × v_{i+1})), the
    irradiance from a polygon of unit radiance (entirely above the tangent plane)."""
    v = [(q - p) / np.linalg.norm(q - p) for q in verts]
    total = 0.0
    for i in range(len(v)):
        a, b = v[i], v[(i + 1) % len(v)]
        cr = np.cross(a, b)
        gamma = np.arctan2(np.linalg.norm(cr), np.dot(a, b))
        total += gamma * np.dot(n, cr / np.linalg.norm(cr))
    return 0.5 * abs(total)


def rect_corners(center, half):
    cx, cy, cz = center
    hx, hy = half
    return [np.array([cx - hx, cy - hy, cz]), np.array([cx + hx, cy - hy, cz]),
            np.array([cx + hx, cy + hy, cz]), np.array([cx - hx, cy + hy, cz])]


def full(s, n):
    """The light sample with every per-sample field as an (N,) / (3, N) array (a sampler
    may return a scalar for a field that is the same for all, e.g. finite for one kind)."""
    out = []
    for name, value in zip(s._fields, s):
        value = np.asarray(value)
        shape = (3, n) if name in ("wi", "target", "Le") else (n,)
        out.append(np.broadcast_to(value, shape) if value.shape != shape else value)
    return type(s)(*out)


def draw(sampler, p, n, seed):
    us = stats.uniforms(n, 4, seed)
    pb = np.repeat(np.asarray(p, np.float64).reshape(3, 1), n, axis=1)
    return full(sampler.sample(pb, (us[0], us[1]), (us[2], us[3])), n)


@pytest.mark.parametrize("p", [[0.0, 0.0, 0.0], [1.3, -0.4, 0.2], [0.2, 0.1, 1.9]])
def test_triangle_light_solid_angle(p):
    """E[valid / pdf_ω] = the solid angle of the rectangle (Van Oosterom-Strackee), and
    E[valid · cosθ / pdf_ω] = its projected solid angle (Lambert's polygon formula)."""
    center, half = (0.1, 0.2, 2.0), (0.5, 0.7)
    scene = build([rect_light(center, half, 2.0)])
    ls = LightSampler(scene.lights)
    n = 400_000
    s = draw(ls, p, n, seed=1000 + int(10 * p[0]))
    p = np.asarray(p, np.float64)
    assert s.valid.all() and not s.delta.any() and s.finite.all()
    np.testing.assert_allclose(vec.length(s.wi), 1, atol=1e-6)
    # sampled points lie on the light (target is q pushed off the surface, toward p, by the
    # offset 2⁻¹⁹ · max|vertex coordinate| and by 2⁻¹⁹ of the distance τ from p to q);
    # light samples may be float32
    push = 2.0 ** -19 * (2.0 + vec.length(s.target - p[:, None]))
    np.testing.assert_allclose(s.target[2], center[2] - push, atol=1e-6)
    assert np.all(np.abs(s.target[0] - center[0]) <= half[0] + 1e-6)
    assert np.all(np.abs(s.target[1] - center[1]) <= half[1] + 1e-6)
    np.testing.assert_allclose(s.Le, 2.0)
    c = rect_corners(center, half)
    omega = solid_angle_triangle(p, c[0], c[1], c[2]) + solid_angle_triangle(p, c[0], c[2], c[3])
    inv = 1 / s.pdf
    stats.check(stats.t_test_mean(inv, omega, name=f"rectangle solid angle from {p}", **LEVEL))
    proj = polygon_irradiance_factor(p, np.array([0, 0, 1.0]), c)
    stats.check(stats.t_test_mean(s.wi[2] * inv, proj, name=f"rectangle projected solid angle {p}", **LEVEL))
    # pdf_light of the same point had a BSDF sample hit it
    q = s.target - np.array([[0], [0], [-1.0]]) * push
    dist = vec.length(q - p[:, None])
    cos_l = s.wi[2]                       # the light faces down: cosθy = wi · (0, 0, 1)
    np.testing.assert_allclose(ls.area.pdf_light(np.zeros(n, np.int64), None, dist, cos_l), s.pdf, rtol=1e-5)


def test_small_far_triangle_light():
    """A small far light: E[1/pdf] ≈ A cosθ / r²."""
    center, half = (3.0, 0.0, 40.0), (0.05, 0.05)
    scene = build([rect_light(center, half, 1.0)])
    ls = LightSampler(scene.lights)
    s = draw(ls, [0, 0, 0], 100_000, seed=31)
    r2 = 3.0 ** 2 + 40.0 ** 2
    approx = 4 * half[0] * half[1] * (40.0 / np.sqrt(r2)) / r2
    c = rect_corners(center, half)
    exact = solid_angle_triangle(np.zeros(3), c[0], c[1], c[2]) + solid_angle_triangle(np.zeros(3), c[0], c[2], c[3])
    assert abs(exact / approx - 1) < 1e-5
    stats.check(stats.t_test_mean(1 / s.pdf, exact, name="small far rectangle", **LEVEL))


def test_triangle_light_back_side_is_invalid():
    scene = build([rect_light((0, 0, 2.0), (0.5, 0.5), 1.0)])
    ls = LightSampler(scene.lights)
    s = draw(ls, [0.2, 0.1, 3.0], 10_000, seed=32)      # above a light that faces down
    assert not s.valid.any()
    assert np.all(s.Le == 0) and np.all(s.pdf == 0)


def cone_frame_sampler(ls, p, c, n):
    """Sampled directions of a sphere light expressed in a frame around the cone axis."""
    axis = (np.asarray(c, np.float64) - p) / np.linalg.norm(np.asarray(c, np.float64) - p)
    s_, t_ = transform.coordinate_system(axis)

    def sample(u1, u2, u3, u4):
        pb = np.repeat(p.reshape(3, 1), n, axis=1)
        out = full(ls.sample(pb, (u1, u2), (u3, u4)), n)
        local = np.stack((out.wi.T @ s_, out.wi.T @ t_, out.wi.T @ axis))
        return local, out.valid
    return sample


@pytest.mark.parametrize("dist,radius", [(1.1, 1.0), (3.0, 0.5), (10.0, 0.01), (2000.0, 1.0)])
def test_sphere_light_cone_sampling(dist, radius):
    """Directions toward a sphere light are uniform in the cone it subtends (χ² in the
    cone's rescaled coordinate), land on the visible cap, and the pdf is 1/(2π(1−cosθmax))."""
    c = np.array([0.3, -0.2, 0.5]) + dist * np.array([0.48, 0.6, 0.64])
    p = np.array([0.3, -0.2, 0.5])
    scene = build([sphere_light(c, radius, 3.0)])
    ls = LightSampler(scene.lights)
    sin2 = radius ** 2 / dist ** 2
    omc = sin2 / (1 + np.sqrt(1 - sin2))
    n = 200_000
    r = stats.chi2_test_2d(cone_frame_sampler(ls, p, c, n),
                           lambda w: np.full(np.shape(w)[1:], 1 / (2 * np.pi * omc)),
                           stats.cone_domain(omc), n=n, bins=(10, 20), dims=4,
                           seed=1100 + int(dist), name=f"sphere light cone d={dist} r={radius}",
                           **LEVEL)
    stats.check(r)
    s = draw(ls, p, 50_000, seed=1200 + int(dist))
    assert s.valid.all()
    np.testing.assert_allclose(s.pdf, 1 / (2 * np.pi * omc), rtol=1e-6)
    np.testing.assert_allclose(ls.spheres.pdf_light(np.zeros(1, np.int64), p.reshape(3, 1)), 1 / (2 * np.pi * omc), rtol=1e-6)
    np.testing.assert_allclose(s.Le, 3.0)
    # the points: on the sphere, pushed out by the offset δ of the sphere's coordinates and
    # by 2⁻¹⁹ of the shadow ray's length τ (the distance from p to the point on the sphere),
    # up to the float32 rounding of the sampled point (a few 2⁻²⁴ of its coordinates and of
    # τ), which is at most half the offset: every target lies outside the sphere
    off = 2.0 ** -19 * (np.abs(c).max() + radius)
    rel = s.target.astype(np.float64) - c[:, None]
    tau = vec.length(s.target - p[:, None]) / (1 + 2.0 ** -19)
    push = off + 2.0 ** -19 * tau
    assert np.all(np.abs(vec.length(rel) - (radius + push)) <= push / 2)
    cap = vec.dot(rel, (p - c)[:, None]) / (vec.length(rel) * np.linalg.norm(p - c))
    assert np.all(cap >= radius / dist - 1e-6), cap.min()
    # wi points at the sampled point (a float32 unit vector: to a few of its ulps)
    to = s.target - p[:, None]
    np.testing.assert_allclose(vec.dot(to, s.wi) / vec.length(to), 1.0, atol=4e-7)


def test_sphere_light_from_inside_is_invalid():
    scene = build([sphere_light([0, 0, 0], 1.0, 1.0)])
    ls = LightSampler(scene.lights)
    s = draw(ls, [0.1, 0.2, 0.3], 1000, seed=33)
    assert not s.valid.any() and np.all(s.Le == 0)
    assert np.all(ls.spheres.pdf_light(np.zeros(1, np.int64), np.array([[0.1], [0.2], [0.3]])) == 0)


def test_environment_light_sampling():
    scene = build([], [EmitterDesc("constant", SRC, radiance=np.array([1.0, 2.0, 3.0]))])
    ls = LightSampler(scene.lights)
    n = 200_000

    def sample(u1, u2, u3, u4):
        s = full(ls.sample(np.zeros((3, n)), (u1, u2), (u3, u4)), n)
        assert not s.finite.any() and s.valid.all()
        np.testing.assert_allclose(s.pdf, 1 / (4 * np.pi))
        np.testing.assert_allclose(s.Le, np.broadcast_to(np.array([[1.0], [2.0], [3.0]]), (3, n)))
        return s.wi
    r = stats.chi2_test_2d(sample, lambda w: np.full(np.shape(w)[1:], 1 / (4 * np.pi)),
                           stats.sphere_domain(), n=n, bins=(20, 20), dims=4, seed=34,
                           name="environment light", **LEVEL)
    stats.check(r)
    assert np.isclose(ls.environment.pdf_light(np.zeros(1, np.int64)), 1 / (4 * np.pi))


@pytest.mark.parametrize("policy", ["power", "uniform"])
def test_light_sampler_mixed_scene(policy):
    """A rectangle, a sphere and a point light: which light is picked follows the selection
    pmf, and the light sampler estimates the irradiance at a point without bias:
    E[Le cosθ / pdf] = L_rect·∫cos dω + π L_sph sin²θmax cosβ + I cosθ / r²."""
    center, half, L_rect = (0.0, 0.0, 2.0), (0.5, 0.5), 2.0
    c_sph, r_sph, L_sph = np.array([1.5, 0.0, 2.5]), 0.4, 5.0
    pt, I = np.array([-1.0, 1.0, 1.5]), 3.0
    scene = build([rect_light(center, half, L_rect), sphere_light(c_sph, r_sph, L_sph)],
                  [point_light(pt, I)])
    ls = LightSampler(scene.lights, policy)
    assert ls.count == 4
    # the selection weights by the documented rules
    area = 4 * half[0] * half[1]
    powers = np.array([L_rect * area / 2 * np.pi] * 2 + [L_sph * 4 * np.pi * r_sph ** 2 * np.pi, I * 4 * np.pi])
    pmf = powers / powers.sum() if policy == "power" else np.array([1 / 6, 1 / 6, 1 / 3, 1 / 3])
    np.testing.assert_allclose(ls.table.pmf, pmf, rtol=1e-9)
    n = 600_000
    p = np.zeros(3)
    s = draw(ls, p, n, seed=35 + (policy == "power"))
    on_sphere = np.abs(vec.length(s.target - c_sph[:, None]) - r_sph) < 1e-4
    kinds = np.where(s.delta, 2, np.where(on_sphere, 1, 0))
    counts = np.bincount(kinds, minlength=3)
    stats.check(stats.chi2_counts(counts, n * np.array([pmf[0] + pmf[1], pmf[2], pmf[3]]),
                                  name=f"light kinds picked ({policy})", **LEVEL))
    # the pdfs include the selection probability
    np.testing.assert_allclose(s.pdf[s.delta], pmf[3], rtol=1e-6)
    np.testing.assert_allclose(s.Le[:, s.delta], I / np.sum((pt - p) ** 2), rtol=1e-6)
    sin2 = r_sph ** 2 / np.sum((c_sph - p) ** 2)
    omc = sin2 / (1 + np.sqrt(1 - sin2))
    np.testing.assert_allclose(s.pdf[kinds == 1], pmf[2] / (2 * np.pi * omc), rtol=1e-6)
    # irradiance at p on a surface facing +z
    cos = np.maximum(s.wi[2], 0)
    est = np.where(s.valid, s.Le[0] * cos / np.where(s.pdf > 0, s.pdf, 1), 0)
    dc = np.linalg.norm(c_sph - p)
    E = (L_rect * polygon_irradiance_factor(p, np.array([0, 0, 1.0]), rect_corners(center, half))
         + np.pi * L_sph * sin2 * (c_sph[2] - p[2]) / dc
         + I * (pt[2] - p[2]) / np.linalg.norm(pt - p) ** 3)
    stats.check(stats.t_test_mean(est, E, name=f"irradiance from the light sampler ({policy})", **LEVEL))


# ============================================================================================
# Heavier variants (pytest -m slow): ten times the samples, for more power
# ============================================================================================
@pytest.mark.slow
@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("theta", THETAS + [88.0])
def test_slow_ggx_visible_normal_sampling(alpha, theta):
    n = 3_000_000
    g = GGX(alpha)
    v = local_dir(theta, 35.0)
    r = stats.chi2_test_2d(lambda u1, u2: g.sample_visible(batch(v, n), u1, u2),
                           lambda m: g.pdf_visible(v.reshape(3, 1), m), stats.ggx_domain(alpha),
                           n=n, bins=(32, 48), seed=3000 + int(theta) + int(1000 * alpha),
                           name=f"GGX visible normals α={alpha} θo={theta} (3M)", **LEVEL)
    stats.check(r)


@pytest.mark.slow
@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("theta", THETAS + [88.0])
def test_slow_roughconductor_sampling(alpha, theta):
    n = 3_000_000
    bsdf = rough(alpha, fresnel_none=True)
    wo = local_dir(theta, -50.0)
    r = stats.chi2_test_2d(rough_sampler(bsdf, wo, n),
                           lambda wi: bsdf.pdf(np.repeat(wo.reshape(3, 1), wi.shape[1], axis=1), wi),
                           stats.halfvector_domain(wo, alpha), n=n, bins=(32, 48), dims=3,
                           seed=4000 + int(theta) + int(1000 * alpha),
                           name=f"roughconductor α={alpha} θo={theta} (3M)", **LEVEL)
    stats.check(r)
