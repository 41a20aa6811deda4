"""Numerical reliability: energy never grows at a scattering event, every estimator converges
to the same image, and random scenes render the same image however they are scaled or moved.

* Throughput: for every BSDF (each alone and inside twosided) with extreme parameters
  (GGX alpha from 1e-4 to 1, IOR from 1.0001 to 3, conductors with eta and k from 0 to 10),
  over outgoing directions from normal incidence to 1e-7 of grazing, on both sides, every
  sample weight f·cosθ/pdf is finite, non-negative and has max component ≤ 1 + 1e-5. The
  exceptions are what the physics asks for: uniform-hemisphere sampling of a Lambertian
  surface has weight 2ρcosθ (up to 2ρ; its mean is ρ), and a dielectric's refraction
  carries the radiance factor 1/η²; its η²-compensated weight, weight × η_it² (the
  transmittance T, the quantity importance transport would carry), is ≤ 1. The directional
  albedo, the mean weight, is ≤ 1 for every BSDF and every direction.
* Estimators agree: bsdf, nee and mis (both heuristics, both hemispheres) render random
  scenes and the built-in scenes to the same image mean; a z-test with each render's own
  per-pixel standard error, Bonferroni-corrected. A negative control (a depth limit) shows
  the test rejects a real difference.
* Invariance: random scenes scaled by 1e-3 or 1e3 or moved by 1e4 render the same image
  mean (the Cornell box case is in test_robustness.py).

The closed-form furnace, point-light and area-light tests are in test_closed_forms.py.
The heavy parts (more directions, more scenes, more samples) are marked slow.
"""
from __future__ import annotations

import zlib

import numpy as np
import pytest

from renderer import Render, Settings
from renderer.scene import transform as T
from renderer.bsdfs import make_bsdf
from renderer.scene.description import (BSDFDesc, EmitterDesc, IntegratorDesc, MeshData,
                                  SceneDescription, SensorDesc, ShapeDesc, Source)
from renderer.scene.loader import load_description
from renderer.scene.compile import Scene

from conftest import SCENES
from scenegen import transformed

SRC = Source("<reliability>", 1, "test")
TOL = 1e-5


# ======================================================================= throughput ==

ALPHAS = [1e-4, 1e-3, 0.01, 0.3, 0.999, 1.0]
IORS = [1.0001, 1.01, 1.33, 1.5, 2.4, 3.0]
CONDUCTORS = [(0.0, 1.0), (0.2, 3.9), (1.0, 0.0), (0.2, 0.0), (3.0, 10.0), (0.05, 10.0),
              (10.0, 0.0)]


def desc(kind, **params):
    return BSDFDesc(kind, params, SRC)


def bsdf_cases():
    """(id, BSDFDesc, hemisphere, kind) for every BSDF with extreme parameters."""
    cases = []
    for rho in (1.0, 0.5, 0.0):
        for hemi in ("cosine", "uniform"):
            cases.append((f"diffuse-{rho}-{hemi}", desc("diffuse", reflectance=np.full(3, rho)), hemi))
    for a in ALPHAS:
        for fn in (True, False):
            cases.append((f"rough-a{a}-{'none' if fn else 'fresnel'}", desc(
                "roughconductor", alpha=a, eta=np.array([0.2, 0.9, 1.1]), k=np.array([3.9, 2.4, 2.2]),
                specular_reflectance=np.ones(3), fresnel_none=fn), "cosine"))
        for eta, k in CONDUCTORS:
            cases.append((f"rough-a{a}-eta{eta}-k{k}", desc(
                "roughconductor", alpha=a, eta=np.full(3, eta), k=np.full(3, k),
                specular_reflectance=np.ones(3), fresnel_none=False), "cosine"))
    for eta, k in CONDUCTORS:
        cases.append((f"mirror-eta{eta}-k{k}", desc(
            "conductor", eta=np.full(3, eta), k=np.full(3, k), specular_reflectance=np.ones(3),
            fresnel_none=False), "cosine"))
    cases.append(("mirror-none", desc("conductor", eta=np.zeros(3), k=np.ones(3),
                                      specular_reflectance=np.ones(3), fresnel_none=True), "cosine"))
    for n in IORS:
        for ext in (1.0, n * n):            # ext_ior > int_ior too: the rarer side is inside
            cases.append((f"glass-{n}-ext{ext:g}", desc(
                "dielectric", int_ior=n, ext_ior=ext, specular_reflectance=np.ones(3),
                specular_transmittance=np.ones(3)), "cosine"))
    nested = [c for c in cases if c[1].type != "dielectric"]
    for ident, d, hemi in nested[:: 3]:
        cases.append((f"twosided-{ident}", BSDFDesc("twosided", {}, SRC, nested=[d]), hemi))
    cases.append(("twosided-pair", BSDFDesc("twosided", {}, SRC, nested=[
        desc("diffuse", reflectance=np.ones(3)),
        desc("roughconductor", alpha=1e-4, eta=np.zeros(3), k=np.ones(3),
             specular_reflectance=np.ones(3), fresnel_none=True)]), "uniform"))
    return cases




