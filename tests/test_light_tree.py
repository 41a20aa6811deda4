"""The light tree (renderer/lights/tree.py): selection by importance at the shading point.

- χ² of the lights the tree picks at random shading points against the pmf it reports, which
  sums to one over the lights, with and without the lobes of glossy receivers, and of the
  coarse walk of deep vertices (stopping at the cut);
- p_light of the lights that BSDF-sampled rays hit (what MIS weighs) equals the pdf of the
  light sample that produced the same point;
- the walk takes at most ⌈log₂ n⌉ levels (one numpy step each for every path) for 10,000 lights;
- renders with it are unbiased (z-test of the image mean against the references), and the
  environment stays outside the tree with its share of the power.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from renderer import Render, Settings, metrics, vec
from renderer.lights import WALK_DEPTH, LightContext, LightSampler
from renderer.lights.tree import NO_LOBE, LightBounds, LightTree, lobe_alpha2
from renderer.scene import transform
from renderer.scene.compile import Scene
from renderer.scene.description import (EmitterDesc, IntegratorDesc, SceneDescription, SensorDesc,
                                        ShapeDesc, Source)

from common import REFERENCES, builtin_scene

try:
    from . import stats
except ImportError:            # tests/ is not a package: pytest puts it on sys.path
    import stats

ALPHA = 0.01
N_TESTS = 29                   # Bonferroni over the statistical tests of this module
LEVEL = dict(alpha=ALPHA, n_tests=N_TESTS)
SRC = Source("test_light_tree.py", 0, "test")


def random_bounds(n, seed):
    """n lights in a 10-unit box: small triangles facing random ways, spheres, points; powers
    over three decades."""
    g = np.random.default_rng(seed)
    lo = g.uniform(-5, 5, (3, n))
    size = g.uniform(0.01, 0.5, (3, n)) * (g.random(n) < 0.8)       # a fifth are points
    w = g.normal(size=(3, n))
    w /= np.linalg.norm(w, axis=0)
    omni = g.random(n) < 0.3                                           # spheres and points
    return LightBounds(lo, lo + size, 10.0 ** g.uniform(0, 3, n), w,
                       np.where(omni, -1.0, 1.0), np.zeros(n))


# the first choice is among the cut's nodes: the lights themselves for 7, lights and a node
# of two for 9, nodes of lights for 60 and 500
@pytest.mark.parametrize("n_lights,seed", [(7, 1), (9, 4), (60, 2), (500, 3)])
def test_tree_picks_lights_with_the_pmf_it_reports(n_lights, seed):
    tree = LightTree(random_bounds(n_lights, seed))
    g = np.random.default_rng(100 + seed)
    for k in range(3):
        p = g.uniform(-6, 6, 3)
        n_draws = 200_000
        pb = np.repeat(p.reshape(3, 1), n_draws, axis=1).astype(np.float32)
        u = stats.uniforms(n_draws, 1, seed=1000 * seed + k)[0]
        s = tree.sample(pb, u)
        pmf_all = tree.pmf(np.arange(n_lights), pb[:, :n_lights])
        assert s.levels <= tree.depth
        # a walk may end at a node whose lights all turn out unable to light p: that mass is
        # lost (no light sample), which wastes a sample but biases nothing
        assert 0.5 < pmf_all.sum() <= 1 + 1e-6, pmf_all.sum()      # float32 branch probabilities
        # every light whose own bound says it may light p can be picked
        own = tree.importance(tree.leaf_of, pb[:, :n_lights])
        assert np.all(pmf_all[own > 0] > 0)
        picked = s.pmf > 0
        # the pmf reported with each sample is the pmf of that light at p, exactly
        assert np.array_equal(s.pmf[picked], tree.pmf(s.light[picked], pb[:, picked]))
        counts = np.bincount(s.light[picked], minlength=n_lights)
        lost = (n_draws - picked.sum(), n_draws * max(1 - pmf_all.sum(), 0))
        stats.check(stats.chi2_counts(counts, n_draws * pmf_all, remainder=lost,
                                      name=f"tree of {n_lights} lights at {np.round(p, 2)}", **LEVEL))


def random_receivers(n, g, sides=(0, 1, 2)):
    """Receivers (4, n): random normals, and the sides each takes light from among sides."""
    r = g.normal(size=(3, n))
    return np.concatenate([r / np.linalg.norm(r, axis=0), g.choice(sides, (1, n))]).astype(np.float32)


@pytest.mark.parametrize("n_lights,seed,sides", [(7, 21, 1), (9, 22, 2), (60, 23, 1), (500, 24, 2)])
def test_tree_with_a_receiver_picks_lights_with_the_pmf_it_reports(n_lights, seed, sides):
    """With the receiver's cosine bound (one side: nodes wholly below get nothing) and a
    light outside the tree in the first choice (extra), the pmf over the lights and the
    light outside sums to one and the picks follow it."""
    tree = LightTree(random_bounds(n_lights, seed))
    g = np.random.default_rng(400 + seed)
    p = g.uniform(-6, 6, 3)
    n_draws = 200_000
    pb = np.repeat(p.reshape(3, 1), n_draws, axis=1).astype(np.float32)
    recv = np.repeat(random_receivers(1, g, (sides,)), n_draws, axis=1)
    extra = np.full((1, n_draws), 0.3 * tree.unit * float(tree.choose_in_cut(pb[:, :1])[1][-1, 0]),
                    np.float32)                                 # a light outside, 0.3 of the cut
    s = tree.sample(pb, stats.uniforms(n_draws, 1, seed=5000 + seed)[0], recv=recv, extra=extra)
    every = np.arange(n_lights + 1)
    m = len(every)
    pmf_all = tree.pmf(every, pb[:, :m], recv=recv[:, :m], extra=extra[:, :m])
    assert 0.5 < pmf_all.sum() <= 1 + 1e-6, pmf_all.sum()
    if sides == 2:              # both sides: the bound is positive wherever the light's own is
        own = tree.pmf(np.arange(n_lights), pb[:, :n_lights])
        assert np.all(pmf_all[:-1][own > 0] > 0)
    picked = s.pmf > 0
    assert np.array_equal(s.pmf[picked], tree.pmf(s.light[picked], pb[:, picked], recv=recv[:, picked],
                                                  extra=extra[:, picked]))
    counts = np.bincount(s.light[picked], minlength=m)
    lost = (n_draws - picked.sum(), n_draws * max(1 - pmf_all.sum(), 0))
    stats.check(stats.chi2_counts(counts, n_draws * pmf_all, remainder=lost,
                                  name=f"tree of {n_lights} lights, receiver of {sides} sides", **LEVEL))


def test_the_receiver_bound_holds_for_every_point_of_the_box():
    """cos θ'n bounds the receiver's cosine toward every point of a node's box: one side
    max(0, cos θ), both sides |cos θ|; random boxes, normals and shading points."""
    from renderer.lights.tree import receiver_term
    g = np.random.default_rng(31)
    for sides in (1, 2):
        lo = g.uniform(-2, 2, (3, 200))
        size = g.uniform(0.01, 1.5, (3, 200))
        tree = LightTree(LightBounds.omnidirectional(lo, lo + size, np.ones(200)))
        p = g.uniform(-3, 3, (3, 200)).astype(np.float32)
        recv = random_receivers(200, g, (sides,))
        c = (tree.lo + tree.hi)[:, tree.leaf_of] / 2
        r2 = vec.dot(tree.hi - tree.lo, tree.hi - tree.lo)[tree.leaf_of] / 4
        to_p = tuple((p - c).astype(np.float32))
        d2 = vec.dot(p - c, p - c)
        inv_d = (1 / np.sqrt(d2)).astype(np.float32)
        sin2 = np.minimum(r2 / d2, 1)
        bound = receiver_term(recv, to_p, inv_d, np.sqrt(sin2).astype(np.float32),
                              np.sqrt(1 - sin2).astype(np.float32), r2 / d2 >= 1)
        q = lo[:, :, None] + size[:, :, None] * g.random((3, 200, 500))      # points in each box
        to_q = q - p[:, :, None].astype(np.float64)
        cos = (recv[:3, :, None] * to_q).sum(0) / np.linalg.norm(to_q, axis=0)
        most = np.abs(cos).max(1) if sides == 2 else np.maximum(cos, 0).max(1)
        assert np.all(bound >= most - 1e-5), (bound - most).min()
        assert np.mean(bound < 0.999) > 0.2                 # and it is no trivial bound


@pytest.mark.parametrize("n_lights,seed", [(60, 12), (500, 13)])
def test_the_coarse_walk_picks_lights_with_the_pmf_it_reports(n_lights, seed):
    """Deep vertices stop at the cut and pick among its node's lights by power."""
    tree = LightTree(random_bounds(n_lights, seed))
    g = np.random.default_rng(300 + seed)
    pb = np.repeat(g.uniform(-6, 6, (3, 1)), 200_000, axis=1).astype(np.float32)
    s = tree.sample(pb, stats.uniforms(200_000, 1, seed=4000 + seed)[0], coarse=True)
    assert s.levels == 1
    pmf_all = tree.pmf(np.arange(n_lights), pb[:, :n_lights], coarse=True)
    assert 0.99 < pmf_all.sum() <= 1 + 1e-6, pmf_all.sum()
    picked = s.pmf > 0
    assert np.array_equal(s.pmf[picked], tree.pmf(s.light[picked], pb[:, picked], coarse=True))
    counts = np.bincount(s.light[picked], minlength=n_lights)
    lost = (200_000 - picked.sum(), 200_000 * max(1 - pmf_all.sum(), 0))
    stats.check(stats.chi2_counts(counts, 200_000 * pmf_all, remainder=lost,
                                  name=f"coarse walk, {n_lights} lights", **LEVEL))


