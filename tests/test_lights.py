"""Statistical tests of light selection and of the lights: the alias table's distribution,
the selection weights, and each light's points and pdfs (χ², t-tests against solid angles and
irradiance in closed form).
Fixed seeds; every test at the level stats.SAMPLING_LEVEL."""
from __future__ import annotations

import numpy as np
import pytest

from renderer import vec
from renderer.scene import transform
from renderer.scene.description import (EmitterDesc, IntegratorDesc, SceneDescription,
                                  SensorDesc, ShapeDesc, Source)
from renderer.lights.selection import AliasTable, selection_weights
from renderer.lights import Light, LightContext, LightHit, LightSampler
from renderer.lights.base import LightsWithoutShape
from renderer.scene.compile import Scene

try:
    from . import stats
except ImportError:            # tests/ is not a package: pytest puts it on sys.path
    import stats

LEVEL = stats.SAMPLING_LEVEL

SRC = Source("test_lights.py", 0, "test")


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


def at(p):
    """The light context of shading points p (3, N), as light sampling sees them."""
    return LightContext(p, None, None, 0)


def draw(sampler, p, n, seed):
    us = stats.uniforms(n, 4, seed)
    pb = np.repeat(np.asarray(p, np.float64).reshape(3, 1), n, axis=1)
    return full(sampler.sample(at(pb), (us[0], us[1]), (us[2], us[3])), n)


def hit(i, origin, d=None, dist=None, cos_l=None):
    """What rays from `origin` (3, n) found on light i (n,) of a kind."""
    i = np.asarray(i)
    origin = np.broadcast_to(np.asarray(origin, np.float64).reshape(3, -1), (3, len(i)))
    return LightHit(i, origin, d, dist, cos_l)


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
    inv = 1 / s.pdf_light
    stats.check(stats.t_test_mean(inv, omega, name=f"rectangle solid angle from {p}", **LEVEL))
    proj = polygon_irradiance_factor(p, np.array([0, 0, 1.0]), c)
    stats.check(stats.t_test_mean(s.wi[2] * inv, proj, name=f"rectangle projected solid angle {p}", **LEVEL))
    # P(light) · p(y) of the same point had a BSDF sample hit it: the rectangle's two
    # triangles each picked with P = ½ (equal power), p(y) = r² / (A_tri cosθy) of the kind
    np.testing.assert_allclose(s.select, 0.5)
    np.testing.assert_allclose(s.pdf_light, 0.5 * s.pdf)
    q = s.target - np.array([[0], [0], [-1.0]]) * push
    dist = vec.length(q - p[:, None])
    cos_l = s.wi[2]                       # the light faces down: cosθy = wi · (0, 0, 1)
    origin = np.repeat(p[:, None], n, axis=1)
    prim = scene.intersect(origin.astype(np.float32), np.asarray(s.wi, np.float32))[0]
    assert np.all(prim >= 0)               # the ray toward each sample finds the rectangle
    found = ls.found(prim, None, origin, s.wi, dist, cos_l)
    assert len(found) == 1 and found[0].kind is scene.lights.area
    np.testing.assert_allclose(ls.pdf(found, at(origin), n), s.pdf_light, rtol=1e-5)
    i = scene.lights.area.of_triangle[prim]
    np.testing.assert_allclose(scene.lights.area.pdf(hit(i, origin, s.wi, dist, cos_l)), s.pdf, rtol=1e-5)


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
    stats.check(stats.t_test_mean(1 / s.pdf_light, exact, name="small far rectangle", **LEVEL))


def test_triangle_light_back_side_is_invalid():
    scene = build([rect_light((0, 0, 2.0), (0.5, 0.5), 1.0)])
    ls = LightSampler(scene.lights)
    s = draw(ls, [0.2, 0.1, 3.0], 10_000, seed=32)      # above a light that faces down
    assert not s.valid.any()
    assert np.all(s.Le == 0) and np.all(s.pdf == 0) and np.all(s.pdf_light == 0)


