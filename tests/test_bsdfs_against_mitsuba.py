"""The BSDFs of the published-scene plugins: plastic, roughplastic, roughdielectric,
thindielectric, Beckmann roughconductor, named conductors, α = 0.

* Against Mitsuba 3 itself (skipped without the `mitsuba` package): the same <bsdf> element
  loaded by both, f·cosθ and the pdf compared on random direction pairs, and the sampled
  delta lobes' weights.
* χ² tests of every new sampling routine (tests/stats.py) against the BSDF's own pdf, the
  delta lobes counted in the remainder cell (their probability is what the smooth pdf lacks).
* Each sample's weight is f·cosθ / p of the same pair (eval / pdf), and E[weight] is the
  albedo ∫ f cosθ dω (the integral of eval).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from renderer import Render, Settings, load_scene, metrics, vec
from renderer.bsdfs import make_bsdf
from renderer.bsdfs.conductors import CONDUCTORS
from renderer.bsdfs.microfacet import Beckmann
from renderer.errors import SceneError
from renderer.scene.loader import load_description

try:
    from . import stats
except ImportError:
    import stats

ALPHA = 0.01
N_TESTS = 120
LEVEL = dict(alpha=ALPHA, n_tests=N_TESTS)

SCENE = """<?xml version="1.0"?>
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>
        <integer name="height" value="4"/><rfilter type="box"/></film></sensor>
    {bsdf}
    <shape type="sphere"><ref id="m"/></shape>
