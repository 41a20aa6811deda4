"""Renders of tiny scenes whose radiance is known in closed form.

* the furnace: a camera inside a closed, emitting, diffuse box of albedo ρ sees
  L = Le (1 − ρ^D) / (1 − ρ) with max_depth D (Mitsuba: D = 1 is Le alone), Le / (1 − ρ)
  unlimited;
* a diffuse plane under a point light: L = ρ/π · I cos³θ / h²;
* the same plane under a rectangle light and a sphere light: L = ρ/π · E, with E from
  Lambert's polygon formula and π L sin²α cosβ;
* the plane under a constant environment: L = ρ · L_env;
* the same seed gives bit-identical images however the work is split.

Every estimator (bsdf / nee / mis, both heuristics, both hemisphere samplers, Russian
roulette on and off) must converge to the same closed form. Each image is tested pixel by
pixel with the film's own per-pixel variance (stats.image_test), at level ALPHA / N_TESTS.
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer.scene import shapes, transform
from renderer.scene.description import (BSDFDesc, EmitterDesc, IntegratorDesc, MeshData,
                                  SceneDescription, SensorDesc, ShapeDesc, Source)
from renderer.render import Render
from renderer.scene.compile import Scene
from renderer.settings import Settings

try:
    from . import stats
except ImportError:            # tests/ is not a package: pytest puts it on sys.path
    import stats

ALPHA = 0.01
#: an upper bound on the number of statistical tests in this module (Bonferroni)
N_TESTS = 100
LEVEL = dict(alpha=ALPHA, n_tests=N_TESTS)
#: relative float32 rounding of deterministic radiance values (hit points, directions and
#: the radiance are float32): far below any error of a missing factor or term
REL_FLOOR = 1e-5

SRC = Source("test_closed_forms.py", 0, "test")

ESTIMATOR_VARIANTS = [
    dict(estimator="bsdf"),
    dict(estimator="nee"),
    dict(estimator="mis", heuristic="balance"),
    dict(estimator="mis", heuristic="power"),
]


def variant_id(v):
    return "-".join(str(x) for x in v.values())


# -- scene records ---------------------------------------------------------------------------
def sensor(origin, target, up, fov, size):
    return SensorDesc(fov=float(fov), fov_axis="x", near_clip=1e-3, far_clip=1e3,
                      to_world=transform.lookat(origin, target, up), width=size, height=size,
                      spp=1, source=SRC)


def diffuse(rho):
    return BSDFDesc("diffuse", {"reflectance": np.broadcast_to(np.asarray(rho, np.float64), (3,)).copy()}, SRC)


def area(radiance):
    return EmitterDesc("area", SRC, radiance=np.broadcast_to(np.asarray(radiance, np.float64), (3,)).copy())


def scene_of(sensor_desc, shapes, emitters=(), max_depth=-1):
    return Scene(SceneDescription("closed-form", sensor_desc, IntegratorDesc(max_depth=max_depth),
                                  list(shapes), list(emitters)))


def render(scene, spp, **settings):
    settings.setdefault("threads", 2)
    with Render(scene, Settings(**settings)) as r:
        r.step(spp)
        mean, var = r.mean(), r.variance()
        assert r.spp == spp
    assert mean.shape == var.shape
    assert np.isfinite(mean).all(), "NaN or Inf in the image"
    assert np.isfinite(var).all() and (var >= 0).all(), "negative or non-finite variance"
    return mean, var


def check_image(mean, var, spp, expected, name, block=4):
    stats.check(stats.image_test(mean, var, spp, expected, name=name, rel_floor=REL_FLOOR,
                                 block=block, **LEVEL))


# -- the furnace -----------------------------------------------------------------------------
LE = np.array([1.0, 0.5, 2.0])


def furnace(rho, shape="mesh"):
    """The camera at the centre of an emitting diffuse enclosure, normals inward:
    'mesh' a triangulated sphere (an icosphere of 1280 faces), 'cube' the box [−1, 1]³,
    'sphere' the analytic unit sphere (all with flip_normals)."""
    s = sensor([0, 0, 0], [0, 0, 1], [0, 1, 0], 90, 16)
    common = dict(bsdf=diffuse(rho), emitter=area(LE), flip_normals=True)
    if shape == "cube":
        box = ShapeDesc("cube", transform.scale(1.0), SRC, **common)
    elif shape == "mesh":
        v, f = shapes.icosphere(3)
        box = ShapeDesc("obj", np.eye(4), SRC, mesh=MeshData(v, f, None), face_normals=True, **common)
    else:
        box = ShapeDesc("sphere", np.eye(4), SRC, center=np.zeros(3), radius=1.0, **common)
    return scene_of(s, [box])


def furnace_radiance(rho, depth):
    rho = np.asarray(rho, np.float64)
    if depth == -1:
        return LE / (1 - rho)
    return LE * (1 - rho ** depth) / (1 - rho)


_FURNACES = {}


def furnace_scene(rho, shape="mesh"):
    key = (tuple(np.atleast_1d(rho)), shape)
    if key not in _FURNACES:
        _FURNACES[key] = furnace(rho, shape)
    return _FURNACES[key]


@pytest.mark.parametrize("rho", [0.5, 0.8])
@pytest.mark.parametrize("hemisphere", ["cosine", "uniform"])
@pytest.mark.parametrize("variant", ESTIMATOR_VARIANTS, ids=variant_id)
def test_furnace_unlimited_depth(rho, hemisphere, variant):
    """max_depth −1 with Russian roulette: L = Le / (1 − ρ)."""
    spp = 48
    mean, var = render(furnace_scene(rho), spp, seed=1, hemisphere=hemisphere, **variant)
    check_image(mean, var, spp, furnace_radiance(rho, -1),
                f"furnace ρ={rho} {hemisphere} {variant} unlimited, RR")


@pytest.mark.parametrize("rho", [0.5, 0.8])
@pytest.mark.parametrize("hemisphere", ["cosine", "uniform"])
@pytest.mark.parametrize("variant", ESTIMATOR_VARIANTS, ids=variant_id)
def test_furnace_no_roulette(rho, hemisphere, variant):
    """Russian roulette off, max_depth 12: L = Le (1 − ρ¹²) / (1 − ρ)."""
    spp = 32
    mean, var = render(furnace_scene(rho), spp, seed=2, hemisphere=hemisphere,
                       russian_roulette=False, max_depth=12, **variant)
    check_image(mean, var, spp, furnace_radiance(rho, 12),
                f"furnace ρ={rho} {hemisphere} {variant} depth 12, no RR")


@pytest.mark.parametrize("depth", [1, 2, 3, 5])
@pytest.mark.parametrize("variant", ESTIMATOR_VARIANTS, ids=variant_id)
def test_furnace_max_depth(depth, variant):
    """max_depth counts segments: 1 is Le alone, D gives Le (1 − ρ^D) / (1 − ρ)."""
    rho = 0.5
    spp = 32
    mean, var = render(furnace_scene(rho), spp, seed=3, max_depth=depth, rr_depth=2, **variant)
    check_image(mean, var, spp, furnace_radiance(rho, depth),
                f"furnace ρ={rho} {variant} max_depth {depth}")
    if depth == 1:
        # nothing random is left: exactly Le in every pixel
        np.testing.assert_allclose(mean, np.broadcast_to(LE, mean.shape), rtol=1e-6)


@pytest.mark.parametrize("variant", ESTIMATOR_VARIANTS, ids=variant_id)
def test_furnace_coloured_albedo(variant):
    rho = np.array([0.3, 0.6, 0.85])
    spp = 48
    mean, var = render(furnace_scene(rho), spp, seed=4, **variant)
    check_image(mean, var, spp, furnace_radiance(rho, -1), f"furnace ρ={rho} {variant}")


def test_furnace_unlimited_no_roulette():
    """No roulette and no depth limit: paths end only when their throughput underflows."""
    rho = 0.5
    spp = 8
    mean, var = render(furnace_scene(rho), spp, seed=5, russian_roulette=False, max_depth=-1,
                       estimator="mis")
    check_image(mean, var, spp, furnace_radiance(rho, -1), "furnace ρ=0.5 unlimited, no RR")


def test_furnace_negative_control():
    """The image test must reject a wrong closed form: max_depth 3 against the unlimited
    value (which lacks ρ³ Le / (1 − ρ), 12.5 % of it)."""
    spp = 32
    mean, var = render(furnace_scene(0.5), spp, seed=3, max_depth=3, estimator="mis")
    r = stats.image_test(mean, var, spp, furnace_radiance(0.5, -1), name="NEGATIVE CONTROL",
                         rel_floor=REL_FLOOR, **LEVEL)
    stats.check_rejects(r)
    r = stats.image_test(mean, var, spp, 1.01 * furnace_radiance(0.5, 3), name="NEGATIVE CONTROL 1 %",
                         rel_floor=REL_FLOOR, **LEVEL)
    stats.check_rejects(r)


@pytest.mark.parametrize("hemisphere", ["cosine", "uniform"])
@pytest.mark.parametrize("variant", [v for v in ESTIMATOR_VARIANTS if v["estimator"] != "nee"],
                         ids=variant_id)
def test_furnace_cube(hemisphere, variant):
    """The furnace in a cube. Not for 'nee': inside a box, light sampling has infinite
    variance (the geometry term between two faces that meet at an edge, cosθx cosθy / r²,
    has a second moment ∝ 1/d² for a shading point at distance d from the edge, which is not
    integrable over d), so no z-test is valid; MIS bounds it by the BSDF sample's weight."""
    rho = 0.8
    spp = 48
    mean, var = render(furnace_scene(rho, "cube"), spp, seed=13, hemisphere=hemisphere, **variant)
    check_image(mean, var, spp, furnace_radiance(rho, -1), f"cube furnace ρ={rho} {hemisphere} {variant}")