def _params(cases):
    return [pytest.param(*c, id=c[0], marks=())
            for c in cases]


CASES = _params(bsdf_cases())


def outgoing(n_dirs, rng):
    """Unit local directions on both sides: normal incidence, grazing to 1e-7, and random."""
    cos = np.concatenate([[1.0, 1 - 1e-7, 0.5, 1e-3, 1e-5, 1e-7],
                          rng.uniform(0, 1, n_dirs - 6)])
    cos = np.concatenate([cos, -cos])
    phi = rng.uniform(0, 2 * np.pi, cos.size)
    sin = np.sqrt(np.maximum(0, 1 - cos * cos))
    return np.stack([sin * np.cos(phi), sin * np.sin(phi), cos]).astype(np.float32)


def sample_all(bsdf, wo, per_dir, rng):
    """per_dir samples for each outgoing direction: (wo repeated, BSDFSample)."""
    n = wo.shape[1] * per_dir
    wob = np.repeat(wo, per_dir, axis=1)
    u = rng.random((3, n), dtype=np.float32)
    # the corners of the sample square too
    u[:, :8] = np.array([[0, 0, 0], [1 - 2 ** -24] * 3, [0, 1 - 2 ** -24, 0.5], [0.5, 0, 1e-7],
                         [1e-7, 1e-7, 1 - 1e-7], [0.5, 0.5, 0.5], [0, 0.5, 1e-30],
                         [1 - 2 ** -24, 0, 0]], np.float32).T
    return wob, bsdf.sample(wob, u[0], u[1], u[2])


def check_throughput(ident, d, hemi, n_dirs, per_dir, seed):
    rng = np.random.default_rng(seed)
    bsdf = make_bsdf(d, hemi)
    wo = outgoing(n_dirs, rng)
    wob, s = sample_all(bsdf, wo, per_dir, rng)
    w = s.weight.astype(np.float64)
    assert np.isfinite(w).all() and (w >= 0).all(), f"{ident}: weight not finite or negative"
    assert np.isfinite(s.pdf).all() and (s.pdf >= 0).all(), f"{ident}: pdf not finite or negative"
    live = w.max(0) > 0
    norms = np.linalg.norm(s.wi[:, live].astype(np.float64), axis=0)
    assert np.allclose(norms, 1, atol=1e-4), f"{ident}: wi not unit ({norms.min()}, {norms.max()})"
    # a reflected direction lies on the side of wo, a refracted one on the other side
    glass = _innermost(d).type == "dielectric"
    if not glass:
        same = np.sign(s.wi[2, live]) == np.sign(wob[2, live])
        assert same.all(), f"{ident}: a reflection crossed the surface"
    uniform_diffuse = _innermost(d).type == "diffuse" and hemi == "uniform"
    eta = np.ones(w.shape[1]) if s.eta is None else s.eta.astype(np.float64)
    comp = w * eta * eta if glass else w
    bound = 2 * _albedo_bound(d) if uniform_diffuse else 1.0
    worst = comp.max()
    assert worst <= bound + TOL, (f"{ident}: a sample weight{' × η²' if glass else ''} of "
                                  f"{worst:.7g} > {bound}")
    # directional albedo: the mean weight per outgoing direction never exceeds 1
    # (for glass, reflection + η²-compensated refraction is exactly R F + T (1 − F) ≤ 1)
    albedo = comp.reshape(3, wo.shape[1], per_dir).mean(-1)
    se = comp.reshape(3, wo.shape[1], per_dir).std(-1) / np.sqrt(per_dir)
    assert (albedo - 5 * se <= 1 + TOL).all(), f"{ident}: directional albedo {albedo.max():.6g} > 1"
    return worst, float(albedo.max())