</scene>"""

#: <bsdf> elements (id "m") that both renderers load
BSDFS = {
    "plastic": """<bsdf type="plastic" id="m"><rgb name="diffuse_reflectance" value="0.7, 0.2, 0.1"/>
                  <float name="int_ior" value="1.5"/></bsdf>""",
    "plastic_nonlinear": """<bsdf type="plastic" id="m"><boolean name="nonlinear" value="true"/>
                  <rgb name="specular_reflectance" value="0.8, 0.9, 1"/></bsdf>""",
    "roughplastic_ggx": """<bsdf type="roughplastic" id="m"><string name="distribution" value="ggx"/>
                  <float name="alpha" value="0.2"/><rgb name="diffuse_reflectance" value="0.1, 0.3, 0.8"/></bsdf>""",
    "roughplastic_beckmann": """<bsdf type="roughplastic" id="m"><float name="alpha" value="0.4"/>
                  <string name="int_ior" value="diamond"/></bsdf>""",
    "roughdielectric_ggx": """<bsdf type="roughdielectric" id="m"><string name="distribution" value="ggx"/>
                  <float name="alpha" value="0.2"/><float name="int_ior" value="1.5"/></bsdf>""",
    "roughdielectric_beckmann": """<bsdf type="roughdielectric" id="m"><float name="alpha" value="0.35"/>
                  <rgb name="specular_transmittance" value="0.9, 0.8, 0.7"/></bsdf>""",
    "roughconductor_beckmann": """<bsdf type="roughconductor" id="m"><string name="distribution" value="beckmann"/>
                  <float name="alpha" value="0.25"/><string name="material" value="Au"/></bsdf>""",
    "roughconductor_default": """<bsdf type="roughconductor" id="m"><string name="material" value="Cu"/></bsdf>""",
    "roughconductor_alpha0": """<bsdf type="roughconductor" id="m"><string name="distribution" value="ggx"/>
                  <float name="alpha" value="0"/><string name="material" value="Al"/></bsdf>""",
}
DELTA = {
    "thindielectric": """<bsdf type="thindielectric" id="m"><float name="int_ior" value="1.7"/></bsdf>""",
    "conductor_Cr": """<bsdf type="conductor" id="m"><string name="material" value="Cr"/></bsdf>""",
    "plastic": BSDFS["plastic"],
}
TWO_SIDED = {"roughdielectric_ggx", "roughdielectric_beckmann"}
#: Beckmann normals are drawn from D(m) cosθm, Mitsuba draws the visible ones: the same f,
#: another pdf (each checked against its own sampler by the χ² tests below)
OWN_PDF = {"roughplastic_beckmann", "roughdielectric_beckmann", "roughconductor_beckmann",
           "roughconductor_default"}
#: Mitsuba tabulates roughplastic's coating transmittance under its exact Beckmann masking,
#: PathLab under the rational fit of G1 that both evaluate elsewhere (< 0.35 % apart)
RTOL = {"roughplastic_beckmann": 1e-2}


def ours(xml, tmp_path):
    path = tmp_path / "scene.xml"
    path.write_text(SCENE.format(bsdf=xml))
    return make_bsdf(load_description(path).shapes[0].bsdf)


def random_dirs(n, seed, lower=False):
    g = np.random.default_rng(seed)
    w = g.normal(size=(3, n))
    w /= np.linalg.norm(w, axis=0)
    if not lower:
        w[2] = np.abs(w[2])
    return w.astype(np.float32)


def theirs(xml):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    return mi, mi.load_string(SCENE.format(bsdf=xml)).shapes()[0].bsdf()


def mitsuba_eval_pdf(mi, bsdf, wo, wi, uv=None):
    """Mitsuba's f·cosθ and pdf of the pairs (wo, wi) in the frame (1, 0, 0), (0, 1, 0),
    (0, 0, 1) (dp/du, dp/dv along x and y), at texture coordinates uv (2, n) if given."""
    ctx = mi.BSDFContext()
    f, p = np.zeros((3, wo.shape[1])), np.zeros(wo.shape[1])
    for j in range(wo.shape[1]):
        si = mi.SurfaceInteraction3f()
        si.wi = mi.Vector3f(*map(float, wo[:, j]))
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        si.n = mi.Normal3f(0, 0, 1)
        si.dp_du, si.dp_dv = mi.Vector3f(1, 0, 0), mi.Vector3f(0, 1, 0)
        if uv is not None:
            si.uv = mi.Point2f(*map(float, uv[:, j]))
        w = mi.Vector3f(*map(float, wi[:, j]))
        f[:, j] = np.array(bsdf.eval(ctx, si, w))
        p[j] = bsdf.pdf(ctx, si, w)
    return f, p


def eval_pdf_match_mitsuba(xml, tmp_path, seeds, two_sided, rtol=2e-3, pdf=True,
                           textured=False):
    """Our f·cosθ (and pdf) against Mitsuba 3's for the same <bsdf> element on 400 random
    pairs, away from grazing angles and from the sharpest lobe peaks (float32 on both
    sides); `textured`: each pair at its own random uv (our BSDF at those hits, BSDF.at,
    in the frame x = dp/du, y = dp/dv, z = n); returns our BSDF (at the hits)."""
    mi, theirs_ = theirs(xml)
    mine = ours(xml, tmp_path)
    n = 400
    wo, wi = random_dirs(n, seeds[0], lower=two_sided), random_dirs(n, seeds[1], lower=two_sided)
    uv = np.random.default_rng(seeds[0] + 100).random((2, n)).astype(np.float32) if textured else None
    if textured:
        mine = mine.at(flat_where(uv))
    f_m, p_m = mitsuba_eval_pdf(mi, theirs_, wo, wi, uv)
    f, p = mine.eval_pdf(wo, wi)
    keep = (np.abs(wo[2]) > 0.05) & (np.abs(wi[2]) > 0.05) & (f_m.max(0) < 1e3)
    assert keep.sum() > n // 2
    np.testing.assert_allclose(f[:, keep], f_m[:, keep], rtol=rtol, atol=1e-5)
    if pdf:
        np.testing.assert_allclose(p[keep], p_m[keep], rtol=2e-3, atol=1e-5)
    return mine


def flat_where(uv):
    """The hits of a flat surface at uv (2, n): the frame x, y, z = dp/du, dp/dv, n."""
    from renderer.textures import Where
    n = uv.shape[1]
    axis = lambda k: np.repeat(np.eye(3, dtype=np.float32)[:, k:k + 1], n, axis=1)  # noqa: E731
    return Where(uv, {}, axis(0), axis(1), axis(2), axis(2), axis(0), axis(1))


# ============================================================= against Mitsuba 3 ==

@pytest.mark.parametrize("name", sorted(BSDFS))
def test_eval_and_pdf_match_mitsuba(name, tmp_path):
    eval_pdf_match_mitsuba(BSDFS[name], tmp_path, (1, 2), name in TWO_SIDED,
                           rtol=RTOL.get(name, 2e-3), pdf=name not in OWN_PDF)


@pytest.mark.parametrize("name", sorted(DELTA))
def test_delta_lobes_match_mitsuba(name, tmp_path):
    """The delta lobes' sampled weights (and, for the thin pane, the choice) as Mitsuba's."""
    mi, theirs_ = theirs(DELTA[name])
    mine = ours(DELTA[name], tmp_path)
    n = 200
    wo = random_dirs(n, 3, lower=name == "thindielectric")
    g = np.random.default_rng(4)
    u1, u2, u3 = (g.random(n, dtype=np.float32) for _ in range(3))
    s = mine.sample(wo, u1, u2, u3)
    ctx = mi.BSDFContext()
    for j in np.flatnonzero(s.delta):
        si = mi.SurfaceInteraction3f()
        si.wi = mi.Vector3f(*map(float, wo[:, j]))
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        bs, w = theirs_.sample(ctx, si, float(u3[j]), mi.Point2f(float(u1[j]), float(u2[j])))
        np.testing.assert_allclose(np.array(bs.wo), s.wi[:, j], atol=1e-5)
        np.testing.assert_allclose(np.array(w), s.weight[:, j], rtol=1e-4, atol=1e-6)
        np.testing.assert_allclose(bs.pdf, s.pdf[j], rtol=1e-4)
    assert s.delta.sum() > 10


@pytest.mark.parametrize("material", ["Au", "Ag", "Al", "Cu", "Cr", "W", "TiN", "a-C"])
def test_named_conductors_are_mitsubas(material, tmp_path):
    xml = f'<bsdf type="conductor" id="m"><string name="material" value="{material}"/></bsdf>'
    mi, theirs_ = theirs(xml)
    params = mi.traverse(theirs_)
    eta, k = CONDUCTORS[material]
    np.testing.assert_allclose(eta, [params["eta.value"][i] for i in range(3)], rtol=1e-6)
    np.testing.assert_allclose(k, [params["k.value"][i] for i in range(3)], rtol=1e-6)
    desc = load_description(_write(tmp_path, xml)).shapes[0].bsdf
    np.testing.assert_allclose(desc.params["eta"], eta)


def _write(tmp_path, xml):
    path = tmp_path / "scene.xml"
    path.write_text(SCENE.format(bsdf=xml))
    return path


def test_unknown_material_is_refused(tmp_path):
    xml = '<bsdf type="conductor" id="m"><string name="material" value="Unobtainium"/></bsdf>'
    with pytest.raises(SceneError, match="unknown conductor material 'Unobtainium'.*Au"):
        load_description(_write(tmp_path, xml))


def test_half_anisotropic_roughness_is_refused_clearly(tmp_path):
    """alpha_u without alpha_v (anisotropic roughness itself is supported:
    tests/test_anisotropic.py)."""
    xml = """<bsdf type="roughdielectric" id="m"><float name="alpha_u" value="0.1"/></bsdf>"""
    with pytest.raises(SceneError, match="both alpha_u and alpha_v must be given"):
        load_description(_write(tmp_path, xml))


# ========================================================================= sampling ==

def sampler(bsdf, wo, n):
    wob = np.repeat(np.asarray(wo, np.float32).reshape(3, 1), n, axis=1)

    def sample(u1, u2, u3):
        s = bsdf.sample(wob, u1, u2, u3)
        valid = (vec.max_component(s.weight) > 0) & ~s.delta
        return s.wi, valid
    return sample, (lambda wi: bsdf.pdf(np.repeat(np.asarray(wo, np.float64).reshape(3, 1),
                                                  wi.shape[1], axis=1).astype(np.float32),
                                        wi.astype(np.float32)))


def local_dir(theta_deg, phi_deg=0.0):
    t, p = np.radians(theta_deg), np.radians(phi_deg)
    return np.array([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])


SLOW = pytest.mark.slow
REFLECTION_CASES = [(name, theta) for name in ["plastic", "roughplastic_ggx", "roughplastic_beckmann",
                                               "roughconductor_beckmann", "roughconductor_default"]
                    for theta in [10.0, 60.0, 85.0]]


@pytest.mark.parametrize("name, theta", [
    pytest.param(*c, marks=SLOW) if c == ("roughconductor_default", 10.0) else c
    for c in REFLECTION_CASES])
def test_reflection_sampling_chi2(name, theta, tmp_path):
    bsdf = ours(BSDFS[name], tmp_path)
    n = 300_000
    wo = local_dir(theta, 30.0)
    fn, pdf = sampler(bsdf, wo, n)
    r = stats.chi2_test_2d(fn, pdf, stats.hemisphere_domain(), n=n, bins=(20, 40), dims=3,
                           seed=700 + int(theta), name=f"{name} θo={theta}", **LEVEL)
    stats.check(r)


@pytest.mark.parametrize("alpha", [1e-4, 0.02, 0.25, 0.9])
@pytest.mark.parametrize("theta", [0.0, 20.0, 70.0, 89.0])
def test_beckmann_normals_chi2(alpha, theta):
    """m ~ D(m) cosθm, in the stretched coordinates that resolve every α."""
    b = Beckmann(alpha)
    n = 200_000
    v = np.repeat(local_dir(theta).astype(np.float32).reshape(3, 1), n, axis=1)
    r = stats.chi2_test_2d(lambda u1, u2: b.sample(v, u1, u2),
                           lambda m: b.pdf(v[:, :1], m.astype(np.float32)),
                           stats.ggx_domain(alpha), n=n, bins=(16, 24), seed=800 + int(theta),
                           name=f"Beckmann α={alpha} θ={theta}", **LEVEL)
    stats.check(r)


def test_beckmann_negative_control():
    b, wrong = Beckmann(0.3), Beckmann(0.33)
    n = 200_000
    v = np.repeat(local_dir(30).astype(np.float32).reshape(3, 1), n, axis=1)
    r = stats.chi2_test_2d(lambda u1, u2: b.sample(v, u1, u2),
                           lambda m: wrong.pdf(v[:, :1], m.astype(np.float32)),
                           stats.ggx_domain(0.3), n=n, bins=(16, 24), seed=9, **LEVEL)
    stats.check_rejects(r)


@pytest.mark.parametrize("name, theta", [
    ("roughdielectric_ggx", 15.0), ("roughdielectric_ggx", 60.0),
    pytest.param("roughdielectric_ggx", 120.0, marks=SLOW),
    pytest.param("roughdielectric_ggx", 170.0, marks=SLOW),
    ("roughdielectric_beckmann", 15.0), ("roughdielectric_beckmann", 60.0),
    ("roughdielectric_beckmann", 120.0),
    pytest.param("roughdielectric_beckmann", 170.0, marks=SLOW)])
def test_roughdielectric_sampling_chi2(name, theta, tmp_path):
    """Reflection and refraction together, over the whole sphere, from either side (θo > 90°:
    from inside, where total internal reflection takes a part of the lobe).

    From inside, the pdf jumps along the critical angle and every bin crossing it splits to
    the integrator's depth limit: depth 7 instead of 9 (3 to 10 times faster) moves no
    expected count by more than 0.01 samples (measured for every case here), against a Poisson
    deviation of at least √5 in every cell kept, so the statistic (the same to 0.003) and the
    test's power are unchanged; a pdf of α 0.385 for samples of 0.35 is still rejected."""
    bsdf = ours(BSDFS[name], tmp_path)
    n = 400_000
    fn, pdf = sampler(bsdf, local_dir(theta, 40.0), n)
    r = stats.chi2_test_2d(fn, pdf, stats.sphere_domain(), n=n, bins=(30, 40), dims=3,
                           seed=900 + int(theta), max_depth=7 if theta > 90 else 9,
                           name=f"{name} θo={theta}", **LEVEL)
    stats.check(r)