@pytest.mark.parametrize("variant", ESTIMATOR_VARIANTS[:2], ids=variant_id)
def test_furnace_sphere(variant):
    """The furnace inside a sphere with flip_normals: the sphere's front side (and its
    emitting side) must face inward, as for the cube."""
    rho = 0.5
    spp = 16
    mean, var = render(furnace_scene(rho, "sphere"), spp, seed=6, **variant)
    check_image(mean, var, spp, furnace_radiance(rho, -1), f"sphere furnace ρ={rho} {variant}")


# -- a diffuse plane under lights --------------------------------------------------------------
PLANE_RHO = 0.6


def plane(half, rho=PLANE_RHO):
    """The rectangle [−half, half]² at z = 0, facing +z."""
    return ShapeDesc("rectangle", transform.scale([half, half, 1.0]), SRC, bsdf=diffuse(rho))


def plane_hits(scene, order=6):
    """Gauss-Legendre nodes over every pixel's footprint on the plane z = 0 (the box filter):
    returns the hit points (3, P, K) and their weights (K,), K = order²."""
    cam = scene.camera()
    P = cam.width * cam.height
    x, w = np.polynomial.legendre.leggauss(order)
    x, w = 0.5 * (x + 1), 0.5 * w
    pts, wts = [], []
    pix = np.arange(P)
    for jx, wx in zip(x, w):
        for jy, wy in zip(x, w):
            o, d, _ = cam.generate_rays(pix, np.full(P, jx), np.full(P, jy))
            o, d = o.astype(np.float64), d.astype(np.float64)
            t = -o[2] / d[2]
            assert np.all(t > 0)
            pts.append(o + t * d)
            wts.append(wx * wy)
    return np.stack(pts, axis=-1), np.array(wts), (cam.height, cam.width)