def random_lobes(n, g, a2=(0.0001, 0.04, 0.3)):
    """Lobes (4, n) of glossy receivers: random mirror directions, α² among a2."""
    r = g.normal(size=(3, n))
    return np.concatenate([r / np.linalg.norm(r, axis=0), g.choice(a2, (1, n))]).astype(np.float32)


@pytest.mark.parametrize("n_lights,seed,a2", [(9, 5, 0.0001), (60, 6, 0.04), (500, 7, 0.3)])
def test_tree_with_a_glossy_lobe_picks_lights_with_the_pmf_it_reports(n_lights, seed, a2):
    tree = LightTree(random_bounds(n_lights, seed))
    g = np.random.default_rng(200 + seed)
    p = g.uniform(-6, 6, 3)
    n_draws = 200_000
    pb = np.repeat(p.reshape(3, 1), n_draws, axis=1).astype(np.float32)
    lobe = np.repeat(random_lobes(1, g, (a2,)), n_draws, axis=1)
    s = tree.sample(pb, stats.uniforms(n_draws, 1, seed=3000 + seed)[0], lobe)
    pmf_all = tree.pmf(np.arange(n_lights), pb[:, :n_lights], lobe[:, :n_lights])
    assert 0.5 < pmf_all.sum() <= 1 + 1e-6, pmf_all.sum()
    # the lobe term is positive: it takes no light away from those their bounds allow
    no_lobe = tree.pmf(np.arange(n_lights), pb[:, :n_lights])
    assert np.all(pmf_all[no_lobe > 0] > 0)
    picked = s.pmf > 0
    assert np.array_equal(s.pmf[picked], tree.pmf(s.light[picked], pb[:, picked], lobe[:, picked]))
    counts = np.bincount(s.light[picked], minlength=n_lights)
    lost = (n_draws - picked.sum(), n_draws * max(1 - pmf_all.sum(), 0))
    stats.check(stats.chi2_counts(counts, n_draws * pmf_all, remainder=lost,
                                  name=f"tree of {n_lights} lights, lobe α² {a2}", **LEVEL))


