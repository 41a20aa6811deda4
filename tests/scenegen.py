"""Scene records built in code: transformed copies of loaded scenes, and a hypothesis strategy
that draws random scenes (meshes, analytic shapes, every BSDF with extreme parameters, lights
from tiny and intense to huge and dim, cameras at grazing angles or inside objects)."""
from __future__ import annotations

import copy
from dataclasses import replace

import numpy as np
from hypothesis import strategies as st

from renderer import textures
from renderer.scene import transform as T
from renderer.scene.description import (BSDFDesc, EmitterDesc, IntegratorDesc, MeshData,
                                  SceneDescription, SensorDesc, ShapeDesc, Source)

SRC = Source("<generated>", 1, "scene")


def transformed(desc: SceneDescription, scale: float = 1.0, offset=(0.0, 0.0, 0.0)) -> SceneDescription:
    """The same scene scaled by `scale` about the origin, then moved by `offset`; the image
    must not change (the camera moves with it; radiance does not depend on scale)."""
    d = copy.deepcopy(desc)
    M = T.translate(offset) @ T.scale([scale] * 3)
    for s in d.shapes:
        if s.type == "sphere":
            s.center = (M @ np.append(s.center, 1))[:3]
            s.radius = s.radius * scale
        s.to_world = M @ s.to_world
    for e in d.emitters:
        if e.position is not None:
            e.position = (M @ np.append(e.position, 1))[:3]
            # a point light's irradiance falls as 1/r²: keep the image by scaling I by s²
            e.intensity = e.intensity * scale * scale
    cam = d.sensor.to_world.copy()
    cam[:3, 3] = (M @ np.append(cam[:3, 3], 1))[:3]
    d.sensor.to_world = cam
    d.sensor.near_clip *= scale
    d.sensor.far_clip *= scale
    return d


def _rgb(lo, hi):
    return st.tuples(*[st.floats(lo, hi, allow_nan=False)] * 3).map(np.array)