def pixel_average(scene, fn):
    """The expected value of each pixel: the closed form fn(points (3, ...)) averaged over
    the pixel's footprint."""
    pts, wts, shape = plane_hits(scene)
    vals = fn(pts)                                   # (P, K)
    return (vals @ wts).reshape(shape)


def point_light_radiance(pos, I, rho=PLANE_RHO):
    pos = np.asarray(pos, np.float64)

    def L(x):
        d = pos.reshape(3, *([1] * (x.ndim - 1))) - x
        r2 = np.sum(d * d, axis=0)
        cos = d[2] / np.sqrt(r2)
        return rho / np.pi * I * cos / r2           # = ρ/π · I cos³θ / h²
    return L


def test_point_light_formula_is_cos_cubed():
    """ρ/π · I cosθ / r² is the textbook ρ/π · I cos³θ / h² (a check of the reference)."""
    h, I = 1.3, 2.0
    x = np.array([[0.0, 0.5, 2.0], [0.0, -0.3, 1.0], [0.0, 0.0, 0.0]])
    L = point_light_radiance([0, 0, h], I)(x)
    cos = h / np.sqrt(x[0] ** 2 + x[1] ** 2 + h * h)
    np.testing.assert_allclose(L, PLANE_RHO / np.pi * I * cos ** 3 / h ** 2, rtol=1e-12)
    assert np.isclose(L[0], PLANE_RHO / np.pi * I / h ** 2)


_POINT_SCENE = {}


def point_scene():
    if not _POINT_SCENE:
        pos, I = np.array([0.3, -0.2, 1.0]), 5.0
        s = sensor([0, 0, 2.5], [0, 0, 0], [0, 1, 0], 90, 32)
        sc = scene_of(s, [plane(4.0)], [EmitterDesc("point", SRC, intensity=np.full(3, I), position=pos)])
        _POINT_SCENE["scene"] = sc
        _POINT_SCENE["expected"] = pixel_average(sc, point_light_radiance(pos, I))
    return _POINT_SCENE["scene"], _POINT_SCENE["expected"]