def _innermost(d):
    return d.nested[0] if d.type == "twosided" else d


def _albedo_bound(d):
    return float(np.max(_innermost(d).params.get("reflectance", np.ones(3))))


@pytest.mark.parametrize("ident,d,hemi", CASES)
def test_bsdf_sample_weights_never_exceed_one(ident, d, hemi):
    check_throughput(ident, d, hemi, n_dirs=64, per_dir=256, seed=zlib.crc32(ident.encode()))


@pytest.mark.slow
@pytest.mark.parametrize("ident,d,hemi", CASES)
def test_bsdf_sample_weights_never_exceed_one_dense(ident, d, hemi):
    # 2 × 1,024 outgoing directions × 2,048 samples (4.2 M) per BSDF
    for seed in range(2):
        check_throughput(ident, d, hemi, n_dirs=512, per_dir=2048, seed=seed)


def test_glass_refraction_weight_is_the_radiance_factor():
    """The physics of the exception: entering glass (η = 1.5) the radiance weight is
    T/η² < 1, leaving it T·η² > 1; η²-compensated both are T."""
    b = make_bsdf(desc("dielectric", int_ior=1.5, ext_ior=1.0, specular_reflectance=np.ones(3),
                       specular_transmittance=np.ones(3)))
    wo = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, -1.0]], np.float32)
    u = np.ones(2, np.float32) * 0.999         # u3 > F: refract
    s = b.sample(wo, u, u, u)
    np.testing.assert_allclose(s.weight[:, 0], 1 / 2.25, rtol=1e-6)
    np.testing.assert_allclose(s.weight[:, 1], 2.25, rtol=1e-6)
    np.testing.assert_allclose(s.weight * s.eta * s.eta, 1, rtol=1e-6)


# ================================================================ estimator agreement ==

def z_scores(a: Render, b: Render):
    """z of the difference of two renders' image means, per channel, from each render's
    per-pixel standard error (pixels are independent)."""
    out = []
    for r in (a, b):
        m = r.mean().astype(np.float64)
        se = r.stderr().astype(np.float64)
        n = m.shape[0] * m.shape[1]
        out.append((m.reshape(-1, 3).mean(0), np.sqrt((se.reshape(-1, 3) ** 2).sum(0)) / n))
    (ma, sa), (mb, sb) = out
    den = np.sqrt(sa * sa + sb * sb)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = np.where(den > 0, (ma - mb) / den, np.where(ma == mb, 0.0, np.inf))
    return z, ma, mb