def bsdfs():
    alpha = st.sampled_from([1e-4, 1e-3, 0.01, 0.2, 0.7, 0.999, 1.0])
    ior = st.sampled_from([1.0001, 1.01, 1.33, 1.5, 2.4, 3.0])
    diffuse = _rgb(0, 1).map(lambda r: BSDFDesc("diffuse", {"reflectance": r}, SRC))
    rough = st.tuples(alpha, _rgb(0, 1), st.booleans()).map(lambda a: BSDFDesc(
        "roughconductor", {"alpha": a[0], "eta": np.array([0.2, 0.9, 1.1]),
                           "k": np.array([3.9, 2.4, 2.2]), "specular_reflectance": a[1],
                           "fresnel_none": a[2], "distribution": "ggx"}, SRC))
    mirror = _rgb(0, 1).map(lambda r: BSDFDesc(
        "conductor", {"eta": np.zeros(3), "k": np.ones(3), "specular_reflectance": r,
                      "fresnel_none": True}, SRC))
    glass = ior.map(lambda n: BSDFDesc(
        "dielectric", {"int_ior": n, "ext_ior": 1.0, "specular_reflectance": np.ones(3),
                       "specular_transmittance": np.ones(3)}, SRC))
    simple = st.one_of(diffuse, rough, mirror)
    twosided = simple.map(lambda b: BSDFDesc("twosided", {}, SRC, nested=[b]))
    # textured diffuse reflectances: a checkerboard, or a tiny image with any lookup
    scale = st.sampled_from([1e-3, 1.0, 7.0, 1e4])
    checker = st.tuples(_rgb(0, 1), _rgb(0, 1), scale).map(
        lambda a: textures.Checkerboard(a[0], a[1], T.scale([a[2], a[2], 1])))
    bitmap = st.tuples(st.integers(1, 3), st.integers(1, 3), st.sampled_from(textures.WRAP_MODES),
                       st.sampled_from(textures.FILTER_TYPES), scale).map(
        lambda a: textures.Bitmap(np.random.default_rng(a[0] * 3 + a[1]).random((a[0], a[1], 3)),
                                  a[3], a[2], T.scale([a[4], a[4], 1])))
    texture = st.one_of(checker, bitmap)
    textured = texture.map(lambda t: BSDFDesc(
        "diffuse", {"reflectance": t.mean}, SRC, textures={"reflectance": t}))
    # textures on the colours of the other BSDFs (their kernels copied per path)
    plastic = st.tuples(ior, st.booleans()).map(lambda a: BSDFDesc(
        "plastic", {"diffuse_reflectance": np.full(3, 0.5), "specular_reflectance": None,
                    "int_ior": a[0], "ext_ior": 1.0, "nonlinear": a[1]}, SRC))
    thin = ior.map(lambda n: BSDFDesc(
        "thindielectric", {"int_ior": n, "ext_ior": 1.0, "specular_reflectance": np.ones(3),
                           "specular_transmittance": np.ones(3)}, SRC))
    on = [(plastic, "diffuse_reflectance"), (plastic, "specular_reflectance"),
          (mirror, "specular_reflectance"), (rough, "eta"), (rough, "k"),
          (glass, "specular_transmittance"), (thin, "specular_reflectance")]
    textured_colour = st.one_of(*[st.tuples(b, texture).map(
        lambda a, name=name: replace(a[0], params={**a[0].params, name: a[1].mean},
                                     textures={name: a[1]})) for b, name in on])
    # textured roughness (α, or α_u and α_v: an anisotropic weave)
    rough_textured = st.tuples(rough, texture, st.booleans()).map(
        lambda a: replace(a[0], params={**a[0].params, "alpha": a[1].mean_1,
                                        **({"alpha_v": a[1].mean_1} if a[2] else {})},
                          textures={"alpha": a[1], **({"alpha_v": a[1]} if a[2] else {})}))
    # BSDFs made of others: a blend by a number or a texture, normal and bump maps
    weight = st.sampled_from([0.0, 0.3, 1.0, 7.0])
    blend = st.tuples(simple, st.one_of(simple, glass), weight, st.one_of(st.none(), texture)).map(
        lambda a: BSDFDesc("blendbsdf", {"weight": a[2] if a[3] is None else a[3].mean_1}, SRC,
                           nested=[a[0], a[1]], textures={} if a[3] is None else {"weight": a[3]}))
    flags = st.tuples(st.booleans(), st.booleans())
    normalmap = st.tuples(simple, texture, flags).map(lambda a: BSDFDesc(
        "normalmap", {"normalmap": a[1].mean, "use_shadowing_function": a[2][0],
                      "flip_invalid_normals": a[2][1]}, SRC, nested=[a[0]],
        textures={"normalmap": a[1]}))
    bumpmap = st.tuples(simple, bitmap, st.sampled_from([0.0, 0.05, 3.0, -1e3]), flags).map(
        lambda a: BSDFDesc("bumpmap", {"scale": a[2], "use_shadowing_function": a[3][0],
                                       "flip_invalid_normals": a[3][1], "height": a[1].mean},
                           SRC, nested=[a[0]], textures={"height": a[1]}))
    # opacity masks: a number (outside [0, 1] too: clamped) or a texture's luminance
    mask = st.tuples(st.one_of(simple, twosided, glass, textured),
                     st.sampled_from([0.0, 0.4, 1.0, -2.0, 5.0]),
                     st.one_of(st.none(), texture)).map(
        lambda a: BSDFDesc("mask", {"opacity": a[1] if a[2] is None else a[2].mean_1}, SRC,
                           nested=[a[0]], textures={} if a[2] is None else {"opacity": a[2]}))
    return st.one_of(diffuse, rough, mirror, glass, twosided, textured, textured_colour,
                     rough_textured, blend, normalmap, bumpmap, mask)


def painted(bsdf: BSDFDesc, kind: str) -> BSDFDesc:
    """A diffuse BSDF whose reflectance is the mesh attribute `kind` (vertex_ or face_paint)."""
    return BSDFDesc("diffuse", {"reflectance": np.ones(3)}, SRC,
                    textures={"reflectance": textures.MeshAttribute(f"{kind}_paint", 0.9)})