@pytest.mark.parametrize("hemisphere", ["cosine", "uniform"])
@pytest.mark.parametrize("variant", ESTIMATOR_VARIANTS, ids=variant_id)
def test_point_light_over_plane(hemisphere, variant):
    """Direct light only (max_depth 2): every estimator samples the point light, plain path
    tracing too (no BSDF sample can hit it)."""
    scene, expected = point_scene()
    spp = 16
    mean, var = render(scene, spp, seed=7, max_depth=2, hemisphere=hemisphere, **variant)
    check_image(mean, var, spp, expected, f"point light {hemisphere} {variant}")
    # the pixel that sees the point right under the light: ρ/π · I / h² up to the variation
    # over its footprint (h = 1, I = 5; the footprint is 0.16 wide, so within 2 %)
    x, y, front = scene.camera().project(np.array([[0.3], [-0.2], [0.0]]))
    assert front[0]
    peak = PLANE_RHO / np.pi * 5.0
    row, col = int(y[0]), int(x[0])
    assert abs(expected[row, col] / peak - 1) < 0.02
    assert abs(mean[row, col, 0] / peak - 1) < 0.02


def rect_corners(center, half):
    cx, cy, cz = center
    hx, hy = half
    return np.array([[cx - hx, cy - hy, cz], [cx + hx, cy - hy, cz], [cx + hx, cy + hy, cz],
                     [cx - hx, cy + hy, cz]])


def polygon_factor(x, verts, n=(0.0, 0.0, 1.0)):
    """Lambert's formula, vectorised over points x (3, ...): ∫_polygon cosθ dω =
    ½ |Σ_edges γ_i n · unit(v_i × v_{i+1})| (the polygon wholly above the tangent plane)."""
    n = np.asarray(n, np.float64)
    v = [np.asarray(q, np.float64).reshape(3, *([1] * (x.ndim - 1))) - x for q in verts]
    v = [a / np.sqrt(np.sum(a * a, axis=0)) for a in v]
    total = 0.0
    for i in range(len(v)):
        a, b = v[i], v[(i + 1) % len(v)]
        cr = np.stack((a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]))
        ln = np.sqrt(np.sum(cr * cr, axis=0))
        gamma = np.arctan2(ln, np.sum(a * b, axis=0))
        total = total + gamma * np.tensordot(n, cr, axes=(0, 0)) / ln
    return 0.5 * np.abs(total)


def parallel_rect_factor(x, center, half):
    """The same for a rectangle parallel to the plane from the classic corner formula of
    the form factor to a parallel rectangle: π·F = Σ_corners ± [A/√(1+A²) atan(B/√(1+A²))
    + B/√(1+B²) atan(A/√(1+B²))]/2, A = a/h, B = b/h."""
    h = center[2] - x[2]

    def corner(a, b):
        A, B = a / h, b / h
        sa, sb = np.sqrt(1 + A * A), np.sqrt(1 + B * B)
        return 0.5 * (A / sa * np.arctan(B / sa) + B / sb * np.arctan(A / sb))
    x0, x1 = center[0] - half[0] - x[0], center[0] + half[0] - x[0]
    y0, y1 = center[1] - half[1] - x[1], center[1] + half[1] - x[1]
    return corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0)


def test_irradiance_references_agree():
    """Lambert's polygon formula against the parallel-rectangle formula, and against the
    on-axis disk E = π L r² / (h² + r²) for a fine regular polygon."""
    g = np.random.default_rng(0)
    x = np.vstack((g.uniform(-2, 2, (2, 100)), np.zeros((1, 100))))
    center, half = (0.2, 0.1, 1.0), (0.8, 0.6)
    np.testing.assert_allclose(polygon_factor(x, rect_corners(center, half)),
                               parallel_rect_factor(x, center, half), rtol=1e-10)
    phi = 2 * np.pi * np.arange(4096) / 4096
    disk = np.stack((0.7 * np.cos(phi), 0.7 * np.sin(phi), np.full(4096, 1.3)), 1)
    on_axis = polygon_factor(np.zeros((3, 1)), disk)[0]
    assert abs(on_axis / (np.pi * 0.49 / (1.69 + 0.49)) - 1) < 1e-5