def test_a_glossy_lobe_favours_the_light_in_its_mirror_direction():
    """Two equal lights at equal distances: a rough conductor's lobe aimed at one picks it
    nearly always, the other keeps a chance; α² = 1 is no lobe at all."""
    lo = np.array([[-2.0, 2.0], [2.0, 2.0], [0.0, 0.0]])
    tree = LightTree(LightBounds.omnidirectional(lo, lo + 0.01, np.ones(2)))
    p = np.zeros((3, 2), np.float32)
    r = np.array([-1.0, 1.0, 0.0]) / np.sqrt(2)
    pmf = tree.pmf(np.arange(2), p, np.tile(np.append(r, 0.01)[:, None], 2).astype(np.float32))
    assert pmf[0] > 0.99 and 0 < pmf[1] < 0.01
    flat = tree.pmf(np.arange(2), p, np.tile(np.append(r, NO_LOBE)[:, None], 2).astype(np.float32))
    assert np.array_equal(flat, tree.pmf(np.arange(2), p))


def test_lobes_of_the_veach_plates():
    """α² of the plates' roughness (0.3, 0.12, 0.04, 0.01), NO_LOBE for the diffuse backdrop."""
    scene = builtin_scene("veach_mis")
    a2 = sorted(lobe_alpha2(m) for m in scene.materials)
    np.testing.assert_allclose(a2, [0.01 ** 2, 0.04 ** 2, 0.12 ** 2, 0.3 ** 2, NO_LOBE, NO_LOBE],
                               rtol=1e-6)