def transforms(max_scale=1e4, max_offset=1e4):
    return st.tuples(
        st.floats(np.log10(1 / max_scale), np.log10(max_scale)),
        st.tuples(*[st.floats(-1, 1)] * 3), st.floats(-180, 180),
        st.tuples(*[st.floats(-max_offset, max_offset)] * 3),
        st.tuples(*[st.floats(0.2, 1.0)] * 3),
    ).map(lambda a: T.translate(a[3]) @ T.rotate(np.array(a[1]) + [1e-3, 0, 0], a[2])
          @ T.scale(10 ** a[0] * np.array(a[4])))


@st.composite
def random_scenes(draw, max_shapes=5):
    world = draw(transforms())
    scale = float(np.cbrt(abs(np.linalg.det(world[:3, :3]))))
    shapes = []
    for _ in range(draw(st.integers(0, max_shapes))):
        kind = draw(st.sampled_from(["rectangle", "disk", "cube", "sphere", "obj"]))
        local = draw(transforms(max_scale=3, max_offset=2))
        M = world @ local
        bsdf = draw(st.one_of(st.none(), bsdfs()))
        emitter = None
        if draw(st.integers(0, 3)) == 0:
            radiance = draw(st.sampled_from([1e-4, 1.0, 100.0, 1e5])) * draw(_rgb(0, 1))
            emitter = EmitterDesc("area", SRC, radiance=radiance)
        s = ShapeDesc(kind, M, SRC, bsdf=bsdf, emitter=emitter, flip_normals=draw(st.booleans()))
        if kind == "sphere":
            s.center = (M @ np.array([0, 0, 0, 1.0]))[:3]
            s.radius = scale * draw(st.floats(1e-3, 2.0))
            s.to_world = np.eye(4)
        if kind == "obj":
            n = draw(st.integers(1, 12))
            seed = draw(st.integers(0, 2 ** 31))
            rng = np.random.default_rng(seed)
            v = rng.normal(size=(n + 2, 3))
            if draw(st.booleans()):
                v[1] = v[0]                              # a zero-area triangle
            f = np.array([[0, i + 1, i + 2] for i in range(n)])
            s.mesh = MeshData(v, f, None)
            s.smooth_normals = draw(st.booleans())
            if draw(st.integers(0, 3)) == 0:        # painted by its mesh attributes
                kind = draw(st.sampled_from(["vertex", "face"]))
                s.mesh.attributes = {"vertex_paint": rng.random((n + 2, 3)).astype(np.float32),
                                     "face_paint": rng.random((n, 1)).astype(np.float32)}
                s.bsdf = painted(s.bsdf, kind)
        shapes.append(s)
    emitters = []
    if draw(st.booleans()):
        pos = (world @ np.append(draw(st.tuples(*[st.floats(-3, 3)] * 3)), 1))[:3]
        emitters.append(EmitterDesc("point", SRC, position=pos,
                                    intensity=draw(st.sampled_from([1e-3, 1.0, 1e4])) * np.ones(3) * scale ** 2))
    if draw(st.integers(0, 3)) == 0:
        # a spot light anywhere, turned any way, from a pin-prick cone to the whole sphere
        pos = (world @ np.append(draw(st.tuples(*[st.floats(-3, 3)] * 3)), 1))[:3]
        turn = T.rotate(np.array(draw(st.tuples(*[st.floats(-1, 1)] * 3))) + [1e-3, 0, 0],
                        draw(st.floats(-180, 180)))
        cutoff = draw(st.sampled_from([1e-3, 5.0, 20.0, 90.0, 180.0]))
        # its texture: none, or a tiny image with any lookup, black or blinding in places
        cookie = draw(st.one_of(st.none(), st.tuples(st.integers(1, 3), st.integers(1, 3),
                                                     st.sampled_from([0.0, 1.0, 1e5]))))
        emitters.append(EmitterDesc("spot", SRC, to_world=T.translate(pos) @ turn,
                                    intensity=draw(st.sampled_from([1e-3, 1.0, 1e4])) * np.ones(3) * scale ** 2,
                                    cutoff_angle=cutoff,
                                    beam_width=cutoff * draw(st.sampled_from([0.0, 0.75, 1.0])),
                                    texture=None if cookie is None else textures.Bitmap(
                                        np.random.default_rng(cookie[0]).random((cookie[0], cookie[1], 3))
                                        * cookie[2], "nearest", "clamp")))
    if draw(st.integers(0, 3)) == 0:
        # a projector anywhere, turned any way, from a narrow to an almost flat field of
        # view, showing a colour or a tiny image (black, dim or with a blinding texel)
        pos = (world @ np.append(draw(st.tuples(*[st.floats(-3, 3)] * 3)), 1))[:3]
        turn = T.rotate(np.array(draw(st.tuples(*[st.floats(-1, 1)] * 3))) + [1e-3, 0, 0],
                        draw(st.floats(-180, 180)))
        h, w = draw(st.integers(1, 4)), draw(st.integers(1, 6))
        image = np.random.default_rng(h * 7 + w).random((h, w, 3)) * draw(st.sampled_from([0.0, 1e-3, 1.0]))
        image[draw(st.integers(0, h - 1)), draw(st.integers(0, w - 1))] += draw(st.sampled_from([0.0, 1e5]))
        slide = draw(st.booleans())
        emitters.append(EmitterDesc("projector", SRC, to_world=T.translate(pos) @ turn,
                                    fov=draw(st.sampled_from([1e-3, 30.0, 179.9])),
                                    scale=draw(st.sampled_from([0.0, 1.0, 1e4])) * scale ** 2,
                                    texture=textures.Bitmap(image) if slide else None,
                                    irradiance=None if slide else image[0, 0].astype(np.float64)))
    if draw(st.integers(0, 3)) == 0:
        d = np.array(draw(st.tuples(*[st.floats(-1, 1)] * 3))) + [0, -1e-3, 0]
        emitters.append(EmitterDesc("directional", SRC, direction=d / np.linalg.norm(d),
                                    irradiance=draw(_rgb(0, 5))))
    sky = draw(st.integers(0, 5))
    if sky == 0:
        emitters.append(EmitterDesc("constant", SRC, radiance=draw(_rgb(0, 2))))
    elif sky == 1:
        # an environment map: a tiny image, black, dim or with one blinding texel
        h, w = draw(st.integers(3, 6)), draw(st.integers(2, 8))
        image = np.random.default_rng(h * 10 + w).random((h, w, 3)) * draw(st.sampled_from([0.0, 1e-3, 1.0]))
        image[draw(st.integers(0, h - 1)), draw(st.integers(0, w - 1))] += draw(st.sampled_from([0.0, 1e5]))
        emitters.append(EmitterDesc("envmap", SRC, image=image.astype(np.float32),
                                    scale=draw(st.sampled_from([0.0, 1.0, 3.0])),
                                    to_world=T.rotate([0.3, 1.0, 0.2], draw(st.floats(-180, 180)))))
    # the camera: anywhere near the scene (possibly inside an object), looking at its centre
    # or grazing along a plane
    eye = (world @ np.append(draw(st.tuples(*[st.floats(-4, 4)] * 3)), 1))[:3]
    target = (world @ np.append(draw(st.tuples(*[st.floats(-1, 1)] * 3)), 1))[:3]
    if np.linalg.norm(target - eye) < 1e-6 * max(scale, 1e-30):
        target = eye + np.array([0, 0, scale])
    view = (target - eye) / np.linalg.norm(target - eye)
    up = np.array([0, 1.0, 0]) if abs(view[1]) < 0.99 else np.array([1.0, 0, 0])
    cam = T.lookat(eye, target, up)
    sensor = SensorDesc(draw(st.sampled_from([1.0, 40.0, 120.0, 170.0])), "x", 1e-4 * scale,
                        1e4 * scale + 1e5, cam, 12, 10, 2, SRC)
    integ = IntegratorDesc(max_depth=draw(st.sampled_from([-1, 1, 2, 5, 12])), rr_depth=draw(st.sampled_from([1, 5])))
    return SceneDescription("<generated>", sensor, integ, shapes, emitters)