# ================================================================ weight and albedo ==

@pytest.mark.parametrize("name", sorted(BSDFS))
def test_weight_is_eval_over_pdf(name, tmp_path):
    bsdf = ours(BSDFS[name], tmp_path)
    n = 20_000
    wo = random_dirs(n, 5, lower=name in TWO_SIDED)
    s = bsdf.sample(wo, *stats.uniforms(n, 3, seed=11))
    assert np.all(np.isfinite(s.weight)) and np.all(s.weight >= 0) and np.all(s.pdf >= 0)
    smooth = (vec.max_component(s.weight) > 0) & ~s.delta & (np.abs(wo[2]) > 0.05)
    f, p = bsdf.eval_pdf(wo[:, smooth], s.wi[:, smooth])
    ok = p > 1e-3
    assert ok.mean() > 0.9
    # at α = 1e-4 the half vector rebuilt from float32 wo + wi moves D by a little
    rtol = 1e-2 if name == "roughconductor_alpha0" else 2e-3
    np.testing.assert_allclose(s.pdf[smooth][ok], p[ok], rtol=rtol)
    np.testing.assert_allclose(s.weight[:, smooth][:, ok], f[:, ok] / p[ok], rtol=max(rtol, 5e-3),
                               atol=1e-5)


# ====================================================== the scene against Mitsuba 3 ==