RECT = dict(center=(0.2, 0.1, 1.0), half=(0.8, 0.6), L=2.0)
SPH = dict(center=np.array([-2.5, 0.0, 1.2]), radius=0.3, L=6.0)
_AREA_SCENE = {}


def area_scene():
    """The plane under a rectangle light facing down and a sphere light off to the side
    (no light shadows the other from any point the camera sees)."""
    if not _AREA_SCENE:
        c, h = RECT["center"], RECT["half"]
        rect = ShapeDesc("rectangle", transform.translate(c) @ transform.rotate([1, 0, 0], 180)
                         @ transform.scale([h[0], h[1], 1.0]), SRC, emitter=area(RECT["L"]))
        sph = ShapeDesc("sphere", np.eye(4), SRC, emitter=area(SPH["L"]), center=SPH["center"],
                        radius=SPH["radius"])
        s = sensor([0, 0, 0.5], [0, 0, 0], [0, 1, 0], 120, 24)
        sc = scene_of(s, [plane(6.0), rect, sph])

        def L(x):
            E = RECT["L"] * polygon_factor(x, rect_corners(c, h))
            d = SPH["center"].reshape(3, *([1] * (x.ndim - 1))) - x
            dist = np.sqrt(np.sum(d * d, axis=0))
            E = E + np.pi * SPH["L"] * (SPH["radius"] / dist) ** 2 * d[2] / dist
            return PLANE_RHO / np.pi * E
        _AREA_SCENE["scene"] = sc
        _AREA_SCENE["expected"] = pixel_average(sc, L)
    return _AREA_SCENE["scene"], _AREA_SCENE["expected"]


# plain path tracing selects no area lights, so one light selection covers it
AREA_CASES = [(s, v) for s in ("power", "uniform") for v in ESTIMATOR_VARIANTS
              if not (v["estimator"] == "bsdf" and s == "uniform")]


@pytest.mark.parametrize("selection,variant", AREA_CASES,
                         ids=[f"{s}-{variant_id(v)}" for s, v in AREA_CASES])
def test_area_lights_over_plane(selection, variant):
    """L = ρ/π (E_rect + E_sphere): a rectangle light parallel to the plane and a sphere
    light wholly above its horizon, direct light only."""
    scene, expected = area_scene()
    spp = 64
    mean, var = render(scene, spp, seed=8, max_depth=2, light_selection=selection, **variant)
    check_image(mean, var, spp, expected, f"area lights {selection} {variant}")


@pytest.mark.parametrize("variant", ESTIMATOR_VARIANTS, ids=variant_id)
def test_disk_light_over_plane(variant):
    """A disk light facing down (the 512-gon of the disk shape, through Lambert's formula)."""
    center, radius, Ld = np.array([0.1, 0.0, 1.0]), 0.7, 1.5
    m = transform.translate(center) @ transform.rotate([1, 0, 0], 180) @ transform.scale(radius)
    disk = ShapeDesc("disk", m, SRC, emitter=area(Ld))
    s = sensor([0, 0, 0.5], [0, 0, 0], [0, 1, 0], 100, 16)
    sc = scene_of(s, [plane(5.0), disk])
    v, _ = shapes.disk()
    rim = transform.transform_points(m, v[1:])
    expected = pixel_average(sc, lambda x: PLANE_RHO / np.pi * Ld * polygon_factor(x, rim))
    # on the axis, the polygon is the disk: E = π L r² / (h² + r²)
    on_axis = polygon_factor(np.array([[0.1], [0.0], [0.0]]), rim)[0]
    assert abs(on_axis / (np.pi * radius ** 2 / (1 + radius ** 2)) - 1) < 1e-4
    spp = 48
    mean, var = render(sc, spp, seed=9, max_depth=2, **variant)
    check_image(mean, var, spp, expected, f"disk light {variant}")


_ENV = np.array([0.5, 1.0, 2.0])


@pytest.mark.parametrize("hemisphere", ["cosine", "uniform"])
@pytest.mark.parametrize("variant", ESTIMATOR_VARIANTS, ids=variant_id)
def test_environment_over_plane(hemisphere, variant):
    """A one-sided diffuse plane under a constant sky: L = ρ · L_env (direct only)."""
    s = sensor([0, 0, 1.0], [0, 0, 0], [0, 1, 0], 90, 16)
    sc = scene_of(s, [plane(5.0)], [EmitterDesc("constant", SRC, radiance=_ENV)])
    spp = 48
    mean, var = render(sc, spp, seed=10, max_depth=2, hemisphere=hemisphere, **variant)
    check_image(mean, var, spp, PLANE_RHO * _ENV, f"environment {hemisphere} {variant}")