def cone_frame_sampler(ls, p, c, n):
    """Sampled directions of a sphere light expressed in a frame around the cone axis."""
    axis = (np.asarray(c, np.float64) - p) / np.linalg.norm(np.asarray(c, np.float64) - p)
    s_, t_ = transform.coordinate_system(axis)

    def sample(u1, u2, u3, u4):
        pb = np.repeat(p.reshape(3, 1), n, axis=1)
        out = full(ls.sample(at(pb), (u1, u2), (u3, u4)), n)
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
    np.testing.assert_allclose(s.pdf_light, s.pdf)                  # the only light: P = 1
    sphere = scene.lights.spheres
    np.testing.assert_allclose(sphere.pdf(hit([0], p)), 1 / (2 * np.pi * omc), rtol=1e-6)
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
    assert np.all(scene.lights.spheres.pdf(hit([0], [0.1, 0.2, 0.3])) == 0)


def test_environment_light_sampling():
    scene = build([], [EmitterDesc("constant", SRC, radiance=np.array([1.0, 2.0, 3.0]))])
    ls = LightSampler(scene.lights)
    n = 200_000

    def sample(u1, u2, u3, u4):
        s = full(ls.sample(at(np.zeros((3, n))), (u1, u2), (u3, u4)), n)
        assert not s.finite.any() and s.valid.all()
        np.testing.assert_allclose(s.pdf, 1 / (4 * np.pi))
        np.testing.assert_allclose(s.pdf_light, 1 / (4 * np.pi))
        np.testing.assert_allclose(s.Le, np.broadcast_to(np.array([[1.0], [2.0], [3.0]]), (3, n)))
        return s.wi
    r = stats.chi2_test_2d(sample, lambda w: np.full(np.shape(w)[1:], 1 / (4 * np.pi)),
                           stats.sphere_domain(), n=n, bins=(20, 20), dims=4, seed=34,
                           name="environment light", **LEVEL)
    stats.check(r)
    d = np.array([[0.0], [0.6], [0.8]])
    assert np.isclose(ls.environment.pdf(hit([0], [0, 0, 0], d)), 1 / (4 * np.pi))
    assert np.isclose(ls.pdf(ls.escaped(np.zeros((3, 1)), d), at(np.zeros((3, 1))), 1), 1 / (4 * np.pi))
    np.testing.assert_allclose(ls.Le(ls.escaped(np.zeros((3, 1)), d), 1), [[1.0], [2.0], [3.0]])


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
    np.testing.assert_allclose(ls.selection.table.pmf, pmf, rtol=1e-9)
    n = 600_000
    p = np.zeros(3)
    s = draw(ls, p, n, seed=35 + (policy == "power"))
    on_sphere = np.abs(vec.length(s.target - c_sph[:, None]) - r_sph) < 1e-4
    kinds = np.where(s.delta, 2, np.where(on_sphere, 1, 0))
    counts = np.bincount(kinds, minlength=3)
    stats.check(stats.chi2_counts(counts, n * np.array([pmf[0] + pmf[1], pmf[2], pmf[3]]),
                                  name=f"light kinds picked ({policy})", **LEVEL))
    # p = P(light) · p(y): the kinds' p(y) leave the selection probability out
    np.testing.assert_allclose(s.pdf_light, s.select * s.pdf, rtol=1e-15)
    np.testing.assert_allclose(s.pdf_light[s.delta], pmf[3], rtol=1e-6)
    np.testing.assert_allclose(s.pdf[s.delta], 1)
    np.testing.assert_allclose(s.Le[:, s.delta], I / np.sum((pt - p) ** 2), rtol=1e-6)
    sin2 = r_sph ** 2 / np.sum((c_sph - p) ** 2)
    omc = sin2 / (1 + np.sqrt(1 - sin2))
    np.testing.assert_allclose(s.pdf_light[kinds == 1], pmf[2] / (2 * np.pi * omc), rtol=1e-6)
    np.testing.assert_allclose(s.pdf[kinds == 1], 1 / (2 * np.pi * omc), rtol=1e-6)
    # irradiance at p on a surface facing +z
    cos = np.maximum(s.wi[2], 0)
    est = np.where(s.valid, s.Le[0] * cos / np.where(s.pdf_light > 0, s.pdf_light, 1), 0)
    dc = np.linalg.norm(c_sph - p)
    E = (L_rect * polygon_irradiance_factor(p, np.array([0, 0, 1.0]), rect_corners(center, half))
         + np.pi * L_sph * sin2 * (c_sph[2] - p[2]) / dc
         + I * (pt[2] - p[2]) / np.linalg.norm(pt - p) ** 3)
    stats.check(stats.t_test_mean(est, E, name=f"irradiance from the light sampler ({policy})", **LEVEL))


