"""Self-intersection: rays leaving a surface must not hit it again (in the spirit of pbrt-v4's
re-trace tests), for every offset rule the renderer uses, at coordinates from 1e-4 to 1e4."""
from __future__ import annotations

import numpy as np
import pytest

from renderer import vec
from renderer.scene.description import EmitterDesc, IntegratorDesc, SceneDescription, SensorDesc, ShapeDesc, Source, MeshData
from renderer.scene import transform as T
from renderer.scene.compile import OFFSET_SCALE, Scene

SRC = Source("<test>", 1, "test")
N = 20000


def scene_of(shapes):
    sensor = SensorDesc(40, "x", 1e-3, 1e9, T.lookat([0, 0, 5], [0, 0, 0], [0, 1, 0]), 8, 8, 1, SRC)
    return Scene(SceneDescription("<test>", sensor, IntegratorDesc(), shapes, []))


def random_triangle_scene(rng, scale, offset):
    v = offset + scale * rng.normal(size=(3, 3))
    mesh = MeshData(v, np.array([[0, 1, 2]]), None)
    return scene_of([ShapeDesc("obj", np.eye(4), SRC, mesh=mesh)])


def leaving_directions(rng, n_geo, side, count):
    d = rng.normal(size=(3, count))
    d /= np.linalg.norm(d, axis=0)
    along = vec.dot(d, n_geo)
    d = d - n_geo * along                          # tangent part ...
    # ... plus a normal part of the chosen side, from grazing (1e-3) to straight out
    d += n_geo * side * rng.uniform(1e-3, 1, count)
    return (d / np.linalg.norm(d, axis=0)).astype(np.float32)


@pytest.mark.parametrize("scale", [1e-4, 1e-2, 1.0, 1e2, 1e4])
@pytest.mark.parametrize("offset", [0.0, 1.0, 1e3])
def test_rays_leaving_a_triangle_never_hit_it(scale, offset):
    rng = np.random.default_rng(int(scale * 1e4) % 9973 + int(offset))
    hits = 0
    for trial in range(10):
        sc = random_triangle_scene(rng, scale, offset * scale * 10 if offset else 0.0)
        u = rng.random(N).astype(np.float32)
        v = rng.random(N).astype(np.float32)
        fold = u + v > 1
        u, v = np.where(fold, 1 - u, u), np.where(fold, 1 - v, v)
        prim = np.zeros(N, np.int32)
        t = np.zeros(N, np.float32)
        o_dummy = np.zeros((3, N), np.float32)
        surf = sc.surface(prim, u, v, t, o_dummy, o_dummy)
        for side in (1.0, -1.0):
            d = leaving_directions(rng, surf.ng.astype(np.float64), side, N)
            o = sc.spawn(surf.p, surf.ng, surf.mag, d)
            p2, *_ = sc.intersect(o, d)
            hits += int(np.count_nonzero(p2 >= 0))
            # shadow rays toward a point just off the surface, on the same side, are free too
            blocked = sc.occluded(o, d * np.float32(scale), np.ones(N, np.float32))
            hits += int(np.count_nonzero(blocked))
    assert hits == 0, f"{hits} self-intersections at scale {scale}, offset {offset}"