def test_tree_pmf_follows_the_shading_point():
    """Two equal lights: the nearer one is picked more often; a light facing away, never."""
    lo = np.array([[-4.0, 4.0], [0.0, 0.0], [0.0, 0.0]])
    w = np.array([[0.0, 0.0], [1.0, -1.0], [0.0, 0.0]])                # up, and down
    tree = LightTree(LightBounds(lo, lo + 0.1, np.ones(2), w, np.ones(2), np.zeros(2)))
    p = np.array([[-3.0], [2.0], [0.0]], np.float32)                     # above both
    pmf = tree.pmf(np.arange(2), np.repeat(p, 2, axis=1))
    assert pmf[0] == 1 and pmf[1] == 0


def sensor():
    return SensorDesc(fov=45.0, fov_axis="x", near_clip=1e-3, far_clip=1e3,
                      to_world=transform.lookat([0, 0, 5], [0, 0, 0], [0, 1, 0]),
                      width=8, height=8, spp=1, source=SRC)


def rect_light(center, half, radiance):
    m = transform.translate(center) @ transform.rotate([1, 0, 0], 180) @ transform.scale([half[0], half[1], 1])
    return ShapeDesc("rectangle", m, SRC, emitter=EmitterDesc("area", SRC, radiance=np.full(3, radiance)))


def sphere_light(center, radius, radiance):
    return ShapeDesc("sphere", np.eye(4), SRC, emitter=EmitterDesc("area", SRC, radiance=np.full(3, radiance)),
                     center=np.asarray(center, np.float64), radius=float(radius))


def lights_scene(emitters=()):
    shapes = [rect_light((x, 0.5 * x, 3.0 + 0.3 * x), (0.3, 0.2), 1.0 + x * x) for x in range(-3, 4)]
    shapes += [sphere_light((1.5, -1.0, 2.5), 0.2, 4.0), sphere_light((-2.0, 1.5, 4.0), 0.4, 0.5)]
    return Scene(SceneDescription("tree", sensor(), IntegratorDesc(), shapes, list(emitters)))


@pytest.mark.parametrize("p,glossy,depth", [([0.0, 0.0, 0.0], False, 0), ([2.5, -1.0, 1.0], False, 0),
                                            ([-1.0, 2.0, 1.5], False, WALK_DEPTH),
                                            ([0.5, 0.5, 0.5], True, 0),
                                            ([0.3, -0.5, 0.5], True, WALK_DEPTH),
                                            ([0.2, 0.1, 0.3], "receiver", 0)])