# ============================================================================================
# The light contract (renderer/lights/base.py)
# ============================================================================================
def every_kind_scene():
    """A rectangle, a sphere, a point, a spot, a directional light, a constant sky and a
    projector."""
    spot = EmitterDesc("spot", SRC, intensity=np.full(3, 4.0), cutoff_angle=40.0, beam_width=20.0,
                       to_world=transform.translate([0.5, 0.5, 2.5]) @ transform.rotate([1, 0, 0], 180))
    sun = EmitterDesc("directional", SRC, irradiance=np.full(3, 0.5),
                      direction=np.array([0.0, 0.6, -0.8]))
    sky = EmitterDesc("constant", SRC, radiance=np.array([0.1, 0.2, 0.3]))
    projector = EmitterDesc("projector", SRC, irradiance=np.array([1.0, 0.8, 0.6]), fov=50.0,
                            scale=2.0, to_world=transform.translate([-0.5, 0.0, 3.0])
                            @ transform.rotate([1, 0, 0], 180))
    return build([rect_light((0.0, 0.0, 2.0), (0.5, 0.7), 2.0), sphere_light([1.5, 0.0, 2.5], 0.4, 5.0)],
                 [point_light([-1.0, 1.0, 1.5], 3.0), spot, sun, sky, projector])


def kind_classes():
    """Every class a module of renderer/lights/ defines that is a Light."""
    import importlib
    import inspect
    import pkgutil
    import renderer.lights as package
    out = []
    for m in pkgutil.iter_modules(package.__path__):
        module = importlib.import_module(f"renderer.lights.{m.name}")
        out += [c for _, c in inspect.getmembers(module, inspect.isclass)
                if issubclass(c, Light) and c.__module__ == module.__name__]
    return out


def test_every_kind_is_a_light_that_keeps_the_contract():
    """Each kind of renderer/lights/ subclasses Light, is concrete, and has what its flags ask
    for: a kind rays can find (delta False) found, pdf and Le, a finite kind bounds; the
    scene's kinds are these; a kind that breaks the contract is refused where it is defined."""
    import inspect
    from dataclasses import fields
    from renderer.lights import SceneLights
    kinds = [c for c in kind_classes() if not inspect.isabstract(c)]
    names = {c.__name__ for c in kinds}
    assert names == {"AreaLights", "SphereLights", "PointLights", "SpotLights", "DirectionalLights",
                     "EnvironmentLight", "EnvMapLight", "ProjectorLights"}, names
    for cls in kinds:
        for member in ("sample", "power", "count") + (() if cls.delta else ("found", "pdf", "Le")) \
                + (() if cls.infinite else ("bounds",)):
            assert getattr(cls, member) is not getattr(Light, member), (cls.__name__, member)
    scene = every_kind_scene()
    assert {type(k).__name__ for k in scene.lights.kinds()} == names - {"EnvMapLight"}
    assert [f.name for f in fields(SceneLights)] == ["area", "spheres", "environment", "points",
                                                     "spots", "directionals", "projectors"]

    with pytest.raises(TypeError, match="found, pdf, Le"):
        class Glowing(Light):            # a kind rays can find, without their pdf or radiance
            count, power = 1, np.ones(1)

            def sample(self, p, i, u1, u2):
                raise AssertionError

            def bounds(self):
                raise AssertionError
    with pytest.raises(TypeError, match="bounds"):
        class Lamp(LightsWithoutShape):  # a finite delta light the tree could not place
            count, power = 1, np.ones(1)

            def sample(self, p, i, u1, u2):
                raise AssertionError