SCENE_DIR = Path(__file__).resolve().parent.parent / "scenes" / "tests"


def test_materials_scene_passes_the_reference_check():
    """scenes/tests/materials.xml (a ball of every new material) at 64 spp against Mitsuba 3's
    converged render: image mean within 0.5 %, relMSE at most 1.5x Mitsuba's own at 64 spp.
    Lights are picked uniformly, as Mitsuba does."""
    meta = json.loads((SCENE_DIR / "references" / "materials.json").read_text())
    ref = np.load(SCENE_DIR / "references" / "materials.npy")
    with Render(load_scene(str(SCENE_DIR / "materials.xml")),
                Settings(estimator="mis", light_selection="uniform", seed=7)) as r:
        r.step(64)
        image = r.mean()
    res = metrics.check(image, ref, mitsuba_relmse=meta["mitsuba_relmse"]["64"])
    print(res.report())
    assert res.passed, res.report()


EXTREME = {**BSDFS, **DELTA,
           "roughdielectric_alpha1": """<bsdf type="roughdielectric" id="m"><float name="alpha" value="1"/></bsdf>""",
           "roughplastic_alpha0": """<bsdf type="roughplastic" id="m"><string name="distribution" value="ggx"/>
                  <float name="alpha" value="0"/></bsdf>""",
           "plastic_black": """<bsdf type="plastic" id="m"><float name="diffuse_reflectance" value="0"/>
                  <float name="specular_reflectance" value="0"/></bsdf>"""}