def test_p_light_of_a_hit_is_the_pdf_of_the_light_sample(p, glossy, depth):
    """What MIS weighs a BSDF sample by: p = P(light) · p(y) of the point it hit on a light,
    at the origin of the ray (with the lobe of the point it left), equals the pdf with which
    light sampling produced that point."""
    scene = lights_scene()
    ls = LightSampler(scene.lights, "tree")
    n = 20_000
    us = stats.uniforms(n, 4, seed=77 + int(10 * p[0]))
    pb = np.repeat(np.asarray(p, np.float64).reshape(3, 1), n, axis=1)
    # glossy: half the points with lobes of several roughnesses, half without
    lobe = random_lobes(n, np.random.default_rng(8), (0.001, 0.05, NO_LOBE)) if glossy else None
    # receiver: normals toward the lamps (+z), of every kind of side, with the sky around
    recv = None
    if glossy == "receiver":
        recv = random_receivers(n, np.random.default_rng(9))
        recv[:3] = np.abs(recv[:3]) * np.array([[0.3], [0.3], [1.0]], np.float32)
        recv[:3] /= np.linalg.norm(recv[:3], axis=0)
    s = ls.sample(LightContext(pb.astype(np.float32), None, lobe, depth, recv), (us[0], us[1]),
                  (us[2], us[3]))
    ok = np.flatnonzero(s.valid)
    assert len(ok) > n // 4
    # where the light sample's ray arrives: trace it and ask the sampler's pdf of what it hits
    origin = pb[:, ok].astype(np.float32)
    wi = np.asarray(s.wi[:, ok], np.float32)
    prim, _, _, t = scene.intersect(origin, wi)
    dist = vec.length(s.target[:, ok] - pb[:, ok])
    same = (prim >= 0) & (np.abs(t - dist) < 1e-3 * dist)     # not another light in front
    assert same.mean() > 0.9
    on, prim, dist = ok[same], prim[same], dist[same]
    sphere = np.take(scene.tri_sphere, prim)
    area = scene.lights.area
    tri = np.take(area.of_triangle, prim)
    cos_l = np.where(tri >= 0, -vec.dot(s.wi[:, on], np.take(area.n, np.maximum(tri, 0), axis=1)), 1.0)
    found = ls.found(prim, sphere, origin[:, same], wi[:, same], dist, cos_l)
    assert sum(len(f.rays) for f in found) == len(on)          # every ray found its light
    pdf = ls.pdf(found, LightContext(origin[:, same], None, None if lobe is None else lobe[:, on],
                                     depth, None if recv is None else recv[:, on]), len(on))
    np.testing.assert_allclose(pdf, s.pdf_light[on], rtol=2e-3)
    # and the kind's own p(y) of what was found is the sample's, P(light) left out of both
    for f in found:
        np.testing.assert_allclose(f.kind.pdf(f.hit), s.pdf[on[f.rays]], rtol=2e-3)


FAR = [EmitterDesc("constant", SRC, radiance=np.array([0.1, 0.1, 0.1])),
       EmitterDesc("directional", SRC, irradiance=np.full(3, 2.0), direction=np.array([0.3, -1.0, 0.2]))]


@pytest.mark.parametrize("glossy,depth,far", [(False, 0, False), (True, 0, False),
                                              (True, WALK_DEPTH, False), (False, 0, True),
                                              (True, 0, True), (True, WALK_DEPTH, True)])
def test_select_and_pmf_agree_exactly(glossy, depth, far):
    """far: with the sky and a directional light, and receivers of every kind."""
    scene = lights_scene(FAR if far else ())
    ls = LightSampler(scene.lights, "tree")
    g = np.random.default_rng(5)
    p = g.uniform(-3, 3, (3, 50_000)).astype(np.float32)
    us = stats.uniforms(50_000, 2, seed=6)
    lobe = random_lobes(50_000, g, (0.0001, 0.1, NO_LOBE)) if glossy else None
    ctx = LightContext(p, None, lobe, depth, random_receivers(50_000, g) if far else None)
    pick, select = ls.selection.select(ctx, *us)
    assert np.array_equal(ls.selection.pmf(pick, ctx)[select > 0], select[select > 0])
    if far:                             # and the pmf over every entry sums to one at a point
        every = np.arange(ls.count)
        for k in range(5):
            one = ctx.cols(np.full(ls.count, k))
            total = ls.selection.pmf(every, one).sum()
            assert total <= 1 + 1e-6 and (total > 0.99 or total == 0), total