def moderate_scene(seed: int, width=24, height=18) -> SceneDescription:
    """A random scene whose estimators all have finite variance: a room of 2-5 walls,
    1-4 objects of every shape and BSDF, 1-2 area lights of moderate size (and sometimes a
    point light or a sky), the camera inside looking at the middle."""
    rng = np.random.default_rng(seed)
    shapes = []
    white = desc("diffuse", reflectance=rng.uniform(0.3, 0.9, 3))
    walls = [T.translate([0, -1, 0]) @ T.rotate([1, 0, 0], -90),       # floor
             T.translate([0, 0, -1]),                                  # back
             T.translate([-1, 0, 0]) @ T.rotate([0, 1, 0], 90),        # left
             T.translate([1, 0, 0]) @ T.rotate([0, 1, 0], -90),        # right
             T.translate([0, 1, 0]) @ T.rotate([1, 0, 0], 90)]         # ceiling
    keep = rng.integers(2, 6)
    for M in walls[:keep]:
        shapes.append(ShapeDesc("rectangle", M, SRC, bsdf=white))

    def material():
        k = rng.integers(0, 6)
        if k == 0:
            return desc("diffuse", reflectance=rng.uniform(0, 1, 3))
        if k == 1:
            return desc("roughconductor", alpha=float(rng.choice([0.05, 0.2, 0.6, 1.0])),
                        eta=np.array([0.2, 0.9, 1.1]), k=np.array([3.9, 2.4, 2.2]),
                        specular_reflectance=rng.uniform(0.5, 1, 3), fresnel_none=bool(rng.integers(2)))
        if k == 2:
            return desc("conductor", eta=np.zeros(3), k=np.ones(3),
                        specular_reflectance=rng.uniform(0.5, 1, 3), fresnel_none=True)
        if k == 3:
            return desc("dielectric", int_ior=float(rng.choice([1.1, 1.5, 2.0])), ext_ior=1.0,
                        specular_reflectance=np.ones(3), specular_transmittance=np.ones(3))
        if k == 4:
            return BSDFDesc("twosided", {}, SRC, nested=[desc("diffuse", reflectance=rng.uniform(0, 1, 3))])
        return None

    for _ in range(rng.integers(1, 5)):
        kind = rng.choice(["sphere", "cube", "rectangle", "disk", "obj"])
        M = (T.translate(rng.uniform(-0.6, 0.6, 3) * [1, 0.7, 1]) @ T.rotate(rng.normal(size=3) + 1e-3,
             rng.uniform(-180, 180)) @ T.scale(rng.uniform(0.15, 0.35)))
        s = ShapeDesc(kind, M, SRC, bsdf=material())
        if kind == "sphere":
            s.center, s.radius, s.to_world = M[:3, 3].copy(), float(rng.uniform(0.1, 0.3)), np.eye(4)
        if kind == "obj":
            v = rng.normal(size=(8, 3))
            s.mesh = MeshData(v, np.array([[0, i + 1, i + 2] for i in range(6)]), None)
        shapes.append(s)
    for _ in range(rng.integers(1, 3)):
        kind = rng.choice(["rectangle", "sphere", "disk"])
        pos = [rng.uniform(-0.5, 0.5), rng.uniform(0.4, 0.9), rng.uniform(-0.5, 0.5)]
        size = rng.uniform(0.15, 0.4)
        M = T.translate(pos) @ T.rotate([1, 0, 0], 90) @ T.scale(size)
        e = EmitterDesc("area", SRC, radiance=rng.uniform(2, 15, 3))
        s = ShapeDesc(kind, M, SRC, bsdf=desc("diffuse", reflectance=np.full(3, 0.5)), emitter=e)
        if kind == "sphere":
            s.center, s.radius, s.to_world = np.array(pos), size * 0.5, np.eye(4)
        shapes.append(s)
    emitters = []
    if rng.integers(3) == 0:
        emitters.append(EmitterDesc("point", SRC, position=np.array([0.2, 0.6, 0.6]),
                                    intensity=rng.uniform(0.5, 3, 3)))
    if keep < 5 and rng.integers(2) == 0:
        emitters.append(EmitterDesc("constant", SRC, radiance=rng.uniform(0.1, 1, 3)))
    eye = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 2.5])
    cam = T.lookat(eye, [0, 0, 0], [0, 1, 0])
    sensor = SensorDesc(float(rng.uniform(35, 60)), "x", 1e-3, 1e3, cam, width, height, 4, SRC)
    integ = IntegratorDesc(max_depth=int(rng.choice([3, 5, -1])), rr_depth=int(rng.choice([2, 5])))
    return SceneDescription("<moderate>", sensor, integ, shapes, emitters)