def test_environment_seen_directly():
    """Camera rays that miss everything see L_env (max_depth 1)."""
    s = sensor([0, 0, 1.0], [0, 0, 2.0], [0, 1, 0], 60, 8)
    sc = scene_of(s, [plane(5.0)], [EmitterDesc("constant", SRC, radiance=_ENV)])
    mean, var = render(sc, 4, seed=11, max_depth=1)
    np.testing.assert_allclose(mean, np.broadcast_to(_ENV, mean.shape), rtol=1e-6)
    assert np.all(var <= 1e-12)


# -- determinism -------------------------------------------------------------------------------
_ROOM = {}


def room():
    """A closed room with every kind of material and light, for the determinism tests."""
    if not _ROOM:
        s = sensor([0, 0, -0.5], [0, 0, 1], [0, 1, 0], 70, 24)
        walls = ShapeDesc("cube", transform.scale(2.0), SRC, bsdf=diffuse([0.7, 0.6, 0.5]),
                          flip_normals=True)
        lamp = ShapeDesc("rectangle", transform.translate([0, 1.99, 0.5]) @ transform.rotate([1, 0, 0], 90)
                         @ transform.scale(0.4), SRC, emitter=area([8.0, 7.0, 6.0]))
        glass = ShapeDesc("sphere", np.eye(4), SRC, bsdf=BSDFDesc("dielectric", dict(
            int_ior=1.5, ext_ior=1.0, specular_reflectance=np.ones(3),
            specular_transmittance=np.ones(3)), SRC), center=np.array([-0.6, -1.4, 0.9]), radius=0.6)
        metal = ShapeDesc("sphere", np.eye(4), SRC, bsdf=BSDFDesc("roughconductor", dict(
            alpha=0.2, eta=np.array([0.2, 0.9, 1.1]), k=np.array([3.9, 2.4, 2.2]),
            specular_reflectance=np.ones(3), fresnel_none=False), SRC),
            center=np.array([0.8, -1.5, 1.2]), radius=0.5)
        bulb = ShapeDesc("sphere", np.eye(4), SRC, emitter=area([3.0, 3.0, 3.0]),
                         center=np.array([1.2, 1.2, 1.5]), radius=0.15)
        pt = EmitterDesc("point", SRC, intensity=np.array([1.0, 1.5, 2.0]), position=np.array([-1.0, 1.0, 0.0]))
        _ROOM["scene"] = scene_of(s, [walls, lamp, glass, metal, bulb], [pt], max_depth=-1)
    return _ROOM["scene"]


def images(scene, steps, **kw):
    settings = dict(estimator="mis", seed=12, threads=2)
    settings.update(kw)
    with Render(scene, Settings(**settings)) as r:
        for k in steps:
            r.step(k)
        return r.mean(), r.variance(), r.spp


def test_deterministic_however_the_passes_are_grouped():
    sc = room()
    a = images(sc, [8])
    b = images(sc, [1] * 8)
    c = images(sc, [3, 5])
    assert a[2] == b[2] == c[2] == 8
    assert np.isfinite(a[0]).all() and a[0].max() > 0
    for other in (b, c):
        assert np.array_equal(a[0], other[0]), np.abs(a[0] - other[0]).max()
        assert np.array_equal(a[1], other[1])


def test_deterministic_across_threads_and_wave_sizes():
    sc = room()
    a = images(sc, [6], threads=2)
    for kw in (dict(threads=1), dict(threads=2, wave_size=256), dict(threads=1, wave_size=1000),
               dict(threads=2, wave_size=1 << 20)):
        b = images(sc, [2, 4], **kw)
        assert np.array_equal(a[0], b[0]), (kw, np.abs(a[0] - b[0]).max())
        assert np.array_equal(a[1], b[1]), kw


@pytest.mark.parametrize("variant", ESTIMATOR_VARIANTS + [dict(estimator="nee", hemisphere="uniform",
                                                                light_selection="uniform")],
                         ids=variant_id)
def test_deterministic_every_estimator(variant):
    sc = room()
    settings = dict(variant)
    a = images(sc, [4], threads=1, **settings)
    b = images(sc, [1, 3], threads=2, wave_size=512, **settings)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_different_seeds_differ():
    sc = room()
    a = images(sc, [2], seed=1)
    b = images(sc, [2], seed=2)
    assert not np.array_equal(a[0], b[0])