def test_the_walk_is_logarithmic_for_10000_lights():
    n = 10_000
    tree = LightTree(random_bounds(n, 9))
    assert tree.depth <= 2 * math.log2(n) + 2
    assert tree.depth == math.ceil(math.log2(n))            # the median split balances it
    g = np.random.default_rng(10)
    p = g.uniform(-6, 6, (3, 65_536)).astype(np.float32)
    s = tree.sample(p, g.random(65_536))
    assert s.levels <= tree.depth                           # one numpy step per level
    assert (s.pmf > 0).mean() > 0.9                        # little mass lost at dead nodes


def test_the_sky_is_weighed_by_the_irradiance_it_can_bring():
    """The sky shares the walk's first choice with the tree's cut: L · π at a surface that
    only reflects, times its share q of the balance heuristic against the BSDF's samples
    (selection.mis_share: 1/4π against cosine sampling's 2/3π), against the cut's
    importance in the same units (W/m²); the pdf of a ray that escapes is P(sky | x) / 4π;
    the sky's share of the samples is P(sky | x)."""
    env = EmitterDesc("constant", SRC, radiance=np.array([0.2, 0.2, 0.2]))
    scene = lights_scene([env])
    ls = LightSampler(scene.lights, "tree")
    recv = np.array([[0.0], [0.0], [1.0], [1.0]], np.float32)        # facing the lamps, one side
    at = LightContext(np.zeros((3, 1), np.float32), None, None, 0, recv)
    sky_entry = ls.start[id(scene.lights.environment)]
    p_sky = float(ls.selection.pmf(np.array([sky_entry]), at)[0])
    tree = ls.selection.tree
    cut, _ = tree.choose_in_cut(at.p, None, recv)
    q = (1 / (4 * np.pi)) / (1 / (4 * np.pi) + 2 / (3 * np.pi))
    sky = 0.2 * np.pi * q
    assert math.isclose(p_sky, sky / (sky + tree.unit * float(cut.sum())), rel_tol=1e-6)
    assert 0.05 < p_sky < 0.95
    escaped = ls.escaped(at.p, np.array([[0.0], [0.0], [1.0]], np.float32))
    assert math.isclose(float(ls.pdf(escaped, at, 1)[0]), p_sky / (4 * np.pi), rel_tol=1e-12)
    n = 100_000
    us = stats.uniforms(n, 4, seed=12)
    s = ls.sample(LightContext(np.zeros((3, n), np.float32), None, None, 0, np.tile(recv, n)),
                  (us[0], us[1]), (us[2], us[3]))
    sky = ~np.asarray(np.broadcast_to(s.finite, (n,)))
    stats.check(stats.chi2_counts([sky.sum(), n - sky.sum()], [n * p_sky, n * (1 - p_sky)],
                                  name="sky share", **LEVEL))


def down(a, k, se=False):
    h, w = a.shape[0] // k, a.shape[1] // k
    a = a.reshape(h, k, w, k, 3)
    return np.sqrt((a * a).sum(axis=(1, 3))) / (k * k) if se else a.mean(axis=(1, 3))


@pytest.mark.parametrize("scene,estimator", [("veach_mis", "mis"), ("many_lights", "mis"),
                                             ("many_lights", "nee")])
def test_renders_with_the_tree_are_unbiased(scene, estimator):
    ref, ref_se = np.load(REFERENCES / f"{scene}.npy"), np.load(REFERENCES / f"{scene}.stderr.npy")
    k = 4
    h, w = ref.shape[0] // k, ref.shape[1] // k
    st = Settings(estimator=estimator, light_selection="tree", seed=3, width=w, height=h)
    with Render(builtin_scene(scene), st) as r:
        r.step(32)
        z = metrics.bias_z(r.mean(), r.stderr(), down(ref, k), down(ref_se, k, se=True))
    assert np.all(np.abs(z) < 4), z


