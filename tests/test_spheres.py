"""Spheres traced analytically (renderer/scene/spheres.py, a scene with at most
compile.ANALYTIC_SPHERES spheres) against the icosphere path (more spheres): the same image
within noise; hits at the silhouette exactly as the float64 quadratic says; rays leaving a
sphere, from outside or from inside (a dielectric, a sphere with flip_normals), never finding
it again where they start and never leaking out of it; shadow rays to sphere lights never
blocked by the light itself."""
from __future__ import annotations

import pickle

import numpy as np
import pytest

from renderer import Render, Settings, vec
from renderer.lights import LightContext, LightSampler
from renderer.scene import compile as scene_compile
from renderer.scene import transform as T
from renderer.scene.compile import Scene
from renderer.scene.description import (BSDFDesc, EmitterDesc, IntegratorDesc, SceneDescription,
                                        SensorDesc, ShapeDesc, Source)
from renderer.scene.spheres import first_crossing

SRC = Source("test_spheres.py", 0, "test")
N = 20000
PATHS = ["analytic", "icosphere"]


def compiled(desc, path, monkeypatch):
    """The scene with its spheres traced analytically or through icospheres in the BVH."""
    monkeypatch.setattr(scene_compile, "ANALYTIC_SPHERES", 16 if path == "analytic" else 0)
    scene = Scene(desc)
    assert (scene.analytic_spheres is not None) == (path == "analytic")
    return scene


def description(shapes, size=8, eye=(0, 0, 5), target=(0, 0, 0)):
    sensor = SensorDesc(40, "x", 1e-3, 1e9, T.lookat(list(eye), list(target), [0, 1, 0]),
                        size, size, 1, SRC)
    return SceneDescription("<test>", sensor, IntegratorDesc(), shapes, [])


def sphere(center, radius, **kw):
    return ShapeDesc("sphere", np.eye(4), SRC, center=np.asarray(center, np.float64),
                     radius=float(radius), **kw)


def diffuse(rho):
    return BSDFDesc("diffuse", {"reflectance": np.full(3, float(rho))}, SRC)


GLASS = BSDFDesc("dielectric", dict(int_ior=1.5, ext_ior=1.0, specular_reflectance=np.ones(3),
                                    specular_transmittance=np.ones(3)), SRC)


def light(radiance):
    return EmitterDesc("area", SRC, radiance=np.full(3, float(radiance)))


def leaving(rng, n_out, side, count):
    """Unit directions (float32) on the side `side` of the normals n_out, from grazing
    (cos 1e-3) to straight along ±n_out."""
    d = rng.normal(size=(3, count))
    d /= np.linalg.norm(d, axis=0)
    d -= n_out * vec.dot(d, n_out)
    d += n_out * side * rng.uniform(1e-3, 1, count)
    return (d / np.linalg.norm(d, axis=0)).astype(np.float32)


def points_on(scene, center, radius, rng):
    """Surfaces at points of the sphere, found by tracing rays at it from outside."""
    dirs = rng.normal(size=(3, N))
    dirs /= np.linalg.norm(dirs, axis=0)
    o = (center[:, None] + 3 * radius * dirs).astype(np.float32)
    d = (-dirs).astype(np.float32)
    prim, u, v, t = scene.intersect(o, d)
    assert np.all(prim >= 0)
    return scene.surface(prim, u, v, t, o, d)


# ================================================== the two paths give the same image ==

def test_analytic_and_icosphere_paths_render_the_same_image(monkeypatch):
    """Floor, a diffuse ball, a glass ball and a small sphere light: the image means of the
    two paths agree within their standard errors (independent seeds)."""
    floor = ShapeDesc("rectangle", T.translate([0, -1, 0]) @ T.rotate([1, 0, 0], -90) @ T.scale(4.0),
                      SRC, bsdf=diffuse(0.6))
    shapes = [floor, sphere([-0.8, -0.4, 0], 0.6, bsdf=diffuse(0.7)),
              sphere([0.7, -0.5, 0.3], 0.5, bsdf=GLASS),
              sphere([0.3, 1.2, 0.5], 0.15, emitter=light(40.0))]
    desc = description(shapes, size=24, eye=(0, 0.5, 5))
    means, errors = [], []
    for path, seed in zip(PATHS, (1, 2)):
        with Render(compiled(desc, path, monkeypatch),
                    Settings(estimator="mis", seed=seed, threads=1)) as r:
            r.step(48)
            m, se = r.mean().astype(np.float64), r.stderr().astype(np.float64)
        assert np.isfinite(m).all() and m.max() > 0
        n = m.shape[0] * m.shape[1]
        means.append(m.reshape(-1, 3).mean(0))
        errors.append(np.sqrt((se.reshape(-1, 3) ** 2).sum(0)) / n)
    z = (means[0] - means[1]) / np.hypot(errors[0], errors[1])
    assert np.all(np.abs(z) < 4), f"means {means[0]} (analytic) vs {means[1]} (icosphere), z {z}"