@pytest.mark.parametrize("policy", ["uniform", "power", "tree"])
def test_the_sampler_writes_p_once_for_every_policy(policy):
    """p = P(light) · p(y) bit for bit for every kind, P(light) being what the policy's
    pmf gives the light picked (exactly), and summing to one over the lights."""
    scene = every_kind_scene()
    ls = LightSampler(scene.lights, policy)
    assert ls.count == 2 + 1 + 1 + 1 + 1 + 1 + 1
    n = 50_000
    g = np.random.default_rng(41)
    p = np.vstack([g.uniform(-1, 1, (2, n)), g.uniform(-0.5, 0.5, (1, n))]).astype(np.float32)
    ctx = at(p)
    us = stats.uniforms(n, 4, seed=42)
    s = full(ls.sample(ctx, (us[0], us[1]), (us[2], us[3])), n)
    # every sample, valid or not: an invalid one was drawn with that density all the same
    np.testing.assert_array_equal(s.pdf_light, s.select * s.pdf)
    assert np.all(s.pdf_light[s.valid] > 0)
    entry, select = ls.selection.select(ctx, us[0], us[1])
    np.testing.assert_array_equal(select, s.select)
    np.testing.assert_array_equal(ls.selection.pmf(entry, ctx), select)
    # P(light | x) sums to one over the lights at every x (the tree's depends on x)
    total = sum(ls.selection.pmf(np.full(200, e), at(p[:, :200])) for e in range(ls.count))
    np.testing.assert_allclose(total, 1, rtol=1e-6)
    # every kind was picked, and gave its own p(y): delta lights 1, the sky 1/4π
    kinds = np.take(ls.kind_of, entry)
    assert set(kinds) == set(range(len(ls.kinds)))
    for k, kind in enumerate(ls.kinds):
        if kind.delta:
            assert np.all(s.pdf[kinds == k] == 1)
    np.testing.assert_allclose(s.pdf[kinds == ls.kinds.index(scene.lights.environment)], 1 / (4 * np.pi))


@pytest.mark.parametrize("kind", ["area", "spheres", "environment", "envmap"])
def test_what_a_ray_finds_has_the_density_and_radiance_of_the_sample(kind):
    """For every kind rays can find: shoot a ray toward each light sample; the light the ray
    finds (found), its p(y) (pdf) and its radiance (Le) are the sample's."""
    from renderer.lights import EnvMapLight
    scene = every_kind_scene()
    if kind == "envmap":
        g = np.random.default_rng(3)
        light = EnvMapLight.from_image(g.uniform(0.1, 4.0, (9, 16, 3)), 1.5,
                                       transform.rotate([0, 1, 0], 30), 10.0)
    else:
        light = getattr(scene.lights, kind)
    n = 20_000
    g = np.random.default_rng(43)
    p = np.vstack([g.uniform(-1, 1, (2, n)), g.uniform(-0.5, 0.5, (1, n))])
    i = g.integers(0, light.count, n)
    us = stats.uniforms(n, 2, seed=44)
    s = full(light.sample(p, i, us[0], us[1]), n)
    ok = np.flatnonzero(s.valid)
    assert len(ok) > n // 2
    origin, d = p[:, ok].astype(np.float32), np.asarray(s.wi[:, ok], np.float32)
    if light.infinite:
        got = LightHit(np.zeros(len(ok), np.int64), origin, d, None, None)
        assert light.found(np.zeros(len(ok), np.int32), None) is None
        on = np.arange(len(ok))
    else:
        prim, u, v, t = scene.intersect(origin, d)
        hit_any = prim >= 0
        surf = scene.surface(prim[hit_any], u[hit_any], v[hit_any], t[hit_any], origin[:, hit_any], d[:, hit_any])
        found = light.found(surf.prim, surf.sphere)
        on = np.flatnonzero(hit_any)[found >= 0]
        assert len(on) > 0.9 * len(ok)       # (the other light may stand in front)
        same = found[found >= 0] == i[ok][on]
        assert same.mean() > 0.9
        on, mine = on[same], np.flatnonzero(found >= 0)[same]
        cos_l = -vec.dot(d[:, on], surf.ng[:, mine])
        got = LightHit(found[mine], origin[:, on], d[:, on], surf.t[mine], cos_l)
    np.testing.assert_allclose(light.pdf(got), s.pdf[ok][on], rtol=2e-3)
    np.testing.assert_allclose(np.broadcast_to(light.Le(got), (3, len(on))), s.Le[:, ok][:, on],
                               rtol=1e-3)