@pytest.mark.parametrize("a2", [0.01, 0.09, 0.5])
def test_the_glossy_lobes_mean_density_is_that_of_its_samples(a2):
    """What the sky's MIS share weighs a glossy receiver by (selection.bsdf_density):
    ∫ p² dω = (α⁴ + α² + 1) / 12πα² of GGX's samples at normal view, p = D(h) / 4, against
    the Monte Carlo mean of p at half vectors drawn with D(h) cos θh; cosine sampling's
    2 / 3π where that is larger (and where no lobe is known)."""
    from renderer.lights.selection import P_COSINE, bsdf_density
    g = np.random.default_rng(int(a2 * 100))
    u = g.random(400_000)
    cos2 = 1 / (1 + a2 * u / (1 - u))                       # tan²θh = α² u / (1 − u)
    D = a2 / (np.pi * (cos2 * (a2 - 1) + 1) ** 2)
    lobe = np.array([[0.0], [0.0], [1.0], [a2]], np.float32)
    expected = max(float(np.mean(D / 4)), 2 / (3 * np.pi))
    assert math.isclose(float(bsdf_density(lobe)[0]), expected, rel_tol=0.02)
    assert math.isclose(float(bsdf_density(None)), P_COSINE, rel_tol=1e-6)


def few_lights_scene():
    """Two lamps (two triangles each, one twice the other's size), a sphere light, the sky
    and the sun: 7 lights, a scene of few lights (selection.FEW_LIGHTS)."""
    shapes = [rect_light((-1.0, 0.0, 3.0), (0.4, 0.2), 3.0), rect_light((1.5, 0.5, 2.5), (0.2, 0.2), 6.0),
              sphere_light((0.0, -1.5, 2.0), 0.3, 2.0)]
    return Scene(SceneDescription("few", sensor(), IntegratorDesc(), shapes, list(FAR)))


@pytest.mark.parametrize("glossy", [False, True])
def test_few_lights_pick_by_importance_with_the_pmf_they_report(glossy):
    """A scene of few lights weighs each emitter at once (no walk): the picks at a point
    follow the pmf that select() reports, which sums to one over the lights, is what pmf()
    gives of the light picked, gives a lamp's two triangles the same share of it (their
    areas are equal) and is the tree's importance of the emitter's box."""
    from renderer.lights.selection import FEW_LIGHTS
    scene = few_lights_scene()
    ls = LightSampler(scene.lights, "tree")
    sel = ls.selection
    assert ls.count <= FEW_LIGHTS and sel.few is not None
    n = 200_000
    g = np.random.default_rng(31)
    for k, p in enumerate(([0.0, 0.0, 0.0], [1.0, 0.5, 1.5])):
        pts = np.repeat(np.array(p, np.float32).reshape(3, 1), n, axis=1)
        recv = np.tile(random_receivers(1, g, (1, 2)), n)
        lobe = np.tile(random_lobes(1, g, (0.05,)), n) if glossy else None
        ctx = LightContext(pts, None, lobe, 0, recv)
        us = stats.uniforms(n, 2, seed=40 + k)
        pick, select = sel.select(ctx, *us)
        assert np.array_equal(sel.pmf(pick, ctx), select)
        every = np.arange(ls.count)
        pmf = sel.pmf(every, ctx.cols(np.zeros(ls.count, np.int64)))
        assert math.isclose(pmf.sum(), 1.0, rel_tol=1e-6)
        assert math.isclose(pmf[0], pmf[1], rel_tol=1e-6) and math.isclose(pmf[2], pmf[3], rel_tol=1e-6)
        counts = np.bincount(pick, minlength=ls.count)
        live = pmf > 0
        assert counts[~live].sum() == 0
        stats.check(stats.chi2_counts(counts[live], n * pmf[live], name=f"few lights at {p}", **LEVEL))
