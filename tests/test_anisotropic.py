"""Anisotropic roughness (alpha_u, alpha_v) of roughconductor and roughdielectric.

* The distributions (renderer/bsdfs/microfacet.py): normalised (∫ D cosθm = 1, ∫ D_v = 1),
  equal to the isotropic ones when α_u = α_v, their samplers against their pdfs (χ²), and a
  negative control with α_u and α_v swapped.
* The BSDFs against Mitsuba 3's own eval / pdf for random direction pairs (the same <bsdf>
  loaded by both; Beckmann draws m ~ D cosθm where Mitsuba draws visible normals, so only
  its f is compared), their samplers against their pdfs (χ²), weight = eval / pdf.
* The loader: anisotropic only when alpha_u != alpha_v; roughplastic refuses alpha_u as
  Mitsuba 3 does.
* The shading frame of such scenes is Mitsuba's (s along dp/du), the others keep theirs;
  scenes/tests/anisotropic.xml against its converged Mitsuba 3 reference.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from renderer import Render, Settings, load_scene, metrics, vec
from renderer.bsdfs import make_bsdf
from renderer.bsdfs.microfacet import (AnisotropicBeckmann, AnisotropicGGX, Beckmann, GGX,
                                       make_distribution)
from renderer.errors import SceneError
from renderer.scene.loader import load_description

try:
    from . import stats
except ImportError:            # tests/ is not a package: pytest puts it on sys.path
    import stats
from test_bsdfs_against_mitsuba import (SCENE, eval_pdf_match_mitsuba, mitsuba_eval_pdf, ours,
                                        random_dirs, theirs)

ALPHA = 0.01
N_TESTS = 40
LEVEL = dict(alpha=ALPHA, n_tests=N_TESTS)

#: (α_u, α_v) pairs: mildly and strongly anisotropic, either way round
PAIRS = [(0.05, 0.3), (0.4, 0.1), (0.2, 0.6)]
THETAS = [0.0, 45.0, 80.0]


def local_dir(theta_deg, phi_deg=0.0):
    t, p = np.radians(theta_deg), np.radians(phi_deg)
    return np.array([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])


def batch(w, n):
    return np.repeat(np.asarray(w, np.float32).reshape(3, 1), n, axis=1)


def chart(au, av):
    """A stretched chart of the normals that resolves both widths of the lobe."""
    return stats.ggx_domain(float(np.sqrt(au * av)))


# ===================================================================== distributions ==

@pytest.mark.parametrize("cls", [AnisotropicGGX, AnisotropicBeckmann])
@pytest.mark.parametrize("au, av", PAIRS)
def test_projected_area_is_one(cls, au, av):
    d = cls(au, av)
    dom = chart(au, av)
    total = stats.integrate(stats.domain_density(dom, lambda m: d.D(m) * m[2]), dom.bounds,
                            bins=(16, 32), rtol=1e-6)
    assert abs(total - 1) < 2e-4, total


@pytest.mark.parametrize("au, av", PAIRS)
@pytest.mark.parametrize("theta", [0.0, 60.0, pytest.param(85.0, marks=pytest.mark.slow)])
def test_ggx_visible_normals_are_a_density(au, av, theta):
    d = AnisotropicGGX(au, av)
    v = local_dir(theta, 30.0).reshape(3, 1)
    dom = chart(au, av)
    total = stats.integrate(stats.domain_density(dom, lambda m: d.pdf_visible(v, m)),
                            dom.bounds, bins=(16, 32), rtol=1e-6)
    assert abs(total - 1) < 5e-4, total


@pytest.mark.parametrize("iso, aniso", [(GGX, AnisotropicGGX), (Beckmann, AnisotropicBeckmann)])
def test_equal_roughness_is_the_isotropic_distribution(iso, aniso):
    a, b = iso(0.27), aniso(0.27, 0.27)
    m = random_dirs(2000, 3)
    v = random_dirs(2000, 4)
    np.testing.assert_allclose(b.D(m), a.D(m), rtol=2e-4, atol=1e-20)   # float32 exp
    np.testing.assert_allclose(b.G1(v, m), a.G1(v, m), rtol=2e-5, atol=1e-7)
    u1, u2 = stats.uniforms(2000, 2, seed=5)
    np.testing.assert_allclose(b.sample(v, u1, u2), a.sample(v, u1, u2), atol=2e-5)
    # make_distribution gives the isotropic classes themselves without alpha_v
    assert type(make_distribution("ggx", 0.27)) is GGX
    assert type(make_distribution("beckmann", 0.27, 0.5)) is AnisotropicBeckmann


@pytest.mark.parametrize("au, av", PAIRS)
@pytest.mark.parametrize("theta", THETAS)
def test_ggx_visible_normal_sampling(au, av, theta):
    n = 300_000
    d = AnisotropicGGX(au, av)
    v = local_dir(theta, 35.0)
    r = stats.chi2_test_2d(lambda u1, u2: d.sample_visible(batch(v, n), u1, u2),
                           lambda m: d.pdf_visible(v.reshape(3, 1), m), chart(au, av), n=n,
                           bins=(16, 32), seed=10 + int(theta) + int(100 * au),
                           name=f"anisotropic GGX visible normals {au}/{av} θo={theta}", **LEVEL)
    stats.check(r)


@pytest.mark.parametrize("au, av", PAIRS)
def test_beckmann_normal_sampling(au, av):
    n = 300_000
    d = AnisotropicBeckmann(au, av)
    v = local_dir(40.0)
    r = stats.chi2_test_2d(lambda u1, u2: d.sample(batch(v, n), u1, u2),
                           lambda m: d.pdf(v.reshape(3, 1), m), chart(au, av), n=n,
                           bins=(16, 32), seed=20 + int(100 * au),
                           name=f"anisotropic Beckmann normals {au}/{av}", **LEVEL)
    stats.check(r)


def test_negative_control_swapped_roughness():
    """Visible normals of (0.1, 0.3) against the pdf of (0.3, 0.1) must be rejected."""
    n = 300_000
    v = local_dir(45.0, 35.0)
    r = stats.chi2_test_2d(lambda u1, u2: AnisotropicGGX(0.1, 0.3).sample_visible(batch(v, n), u1, u2),
                           lambda m: AnisotropicGGX(0.3, 0.1).pdf_visible(v.reshape(3, 1), m),
                           chart(0.1, 0.3), n=n, bins=(16, 32), seed=7,
                           name="NEGATIVE CONTROL GGX 0.1/0.3 vs 0.3/0.1", **LEVEL)
    stats.check_rejects(r)


# ============================================================================= BSDFs ==

def conductor(dist, au, av):
    return (f'<bsdf type="roughconductor" id="m"><string name="distribution" value="{dist}"/>'
            f'<float name="alpha_u" value="{au}"/><float name="alpha_v" value="{av}"/>'
            f'<string name="material" value="Cu"/></bsdf>')


def dielectric(dist, au, av):
    return (f'<bsdf type="roughdielectric" id="m"><string name="distribution" value="{dist}"/>'
            f'<float name="alpha_u" value="{au}"/><float name="alpha_v" value="{av}"/>'
            f'<float name="int_ior" value="1.5"/></bsdf>')


CASES = {f"{kind.__name__}_{dist}_{au}_{av}": (kind, dist, au, av)
         for kind in (conductor, dielectric) for dist in ("ggx", "beckmann")
         for au, av in [(0.05, 0.3), (0.4, 0.1)]}


@pytest.mark.parametrize("name", sorted(CASES))
def test_eval_and_pdf_match_mitsuba(name, tmp_path):
    kind, dist, au, av = CASES[name]
    mine = eval_pdf_match_mitsuba(kind(dist, au, av), tmp_path, (11, 12), kind is dielectric,
                                  pdf=dist == "ggx")
    assert isinstance(mine.dist, (AnisotropicGGX, AnisotropicBeckmann))


def test_a_few_directions_against_mitsuba(tmp_path):
    """Named directions across the lobe of brushed copper: along the grain, across it."""
    xml = conductor("ggx", 0.05, 0.3)
    mi, theirs_ = theirs(xml)
    mine = ours(xml, tmp_path)
    wo = np.stack([local_dir(40, 0), local_dir(40, 90), local_dir(40, 45), local_dir(70, 10)], 1)
    wi = np.stack([local_dir(42, 180), local_dir(50, 270), local_dir(30, 225), local_dir(65, 185)], 1)
    wo, wi = wo.astype(np.float32), wi.astype(np.float32)
    f_m, p_m = mitsuba_eval_pdf(mi, theirs_, wo, wi)
    f, p = mine.eval_pdf(wo, wi)
    np.testing.assert_allclose(f, f_m, rtol=1e-4)
    np.testing.assert_allclose(p, p_m, rtol=1e-4)
    # seen from above, 10° off the mirror direction along s (α_u = 0.05) the lobe has
    # fallen far lower than along t (α_v = 0.3)
    up = np.float32([[0], [0], [1]])
    f_s = mine.eval(up, local_dir(10, 0).astype(np.float32).reshape(3, 1))
    f_t = mine.eval(up, local_dir(10, 90).astype(np.float32).reshape(3, 1))
    assert f_s[0, 0] < 0.2 * f_t[0, 0]


def sampler(bsdf, wo, n):
    wob = batch(wo, n)

    def sample(u1, u2, u3):
        s = bsdf.sample(wob, u1, u2, u3)
        return s.wi, vec.max_component(s.weight) > 0

    def pdf(wi):
        return bsdf.pdf(np.repeat(np.asarray(wo, np.float32).reshape(3, 1), wi.shape[1], 1),
                        wi.astype(np.float32))
    return sample, pdf


@pytest.mark.parametrize("dist", ["ggx", "beckmann"])
@pytest.mark.parametrize("theta", [20.0, 70.0])
def test_roughconductor_sampling(dist, theta, tmp_path):
    bsdf = ours(conductor(dist, 0.2, 0.6), tmp_path)
    wo = local_dir(theta, -40.0)
    sample, pdf = sampler(bsdf, wo, 300_000)
    r = stats.chi2_test_2d(sample, pdf, stats.hemisphere_domain(), n=300_000, bins=(20, 40),
                           dims=3, seed=30 + int(theta),
                           name=f"anisotropic roughconductor {dist} θo={theta}", **LEVEL)
    stats.check(r)


@pytest.mark.parametrize("dist", ["ggx", "beckmann"])
@pytest.mark.parametrize("theta", [30.0, pytest.param(160.0, marks=pytest.mark.slow)])
def test_roughdielectric_sampling(dist, theta, tmp_path):
    """Reflection and refraction, from outside (θo = 30°) and inside (160°: total internal
    reflection makes its pdf slow to integrate, so it runs with -m slow).

    From inside, the pdf jumps along the critical angle: no cell crossing it meets the
    integrator's tolerance, so every such cell splits to the depth limit. The splits past
    depth 7 took 8 to 30 times as long as the rest of the test and move no bin's expected
    count by more than 1e-3 samples (measured against depth 9 for both distributions), against
    a Poisson deviation of at least √5 in every cell kept: the statistic (the same to 1e-4)
    and so the power are unchanged; a pdf of α_u 0.33 for samples of 0.3 is still rejected."""
    bsdf = ours(dielectric(dist, 0.3, 0.7), tmp_path)
    wo = local_dir(theta, 25.0)
    sample, pdf = sampler(bsdf, wo, 300_000)
    r = stats.chi2_test_2d(sample, pdf, stats.sphere_domain(), n=300_000, bins=(30, 40),
                           dims=3, seed=40 + int(theta), max_depth=7 if theta > 90 else 9,
                           name=f"anisotropic roughdielectric {dist} θo={theta}", **LEVEL)
    stats.check(r)


@pytest.mark.parametrize("name", sorted(CASES))
def test_weight_is_eval_over_pdf(name, tmp_path):
    kind, dist, au, av = CASES[name]
    bsdf = ours(kind(dist, au, av), tmp_path)
    n = 20_000
    wo = batch(local_dir(50.0, 60.0), n)
    s = bsdf.sample(wo, *stats.uniforms(n, 3, seed=50))
    ok = vec.max_component(s.weight) > 0
    assert ok.sum() > n // 4 and np.all(np.isfinite(s.weight))
    f, pdf = bsdf.eval_pdf(wo[:, ok], s.wi[:, ok])
    np.testing.assert_allclose(pdf, s.pdf[ok], rtol=2e-3)
    np.testing.assert_allclose(f / pdf, s.weight[:, ok], rtol=2e-3, atol=1e-6)


# ============================================================================ loader ==

def test_loader_reads_anisotropy(tmp_path):
    path = tmp_path / "scene.xml"
    path.write_text(SCENE.format(bsdf=conductor("ggx", 0.1, 0.3)))
    p = load_description(path).shapes[0].bsdf.params
    assert (p["alpha"], p["alpha_v"], p["distribution"]) == (0.1, 0.3, "ggx")
    path.write_text(SCENE.format(bsdf=conductor("ggx", 0.2, 0.2)))
    p = load_description(path).shapes[0].bsdf.params
    assert p["alpha"] == 0.2 and "alpha_v" not in p          # equal: isotropic
    assert type(make_bsdf(load_description(path).shapes[0].bsdf).dist) is GGX


def test_roughplastic_stays_isotropic(tmp_path):
    """Mitsuba 3's roughplastic refuses anisotropic roughness; so does PathLab."""
    path = tmp_path / "scene.xml"
    path.write_text(SCENE.format(bsdf='<bsdf type="roughplastic" id="m"><float name="alpha_u" '
                                      'value="0.1"/><float name="alpha_v" value="0.3"/></bsdf>'))
    with pytest.raises(SceneError, match="unknown parameter 'alpha_u' for bsdf 'roughplastic'"):
        load_description(path)