# ================================================== exact at the silhouette ============

@pytest.mark.parametrize("center,radius", [((0, 0, 0), 1.0), ((3e2, -7e2, 1e2), 0.5),
                                           ((1e-3, 2e-3, -1e-3), 1e-4)])
def test_hits_at_the_silhouette_are_exactly_those_of_the_quadratic(center, radius):
    """Rays aimed within 10⁻⁶ r of the silhouette, inside and outside: intersect and occluded
    find the sphere exactly where the line's distance from the centre (float64, from the
    float32 rays) is below r (an inscribed icosphere, up to 2.85·10⁻⁴ r inside, would miss
    about half of them)."""
    rng = np.random.default_rng(4)
    c, r = np.asarray(center, np.float64), radius
    sc = Scene(description([sphere(c, r)]))
    dirs = rng.normal(size=(3, N))
    dirs /= np.linalg.norm(dirs, axis=0)
    side = rng.normal(size=(3, N))
    side -= dirs * vec.dot(side, dirs)
    side /= np.linalg.norm(side, axis=0)
    ell = r * (1 + np.where(np.arange(N) % 2, 1e-6, -1e-6))
    o = (c[:, None] + 10 * r * dirs).astype(np.float32)
    # the line from c + 10r·dirs to c + a·side (side ⟂ dirs) passes at ℓ from the centre
    aim = c[:, None] + side * (10 * r * ell / np.sqrt(100 * r * r - ell * ell))
    d = (aim - o) / np.linalg.norm(aim - o, axis=0)
    d = d.astype(np.float32)
    # the truth for the float32 rays: the distance of their lines from the centre, in float64
    o64, d64 = o.astype(np.float64), d.astype(np.float64)
    oc = o64 - c[:, None]
    f = oc - d64 * vec.dot(oc, d64) / vec.dot(d64, d64)
    truth = vec.dot(f, f) < r * r
    assert 0.3 < truth.mean() < 0.7
    prim, u, v, t = sc.intersect(o, d)
    assert np.array_equal(prim >= 0, truth)
    t_exact = first_crossing(o64, d64, c[:, None], r)
    assert np.array_equal(t[truth], t_exact[truth])
    far = (30 * r * d).astype(np.float32)           # segments through the whole sphere
    f = oc - far * vec.dot(oc, far) / vec.dot(far, far)
    assert np.array_equal(sc.occluded(o, far, np.ones(N, np.float32)), vec.dot(f, f) < r * r)
    short = (8 * r * d).astype(np.float32)          # segments ending before it
    assert not sc.occluded(o, short, np.ones(N, np.float32)).any()


# ================================================== rays leaving a sphere ==============

@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("flip", [False, True], ids=["outward", "flip_normals"])
@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e3])
def test_rays_leaving_a_dielectric_sphere_from_inside_do_not_hit_it_where_they_start(
        path, flip, scale, monkeypatch):
    """A glass ball: rays that enter it (refraction) find its far side at the chord's length;
    from there, rays reflected back inside (total internal reflection) find it again at
    their chord, never at their own origin, and never leak; rays refracted out find nothing.
    The same with flip_normals (the normal then points inward)."""
    rng = np.random.default_rng(int(scale * 1e3) % 997 + flip)
    c = np.array([0.3, -0.2, 0.1]) * scale * 5
    r = 0.7 * scale
    sc = compiled(description([sphere(c, r, bsdf=GLASS, flip_normals=flip)]), path, monkeypatch)
    a = points_on(sc, c, r, rng)
    out_a = (a.p.astype(np.float64) - c[:, None]) / r           # outward normals at the hits
    assert np.allclose(a.ng * (-1.0 if flip else 1.0), out_a, atol=1e-5)
    for _ in range(2):       # enter, then reflect inside: both cross the sphere from inside
        d = leaving(rng, out_a, -1.0, N)
        o = sc.spawn(a.p, a.ng, a.mag, d, a.inset)
        prim, u, v, t = sc.intersect(o, d)
        assert np.all(prim >= 0), "a ray inside the sphere leaked out"
        assert np.all(np.take(sc.tri_sphere, prim) == 0)
        b = sc.surface(prim, u, v, t, o, d)
        chord = -2 * r * vec.dot(d.astype(np.float64), out_a)
        # the origin lies δ (or the icosphere's inset) inside, which changes a grazing chord
        # by about depth / cosθ; a self-hit would give t ≈ 0
        depth = np.maximum(a.mag * scene_compile.OFFSET_SCALE,
                           0 if a.inset is None else np.abs(a.inset))
        assert np.all(np.abs(b.t - chord) <= 1e-3 * chord + 2 * depth * (2 * r) / chord + 1e-6 * r)
        a, out_a = b, (b.p.astype(np.float64) - c[:, None]) / r
    # refracted out of the far side: nothing to hit, and no shadow ray blocked by the sphere
    d = leaving(rng, out_a, 1.0, N)
    o = sc.spawn(a.p, a.ng, a.mag, d, a.inset)
    assert not np.any(sc.intersect(o, d)[0] >= 0)
    assert not sc.occluded(o, (d * np.float32(10 * r)), np.ones(N, np.float32)).any()