@pytest.mark.parametrize("name", sorted(EXTREME))
def test_extreme_directions_and_numbers_stay_finite(name, tmp_path):
    """Normal and grazing (cosθ = 0) directions from both sides, u at 0 and just below 1:
    weights, pdfs and f·cosθ finite and ≥ 0."""
    bsdf = ours(EXTREME[name], tmp_path)
    edge = np.array([[0, 0, 1], [0, 0, -1], [1, 0, 0], [0, -1, 0], [0.6, 0, 0.8], [0.6, 0, -0.8],
                     [1, 0, 1e-7], [1, 0, -1e-7]], np.float32).T
    edge /= np.linalg.norm(edge, axis=0)
    us = np.array([0, 0.5, np.nextafter(np.float32(1), np.float32(0))], np.float32)
    u1, u2, u3 = (a.ravel() for a in np.meshgrid(us, us, us, indexing="ij"))
    k = len(u1)
    wo = np.repeat(edge, k, axis=1)
    u1, u2, u3 = (np.tile(a, edge.shape[1]) for a in (u1, u2, u3))
    s = bsdf.sample(wo, u1, u2, u3)
    f, p = bsdf.eval_pdf(wo, np.roll(wo, 5, axis=1)) if not bsdf.is_delta else (s.weight, s.pdf)
    for a in (s.weight, s.pdf, f, p):
        assert np.all(np.isfinite(a)) and np.all(a >= 0), name
    assert np.all(np.isfinite(s.wi))