# ============================================ the frame and a scene against Mitsuba 3 ==

SCENE_DIR = Path(__file__).resolve().parent.parent / "scenes" / "tests"


def test_shading_frame_is_mitsubas():
    """In a scene with anisotropic roughness the local frame is Mitsuba's: s along dp/du
    made orthogonal to the shading normal (the ball's grain circles its axis, the plate's
    runs along its x), compared with Mitsuba's si.sh_frame for the same camera rays."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    path = SCENE_DIR / "anisotropic.xml"
    scene = load_scene(str(path))
    assert scene.tangent_frames
    cam = scene.camera()
    pixel = np.arange(0, cam.width * cam.height, 37)
    half = np.full(len(pixel), 0.5, np.float32)
    o, d, tfar = cam.generate_rays(pixel, half, half)
    prim, u, v, t = scene.intersect(o, d, tfar)
    hit = np.flatnonzero(prim >= 0)
    surf = scene.surface(prim[hit], u[hit], v[hit], t[hit], o[:, hit], d[:, hit])
    s, tt = vec.tangent_frame(surf.ns, surf.dpdu)
    theirs_ = mi.load_file(str(path))
    checked = 0
    for k, j in enumerate(hit):
        si = theirs_.ray_intersect(mi.Ray3f(mi.Point3f(*map(float, o[:, j])),
                                            mi.Vector3f(*map(float, d[:, j]))))
        if not si.is_valid() or si.shape.bsdf() is None:
            continue
        n_m = np.array(si.sh_frame.n)
        if np.dot(n_m, surf.ns[:, k]) < 0.999:      # another shape (the light, an edge)
            continue
        np.testing.assert_allclose(s[:, k], np.array(si.sh_frame.s), atol=2e-3)
        np.testing.assert_allclose(tt[:, k], np.array(si.sh_frame.t), atol=2e-3)
        checked += 1
    assert checked > 40


def test_isotropic_scenes_keep_their_frame():
    """Only scenes with anisotropic roughness change frame: the others' images stay the
    same for a seed (the built-in scenes, a textured one)."""
    assert not load_scene(str(SCENE_DIR.parent / "cbox.xml")).tangent_frames
    assert not load_scene(str(SCENE_DIR / "materials.xml")).tangent_frames


def test_brushed_metals_match_mitsuba():
    """scenes/tests/anisotropic.xml (turned aluminium, GGX; brushed copper, Beckmann) at
    64 spp against Mitsuba 3's converged render: the masked mean within 0.5 %, relMSE at
    most 1.5x Mitsuba's own at 64 spp. The same scene shaded in vec.onb's frame (the
    roughness turned the wrong way) fails the mean test."""
    meta = json.loads((SCENE_DIR / "references" / "anisotropic.json").read_text())
    ref = np.load(SCENE_DIR / "references" / "anisotropic.npy")
    scene = load_scene(str(SCENE_DIR / "anisotropic.xml"))
    settings = Settings(estimator="mis", light_selection="uniform", seed=7)
    with Render(scene, settings) as r:
        r.step(64)
        res = metrics.check(r.mean(), ref, mitsuba_relmse=meta["mitsuba_relmse"]["64"])
    print(res.report())
    assert res.passed, res.report()
    with Render(scene, settings.replace(threads=1)) as r:    # (this process's tracer, changed)
        r.tracer.tangent_frames = False
        r.step(64)
        wrong = metrics.check(r.mean(), ref, mitsuba_relmse=meta["mitsuba_relmse"]["64"])
    print(wrong.report())
    assert not wrong.passed
