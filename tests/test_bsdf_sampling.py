"""Statistical tests of BSDF sampling: the GGX visible-normal distribution and the BSDFs'
sample() against their pdf() (χ², Nori-style), weight = eval / pdf, energy and the smooth
dielectric's reflection and refraction.
Fixed seeds; every test at the level stats.SAMPLING_LEVEL."""
from __future__ import annotations

import numpy as np
import pytest

from renderer import vec
from renderer.bsdfs import make_bsdf
from renderer.bsdfs.microfacet import GGX
from renderer.scene.description import BSDFDesc, Source

try:
    from . import stats
    from .test_fresnel import fresnel_dielectric_ref
except ImportError:            # tests/ is not a package: pytest puts it on sys.path
    import stats
    from test_fresnel import fresnel_dielectric_ref

LEVEL = stats.SAMPLING_LEVEL

SRC = Source("test_bsdf_sampling.py", 0, "test")


def local_dir(theta_deg, phi_deg=0.0):
    t, p = np.radians(theta_deg), np.radians(phi_deg)
    return np.array([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])


def batch(w, n):
    """A single direction repeated as an (3, n) float32 batch."""
    return np.repeat(np.asarray(w, np.float32).reshape(3, 1), n, axis=1)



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


def roughconductor_chi2(alpha, theta, n, bins, seed, label):
    """The rough conductor's sample() against its pdf() in wi, n samples at θo = theta,
    binned through the half vector (stretched GGX coordinates) so that every α is resolved.
    Samples that leave the hemisphere (weight 0) go to the remainder cell, which expects
    N·(1 − ∫pdf)."""
    bsdf = rough(alpha, fresnel_none=True)   # F does not change the pdf
    wo = local_dir(theta, -50.0)
    return stats.chi2_test_2d(rough_sampler(bsdf, wo, n),
                              lambda wi: bsdf.pdf(np.repeat(wo.reshape(3, 1), wi.shape[1], axis=1), wi),
                              stats.halfvector_domain(wo, alpha), n=n, bins=bins, dims=3,
                              seed=seed + int(theta) + int(1000 * alpha),
                              name=f"roughconductor α={alpha} θo={theta} ({label})", **LEVEL)


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("theta", THETAS)
def test_roughconductor_sampling_half_vector_bins(alpha, theta):
    """sample() against pdf() in half-vector bins (roughconductor_chi2)."""
    n = 300_000
    r = roughconductor_chi2(alpha, theta, n, (16, 24), 200, "half-vector bins")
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
    stats.check(roughconductor_chi2(alpha, theta, 3_000_000, (32, 48), 4000, "3M"))