# ============================================================ kernels shared by materials ==

def test_rough_conductors_differing_only_in_alpha_share_one_kernel(tmp_path):
    """Materials (renderer/materials.py): rough conductors of one metal and distribution that
    differ only in α (the Veach plates) share one kernel, which takes α per path; each path's
    sample, f·cosθ and pdf are then bit for bit those of its own material's BSDF. Another
    metal, another distribution or an anisotropic roughness keeps a kernel of its own."""
    from renderer.materials import Materials

    def rough(alpha, extra='<string name="material" value="none"/>', dist="ggx"):
        return (f'<bsdf type="roughconductor"><string name="distribution" value="{dist}"/>'
                f'<float name="alpha" value="{alpha}"/>{extra}</bsdf>')
    elements = [rough(0.3), rough(0.12), rough(0.04), rough(0.01), rough(0, dist="ggx"),
                rough(0.3, '<string name="material" value="Au"/>'),
                rough(0.25, dist="beckmann"), rough(0.5, dist="beckmann"),
                ('<bsdf type="roughconductor"><float name="alpha_u" value="0.1"/>'
                 '<float name="alpha_v" value="0.3"/></bsdf>'),
                '<bsdf type="diffuse"/>']
    path = tmp_path / "scene.xml"
    path.write_text(SCENE.format(bsdf="").replace(
        '<shape type="sphere"><ref id="m"/></shape>',
        "".join(f'<shape type="sphere">{e}</shape>' for e in elements)))
    descs = [s.bsdf for s in load_description(path).shapes]
    bsdfs = [make_bsdf(d) for d in descs]
    mats = Materials(descs, bsdfs, list(range(len(descs))), "cosine")
    kernel = mats.kernel_of_material
    assert len(set(kernel[:5])) == 1 and kernel[0] in mats.param_kernels     # the five GGX plates
    assert kernel[6] == kernel[7] and kernel[6] in mats.param_kernels         # the two Beckmann
    assert len(set(kernel[[0, 5, 6, 8, 9]])) == 5 and len(mats.kernels) == 5

    n = 4000
    g = np.random.default_rng(11)
    material = g.integers(0, len(descs), n).astype(np.int32)
    wo, wi = random_dirs(n, 1), random_dirs(n, 2)
    u1, u2, u3 = g.random((3, n), np.float32)
    groups = mats.groups(material)
    got = mats.sample(groups, wo, u1, u2, u3, None)
    at = mats.smooth(groups, n)
    sel = np.arange(n)[at.sel]                  # the paths in the order eval takes them
    f, pdf = mats.eval(at, wo, wi[:, sel], None, with_pdf=True)
    for m, bsdf in enumerate(bsdfs):
        on = np.flatnonzero(material == m)
        want = bsdf.sample(wo[:, on], u1[on], u2[on], u3[on])
        for field in ("wi", "weight", "pdf", "delta"):
            np.testing.assert_array_equal(getattr(got, field)[..., on], getattr(want, field),
                                          err_msg=f"{field} of material {m}")
        where = np.flatnonzero(np.isin(sel, on))
        f_want, pdf_want = bsdf.eval_pdf(wo[:, on], wi[:, on])
        np.testing.assert_array_equal(f[:, where], f_want, err_msg=f"f of material {m}")
        np.testing.assert_array_equal(pdf[where], pdf_want, err_msg=f"pdf of material {m}")