@pytest.mark.parametrize("scale", [1e-4, 1.0, 1e4])
def test_rays_leaving_a_sphere_do_not_hit_it_and_rays_entering_find_the_far_side(scale):
    rng = np.random.default_rng(3)
    center = np.array([0.3, -0.2, 0.1]) * scale * 5
    r = 0.7 * scale
    sc = scene_of([ShapeDesc("sphere", np.eye(4), SRC, center=center, radius=r)])
    # points on the sphere, found by tracing rays from outside at it
    dirs = rng.normal(size=(3, N))
    dirs /= np.linalg.norm(dirs, axis=0)
    start = center[:, None] + 3 * r * dirs
    d_in = (-dirs + 0.3 * rng.normal(size=(3, N)) * 0).astype(np.float32)
    prim, u, v, t = sc.intersect(start.astype(np.float32), d_in)
    assert np.all(prim >= 0)
    surf = sc.surface(prim, u, v, t, start.astype(np.float32), d_in)
    dist = np.linalg.norm(surf.p.astype(np.float64) - center[:, None], axis=0)
    assert np.allclose(dist, r, rtol=1e-5), "hit points lie on the analytic sphere"
    # leaving outward: nothing to hit
    out = leaving_directions(rng, surf.ng.astype(np.float64), 1.0, N)
    o = sc.spawn(surf.p, surf.ng, surf.mag, out, surf.inset)
    p2, *_ = sc.intersect(o, out)
    assert np.count_nonzero(p2 >= 0) == 0
    # going in (refraction): the next hit is the far side, at the chord length
    inward = leaving_directions(rng, surf.ng.astype(np.float64), -1.0, N)
    o = sc.spawn(surf.p, surf.ng, surf.mag, inward, surf.inset)
    p3, u3, v3, t3 = sc.intersect(o, inward)
    assert np.all(p3 >= 0)
    s3 = sc.surface(p3, u3, v3, t3, o, inward)
    chord = -2 * r * vec.dot(inward.astype(np.float64), surf.ng.astype(np.float64))
    # the origin starts the offset δ or `inset` (past an icosphere; None: an analytic sphere)
    # inside the surface, whichever is deeper, which changes a grazing chord by up to about
    # depth / cosθ
    cos = chord / (2 * r)
    depth = np.maximum(surf.mag * OFFSET_SCALE, 0 if surf.inset is None else surf.inset)
    slack = 1e-3 * chord + 2 * depth / cos + 1e-6 * r
    assert np.all(np.abs(s3.t - chord) <= slack)
    assert np.allclose(np.linalg.norm(s3.p.astype(np.float64) - center[:, None], axis=0), r, rtol=1e-5)


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e3])
@pytest.mark.parametrize("height, size, lamp", [(-5.0, 10.0, 1e-3), (-50.0, 100.0, 1e-2), (-1.0, 1.0, 0.5)])
def test_shadow_rays_to_a_small_far_area_light_are_not_blocked_by_it(scale, height, size, lamp):
    """A small lamp near the origin lighting a floor far below: every light sample is
    visible. The shadow ray stops short of the light by more than the float32 rounding of
    its length (before, 99.9 % of these samples were blocked by the lamp itself)."""
    from renderer.lights import LightContext, LightSampler
    from renderer.scene.description import BSDFDesc
    rng = np.random.default_rng(5)
    grey = BSDFDesc("diffuse", {"reflectance": np.full(3, 0.5)}, SRC)
    floor = ShapeDesc("rectangle", T.scale(scale) @ T.translate([0, height, 0]) @ T.rotate([1, 0, 0], -90)
                      @ T.scale(size), SRC, bsdf=grey)
    lamp = ShapeDesc("rectangle", T.scale(scale) @ T.rotate([1, 0, 0], 90) @ T.scale(lamp), SRC, bsdf=grey,
                     emitter=EmitterDesc("area", SRC, radiance=np.full(3, 1.0)))
    sc = scene_of([floor, lamp])
    n = 20000
    u, v = rng.random(n).astype(np.float32), rng.random(n).astype(np.float32)
    fold = u + v > 1
    u, v = np.where(fold, 1 - u, u), np.where(fold, 1 - v, v)
    prim = (rng.random(n) < 0.5).astype(np.int32)            # the floor's two triangles
    zero = np.zeros((3, n), np.float32)
    s = sc.surface(prim, u, v, np.zeros(n, np.float32), zero, zero)
    ls = LightSampler(sc.lights, "power").sample(LightContext(s.p.astype(np.float64), s.ns, None, 0),
                                                 rng.random((2, n)), rng.random((2, n)))
    assert ls.valid.all()
    o = sc.spawn(s.p, s.ng, s.mag, np.asarray(ls.wi, np.float32), s.inset)
    blocked = sc.occluded(o, np.asarray(ls.target - o, np.float32), np.ones(n, np.float32))
    assert not blocked.any(), f"{np.count_nonzero(blocked)} of {n} light samples blocked by their light"