VARIANTS = [dict(estimator="bsdf"), dict(estimator="bsdf", hemisphere="uniform"),
            dict(estimator="nee"), dict(estimator="mis"), dict(estimator="mis", heuristic="power")]
Z_MAX = 5.0       # two-sided p = 5.7e-7 per test: below 1e-3 family-wise for ~1700 tests


def agreement(scene, spp, variants=VARIANTS, seed=11, **overrides):
    """Render each variant; return the worst |z| against the first MIS render and the means."""
    renders = {}
    for i, v in enumerate(variants):
        r = Render(scene, Settings(seed=seed + i, threads=1, **overrides, **v))
        r.step(spp)
        renders["/".join(v.values())] = r
    base = renders["mis"]
    zs = {}
    for name, r in renders.items():
        if name != "mis":
            zs[name] = z_scores(r, base)[0]
    for r in renders.values():
        assert np.isfinite(r.mean()).all() and (r.mean() >= 0).all()
        r.close()
    return zs


def assert_agree(zs, what):
    worst = max(zs.items(), key=lambda kv: np.max(np.abs(kv[1])))
    assert np.max(np.abs(worst[1])) < Z_MAX, f"{what}: {worst[0]} differs from mis, z = {worst[1]}"


@pytest.mark.parametrize("seed", range(8))
def test_estimators_agree_on_random_scenes(seed):
    scene = Scene(moderate_scene(seed))
    assert_agree(agreement(scene, spp=48), f"random scene {seed}")


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(8, 80))
def test_estimators_agree_on_random_scenes_nightly(seed):
    scene = Scene(moderate_scene(seed, 32, 24))
    assert_agree(agreement(scene, spp=128), f"random scene {seed}")


BUILTIN = {"cbox": 64, "cbox_spheres": 96, "veach_mis": 128, "many_lights": 64}


@pytest.mark.parametrize("name", sorted(BUILTIN))
def test_estimators_agree_on_builtin_scenes(name):
    desc_ = load_description(SCENES / f"{name}.xml")
    scene = Scene(desc_)
    w, h = desc_.sensor.width, desc_.sensor.height
    f = max(w, h) // 32
    zs = agreement(scene, BUILTIN[name], variants=[dict(estimator="bsdf"), dict(estimator="nee"),
                                                    dict(estimator="mis")],
                   width=w // f, height=h // f)
    assert_agree(zs, name)


def test_agreement_test_rejects_a_real_difference():
    """Negative control: a path depth limit of 2 against the full depth must be rejected
    (the test is not just too lenient to fail)."""
    scene = Scene(moderate_scene(3))
    a = Render(scene, Settings(estimator="mis", seed=1, threads=1))
    b = Render(scene, Settings(estimator="mis", seed=2, threads=1, max_depth=2))
    a.step(48)
    b.step(48)
    z = z_scores(a, b)[0]
    assert np.max(np.abs(z)) > 2 * Z_MAX, z


# ======================================================================== invariance ==

@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("scale,offset", [(1e-3, (0, 0, 0)), (1e3, (0, 0, 0)),
                                          (1.0, (1e4, -2e4, 5e3))])
def test_random_scene_image_is_invariant_under_scale_and_translation(seed, scale, offset):
    d = moderate_scene(seed)
    base = Render(Scene(d), Settings(estimator="mis", seed=5, threads=1))
    moved = Render(Scene(transformed(d, scale, offset)), Settings(estimator="mis", seed=6, threads=1))
    base.step(48)
    moved.step(48)
    z, ma, mb = z_scores(moved, base)
    assert np.isfinite(moved.mean()).all()
    assert np.max(np.abs(z)) < Z_MAX, f"scale {scale}, offset {offset}: means {ma} vs {mb}, z {z}"