# ================================================== shadow rays to sphere lights =======

#: (floor height, floor half-size, sphere light centre, radius, flip_normals)
LAMPS = {"above": (-0.5, 1.2, [0.4, 1.0, 0], 0.3, False),
         "inside": (-0.5, 1.2, [0, 0, 0], 2.0, True),
         # shadow rays 10⁴ radii long, ending at a light near the origin: beyond δ of its
         # coordinates (2⁻¹⁹·1.01 r), the float32 direction would end them inside it
         "small and far": (-5.0, 10.0, [0, 0, 0], 1e-3, False)}


@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("lamp", sorted(LAMPS))
@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e3])
def test_shadow_rays_to_a_sphere_light_are_not_blocked_by_it(path, lamp, scale, monkeypatch):
    """Points of a floor under a sphere light (or inside an emitting sphere with
    flip_normals, lit from inside): every light sample is visible."""
    height, size, center, radius, flip = LAMPS[lamp]
    rng = np.random.default_rng(11 + flip)
    floor = ShapeDesc("rectangle", T.scale(scale) @ T.translate([0, height, 0])
                      @ T.rotate([1, 0, 0], -90) @ T.scale(size), SRC, bsdf=diffuse(0.5))
    lamp = sphere(np.multiply(center, scale), radius * scale, emitter=light(1.0),
                  flip_normals=flip)
    sc = compiled(description([floor, lamp]), path, monkeypatch)
    u = rng.random(N).astype(np.float32)
    v = rng.random(N).astype(np.float32)
    fold = u + v > 1
    u, v = np.where(fold, 1 - u, u), np.where(fold, 1 - v, v)
    prim = (rng.random(N) < 0.5).astype(np.int32)               # the floor's two triangles
    zero = np.zeros((3, N), np.float32)
    s = sc.surface(prim, u, v, np.zeros(N, np.float32), zero, zero)
    ls = LightSampler(sc.lights, "power").sample(LightContext(s.p.astype(np.float64), s.ns, None, 0),
                                                 rng.random((2, N)), rng.random((2, N)))
    assert np.all(ls.valid)
    wi = np.asarray(ls.wi, np.float32)
    o = sc.spawn(s.p, s.ng, s.mag, wi, s.inset)
    blocked = sc.occluded(o, np.asarray(ls.target - o, np.float32), np.ones(N, np.float32))
    assert not blocked.any(), f"{np.count_nonzero(blocked)} light samples blocked by their light"


# ================================================== pickling ===========================

def test_a_scene_with_analytic_spheres_traces_the_same_after_pickling():
    """Scene.__setstate__ rebuilds the BVH without the spheres' icospheres (and the map of
    its primitives back to the scene's triangles)."""
    floor = ShapeDesc("rectangle", T.translate([0, -1, 0]) @ T.rotate([1, 0, 0], -90), SRC)
    sc = Scene(description([sphere([0, 0, 0], 0.5), floor, sphere([0.5, 0.6, 0], 0.2)]))
    assert sc.analytic_spheres is not None
    copy = pickle.loads(pickle.dumps(sc))
    rng = np.random.default_rng(2)
    o = np.repeat(np.array([[0.0], [0.0], [4.0]], np.float32), 4096, axis=1)
    d = rng.normal(size=(3, 4096)) * [[0.3], [0.3], [1]] - [[0], [0], [2]]
    d = (d / np.linalg.norm(d, axis=0)).astype(np.float32)
    a, b = sc.intersect(o, d), copy.intersect(o, d)
    kinds = np.take(np.append(sc.tri_sphere, -2), a[0])
    assert {-2, -1, 0, 1} <= set(kinds.tolist())        # misses, the floor, both spheres
    for x, y in zip(a, b):
        assert np.array_equal(x, y)
