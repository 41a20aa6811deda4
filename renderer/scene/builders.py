"""One builder per category of plugin: a checked plugin element -> the record of
description.py (the integrator, the sensor with its film, filter and sampler, BSDFs,
textures, shapes with their meshes, emitters), with Mitsuba's defaults and refusals.

Builders is the loader's part that holds them (loader.py's _Loader is one; its BUILDERS table
names them by tag).
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import shapes
from . import transform as tf
# the module, not its names: renderer.bsdfs imports scene.specs, so either package may be
# imported first; the registry is only read once a scene is loaded
from .. import bsdfs, imageio, textures
from .checks import NEGATIVE_LOBES
from .description import (BSDFDesc, EmitterDesc, IntegratorDesc, MeshData, SamplerDesc,
                          SensorDesc, ShapeDesc, Source)
from .obj import read_obj
from .ply import read_ply
from .serialized import read_serialized
from .specs import Plugin
from .xml import Node, fail, parse_float


@dataclass
class _Film:
    width: int
    height: int
    source: Source
    rfilter: tuple[str, float, dict] = ("gaussian", 0.5, {})   # Mitsuba's default filter
    sample_border: bool = False


class Builders:
    """build_CATEGORY(node, parent) for each category, and the parts they share."""

    def build_integrator(self, node: Node, parent: str) -> IntegratorDesc:
        p = self.read_plugin(node)
        v = p.values
        if p.type == "path":
            return IntegratorDesc(max_depth=v["max_depth"], rr_depth=v["rr_depth"],
                                  hide_emitters=v["hide_emitters"])
        shading = v["shading_samples"]
        if shading is not None and (v["emitter_samples"] is not None or
                                    v["bsdf_samples"] is not None):
            fail(p.where("shading_samples"), "give either shading_samples or emitter_samples "
                                             "and bsdf_samples, not both (as in Mitsuba)")
        default = 1 if shading is None else shading
        counts = [default if v[k] is None else v[k] for k in ("emitter_samples", "bsdf_samples")]
        if counts == [0, 0]:
            fail(node, "the direct integrator needs at least one emitter or BSDF sample")
        # emitter_samples light and bsdf_samples BSDF samples, combined by MIS, at the first
        # vertex only
        return IntegratorDesc(max_depth=2, rr_depth=5, hide_emitters=v["hide_emitters"],
                              type="direct", emitter_samples=counts[0], bsdf_samples=counts[1])

    def build_sensor(self, node: Node, parent: str) -> SensorDesc:
        p = self.read_plugin(node)
        v = p.values
        film = p.one("film")
        if film is None:
            film = _Film(768, 576, self.source(node))
            self.warn(node, "no <film>: using Mitsuba's default hdrfilm, 768x576 with the "
                            "gaussian filter")
        sampler = p.one("sampler") or SamplerDesc()
        fov, axis = (self.field_of_view(p, film.width / film.height)
                     if p.type != "orthographic" else (None, "x"))
        if v["far_clip"] <= v["near_clip"]:
            fail(p.where("far_clip"), f"far_clip ({v['far_clip']:g}) must be greater than "
                                      f"near_clip ({v['near_clip']:g})")
        to_world = v["to_world"]
        if p.type == "orthographic":          # its scale sets the extent of the view
            if tf.is_singular(to_world) or not tf.is_affine(to_world):
                fail(p.where("to_world"), "the orthographic camera's to_world must be an "
                                          "invertible affine transform")
        elif not tf.is_rigid(to_world):
            fail(p.where("to_world"), "the camera's to_world may only rotate and translate: "
                                      "Mitsuba rejects scale factors (and shear) in a camera "
                                      "transform")
        focus = v["focus_distance"] if v["focus_distance"] is not None else v["far_clip"]
        return SensorDesc(fov=fov, fov_axis=axis, near_clip=v["near_clip"],
                          far_clip=v["far_clip"], to_world=to_world, width=film.width,
                          height=film.height, spp=sampler.sample_count,
                          source=self.source(node), rfilter=film.rfilter[0],
                          rfilter_stddev=film.rfilter[1], rfilter_params=film.rfilter[2],
                          sample_border=film.sample_border,
                          type=p.type, aperture_radius=v.get("aperture_radius", 0.0),
                          focus_distance=focus, sampler=sampler)

    @staticmethod
    def field_of_view(p: Plugin, aspect: float) -> tuple[float, str]:
        """Mitsuba's parse_fov(): `fov` along `fov_axis`, or else a 35 mm camera's diagonal
        angle for `focal_length` (default 50mm); the horizontal angle must be in (0, 180)."""
        v = p.values
        if v["fov"] is not None:
            if v["focal_length"] is not None:
                fail(p.where("focal_length"), "give either fov or focal_length, not both")
            fov, axis = v["fov"], v["fov_axis"] or "x"
        else:
            if v["fov_axis"] is not None:
                fail(p.where("fov_axis"), "fov_axis only applies together with fov")
            text = v["focal_length"] or "50mm"
            node = p.where("focal_length")
            f = parse_float(text[:-2] if text.endswith("mm") else text, node, "focal_length")
            if f <= 0:
                fail(node, f"focal_length '{text}' must be positive (e.g. \"50mm\")")
            fov = math.degrees(2 * math.atan(math.hypot(36.0, 24.0) / (2 * f)))
            axis = "diagonal"
        x_fov = _horizontal_fov(fov, axis, aspect)
        if not 0 < x_fov < 180:
            fail(p.where("fov"), f"the horizontal field of view ({x_fov:g} degrees for "
                                 f"fov {fov:g} along {axis} at aspect {aspect:g}) must be less "
                                 f"than 180")
        return fov, axis

    def build_film(self, node: Node, parent: str) -> _Film:
        p = self.read_plugin(node)
        rfilter = p.one("rfilter") or _Film.rfilter    # none given: Mitsuba's gaussian
        if p.values["sample_border"] and rfilter[0] in NEGATIVE_LOBES:
            fail(p.where("sample_border"), f"sample_border with the {rfilter[0]} filter is not "
                                           f"supported: PathLab samples the border from the "
                                           f"filter, which its negative lobes keep from being "
                                           f"a density; use the gaussian or tent filter")
        return _Film(p.values["width"], p.values["height"], self.source(node), rfilter,
                     p.values["sample_border"])

    def build_rfilter(self, node: Node, parent: str) -> tuple[str, float, dict]:
        """(type, the gaussian's stddev, the other filters' parameters)."""
        p = self.read_plugin(node)
        params = {k: v for k, v in p.values.items() if k != "stddev"}
        return p.type, p.values.get("stddev", 0.5), params

    def build_sampler(self, node: Node, parent: str) -> SamplerDesc:
        """A sampler and its sample count rounded as Mitsuba's sampler of that type does."""
        p = self.read_plugin(node)
        n = p.values["sample_count"]
        rounded = SAMPLE_COUNT[p.type](n)
        if rounded != n:
            self.warn(p.where("sample_count"), f"the {p.type} sampler takes {rounded} samples "
                                               f"per pixel for sample_count {n} (as Mitsuba "
                                               f"rounds it)")
        return SamplerDesc(p.type, rounded, p.values["seed"])

    def build_bsdf(self, node: Node, parent: str) -> BSDFDesc:
        p = self.read_plugin(node)
        desc = bsdfs.REGISTRY[p.type].describe(p)
        for name, value in desc.params.items():     # textured colours: see read_texture
            if isinstance(value, textures.Texture):
                desc.textures[name] = value
        cls = bsdfs.REGISTRY[p.type]
        for name, texture in desc.textures.items():
            if texture.mean is None and name in cls.needs_mean:
                fail(p.given[name], f"{p.type} cannot take a {texture.kind} texture as its "
                                    f"{name}: it weighs its lobes by the mean colour of its "
                                    f"textures, which a {texture.kind} texture does not have "
                                    f"(Mitsuba 3 refuses it too)")
            # the value of the description (its mean; a placeholder without one: the
            # material's kernel looks the texture up at every hit, BSDF.at)
            desc.params[name] = (texture.mean_1 if name in cls.texturable_numbers else
                                 texture.mean) if texture.mean is not None else np.ones(3)
        if len(desc.nested) > 1 and any(inner.textures for inner in desc.nested):
            inner = next(inner for inner in desc.nested if inner.textures)
            fail(node, f"PathLab can texture a BSDF nested in {p.type} only when it is the "
                       f"only one (the same on both sides): the {inner.type} at line "
                       f"{inner.source.line} has a textured {', '.join(inner.textures)}")
        return desc

    def build_texture(self, node: Node, parent: str) -> textures.Texture:
        p = self.read_plugin(node)
        v = p.values
        if p.type == "checkerboard":
            return textures.Checkerboard(v["color0"], v["color1"], v["to_uv"])
        if p.type == "mesh_attribute":
            if not v["name"].startswith(("vertex_", "face_")):
                fail(p.where("name"), f"mesh_attribute name '{v['name']}' must start with "
                                      f"'vertex_' or 'face_' (as in Mitsuba), e.g. vertex_color")
            return textures.MeshAttribute(v["name"], v["scale"])
        name = v["filename"]
        if not name.strip():
            fail(p.where("filename"), "filename is empty")
        where = self.source(p.where("filename"))
        return textures.load_bitmap(self.resolve(p.where("filename"), name), v["raw"],
                                    v["filter_type"], v["wrap_mode"], v["to_uv"],
                                    dict(file=where.file, line=where.line, element="texture"))

    def build_shape(self, node: Node, parent: str) -> ShapeDesc:
        p = self.read_plugin(node)
        v = p.values
        shape = ShapeDesc(type=p.type, to_world=v["to_world"], source=self.source(node),
                          bsdf=p.one("bsdf"), emitter=p.one("emitter"),
                          id=node.attrs.get("id"), flip_normals=v["flip_normals"])
        if p.type == "sphere":
            self.fold_sphere(p, shape)
        elif p.type in ("obj", "ply", "serialized"):
            self.attach_mesh(p, shape)
        elif p.type == "cylinder":
            self.fold_cylinder(p, shape)
        self.check_attributes(node, shape)
        return shape

    @staticmethod
    def fold_cylinder(p: Plugin, shape: ShapeDesc):
        """Mitsuba's cylinder: the unit cylinder (radius 1, z in [0, 1], no caps) mapped by
        to_world · translate(p0) · frame(p1 − p0) · scale(radius, radius, |p1 − p0|),
        tessellated finely (shapes.cylinder) with its exact normals at the vertices."""
        v = p.values
        axis = v["p1"] - v["p0"]
        length = float(np.linalg.norm(axis))
        if not length > 0:
            fail(p.where("p1"), "p0 and p1 of a cylinder coincide (it has no length)")
        s, t = tf.coordinate_system(axis / length)
        frame = np.eye(4)
        frame[:3, 0], frame[:3, 1], frame[:3, 2] = s, t, axis / length
        m = (v["to_world"] @ tf.translate(v["p0"]) @ frame
             @ tf.scale([v["radius"], v["radius"], length]))
        g = m[:3, :3].T @ m[:3, :3]            # the columns' lengths² and dot products
        tol = 1e-5 * np.sqrt(g[0, 0] * g[2, 2])
        if not (abs(g[0, 0] - g[1, 1]) <= 1e-5 * g[0, 0] and abs(g[0, 1]) <= 1e-5 * g[0, 0]
                and abs(g[0, 2]) <= tol and abs(g[1, 2]) <= tol):
            fail(p.where("to_world"), "a cylinder's to_world may only rotate, translate and "
                                      "scale its cross-section uniformly (Mitsuba keeps it "
                                      "circular)")
        vertices, faces, normals, uv = shapes.cylinder(
            rings=shapes.cylinder_rings(np.sqrt(g[0, 0]), np.sqrt(g[2, 2])))
        shape.to_world = m
        shape.mesh = MeshData(vertices=vertices, faces=faces, normals=normals, uv=uv)

    @staticmethod
    def fold_sphere(p: Plugin, shape: ShapeDesc):
        """Mitsuba's sphere: object-to-world = to_world * translate(center) * scale(radius);
        we keep that matrix and its world-space center and radius."""
        v = p.values
        s = tf.uniform_scale(v["to_world"])
        if s is None:
            fail(p.where("to_world"), "a sphere's to_world may only rotate, translate and "
                                      "scale uniformly (a non-uniform scale would make an "
                                      "ellipsoid)")
        shape.to_world = v["to_world"] @ tf.translate(v["center"]) @ tf.scale(v["radius"])
        shape.center = tf.transform_points(v["to_world"], v["center"])
        shape.radius = float(v["radius"] * s)
        if not (np.all(np.isfinite(shape.center)) and math.isfinite(shape.radius)
                and shape.radius > 0):
            fail(p.node, f"the sphere's world-space center {shape.center} and radius "
                         f"{shape.radius:g} are out of floating-point range")

    def attach_mesh(self, p: Plugin, shape: ShapeDesc):
        v = p.values
        name = v["filename"]
        if not name.strip():
            fail(p.where("filename"), "filename is empty")
        path = self.resolve(p.where("filename"), name)
        kind = p.type
        if not os.path.exists(path):
            folders = self.search_folders(p.where("filename").file)
            fail(p.where("filename"), f"{kind} file '{name}' not found (looked in "
                                      f"{', '.join(dict.fromkeys(folders))})")
        if kind != "serialized" and not name.lower().endswith("." + kind):
            self.warn(p.where("filename"), f"'{name}' does not end in .{kind}; reading it as "
                                           f"{kind.upper()}")
        where = Source(p.where("filename").file, p.where("filename").line, "shape")
        if kind == "obj":
            mesh = read_obj(path, where)
            if mesh.uv is not None and v["flip_tex_coords"]:
                mesh.uv[:, 1] = 1 - mesh.uv[:, 1]       # Mitsuba's default: v' = 1 − v
        elif kind == "ply":
            mesh = read_ply(path, where)
        else:
            mesh = read_serialized(path, v["shape_index"], where)
        shape.face_normals = v["face_normals"]
        if shape.face_normals:
            mesh.normals = None                       # flat shading: drop the file's normals
        shape.mesh = mesh
        shape.smooth_normals = not shape.face_normals and mesh.normals is None

    def build_emitter(self, node: Node, parent: str) -> EmitterDesc:
        kind = node.attrs.get("type")
        if parent == "shape" and kind != "area":
            fail(node, f"a shape can only carry an area emitter, not '{kind}'")
        if parent == "scene" and kind == "area":
            fail(node, "an area emitter must be nested inside the <shape> that emits")
        p = self.read_plugin(node)
        v = p.values
        source = self.source(node)
        if p.type in ("area", "constant"):
            return EmitterDesc(type=p.type, source=source, radiance=v["radiance"])
        if p.type == "spot":
            beam = v["beam_width"] if v["beam_width"] is not None else v["cutoff_angle"] * 0.75
            if beam > v["cutoff_angle"]:
                fail(p.where("beam_width"), f"beam_width = {beam:g} is invalid: must be <= "
                                            f"cutoff_angle = {v['cutoff_angle']:g} (as in Mitsuba)")
            texture = v["texture"]
            if texture is not None and not isinstance(texture, textures.Texture):
                fail(p.where("texture"), "a spot light's texture must vary over the beam (a "
                                         "<texture> such as a bitmap), as Mitsuba requires; "
                                         "give a constant colour as its intensity instead")
            return EmitterDesc(type="spot", source=source, intensity=v["intensity"],
                               to_world=v["to_world"], cutoff_angle=v["cutoff_angle"],
                               beam_width=beam, texture=texture)
        if p.type == "projector":
            return self.projector(p, source)
        if p.type == "directional":
            return EmitterDesc(type="directional", source=source, irradiance=v["irradiance"],
                               direction=self.emitter_direction(p))
        if p.type == "envmap":
            m = v["to_world"][:3, :3]
            if not np.allclose(m.T @ m, np.eye(3), atol=1e-5):
                fail(p.given["to_world"], "the to_world of an envmap must be a rotation (no "
                                          "scale or shear)")
            return EmitterDesc(type="envmap", source=source, image=self.read_envmap(p),
                               scale=v["scale"], to_world=v["to_world"])
        if v["position"] is not None and v["to_world"] is not None:
            fail(p.given["to_world"], "give either position or to_world, not both (as in "
                                      "Mitsuba)")
        position = v["to_world"][:3, 3].copy() if v["to_world"] is not None else (
            v["position"] if v["position"] is not None else np.zeros(3))
        return EmitterDesc(type="point", source=source, intensity=v["intensity"],
                           position=position)

    def projector(self, p: Plugin, source: Source) -> EmitterDesc:
        """Mitsuba's projector: a perspective camera run backwards, its irradiance image (or
        colour) on the plane z = 1 of its frame; the field of view as the perspective
        camera's, at the aspect of the image (1 for a colour)."""
        v = p.values
        image = v["irradiance"]
        if isinstance(image, textures.Texture) and not isinstance(image, textures.Bitmap):
            fail(p.given["irradiance"], f"a projector's irradiance must be a bitmap or a colour "
                                        f"(a {image.kind} texture has no image size to "
                                        f"project)")
        textured = isinstance(image, textures.Texture)
        aspect = image.width / image.height if textured else 1.0
        fov, axis = self.field_of_view(p, aspect)
        if not tf.is_rigid(v["to_world"]):
            fail(p.where("to_world"), "the projector's to_world may only rotate and translate "
                                      "(as a camera's)")
        return EmitterDesc(type="projector", source=source, to_world=v["to_world"],
                           texture=image if textured else None,
                           irradiance=None if textured else image, scale=v["scale"],
                           fov=_horizontal_fov(fov, axis, aspect))

    def read_envmap(self, p: Plugin) -> np.ndarray:
        """The lat-long image of an envmap: (H, W, 3) float32 linear RGB, H ≥ 3, W ≥ 2 (as
        Mitsuba requires). Radiance .hdr here, OpenEXR (and PNG / JPEG) by the bitmap reader."""
        name = p.values["filename"]
        node = p.where("filename")
        if not name.strip():
            fail(node, "filename is empty")
        path = self.resolve(node, name)
        if not os.path.isfile(path):
            fail(node, f"envmap '{name}': file not found" if not os.path.exists(path) else
                 f"envmap '{name}': is a directory, not an image")
        with open(path, "rb") as fh:
            head = fh.read(16)
        if imageio.is_rgbe(head):
            try:
                image = imageio.read_rgbe(path)
            except (OSError, ValueError) as e:
                fail(node, f"envmap '{name}': cannot read the Radiance .hdr image: {e}")
        elif head.startswith(ENVMAP_MAGIC):
            where = self.source(node)
            image = textures.read_image(path, False, dict(file=where.file, line=where.line,
                                                          element="emitter"))
        else:
            fail(node, f"envmap '{name}': not an OpenEXR, Radiance .hdr, PNG or JPEG image")
        if image.shape[-1] == 1:
            image = np.repeat(image, 3, axis=-1)
        if image.shape[1] < 2 or image.shape[0] < 3:
            fail(node, f"envmap '{name}': the image is {image.shape[1]}x{image.shape[0]} "
                       f"pixels; an environment map needs at least 2x3 (as in Mitsuba)")
        if not np.isfinite(image).all():
            fail(node, f"envmap '{name}': the image holds NaN or infinite values")
        return np.maximum(image, 0)

    @staticmethod
    def emitter_direction(p: Plugin) -> np.ndarray:
        """A directional light's unit direction: `direction`, or to_world applied to +z."""
        v = p.values
        if v["direction"] is not None and v["to_world"] is not None:
            fail(p.given["to_world"], "give either direction or to_world, not both (as in "
                                      "Mitsuba)")
        if v["to_world"] is not None:
            d, where = v["to_world"][:3, 2], p.given["to_world"]
        else:
            d = v["direction"] if v["direction"] is not None else np.array([0.0, 0.0, 1.0])
            where = p.where("direction")
        length = float(np.linalg.norm(d))
        if not (length > 0 and np.isfinite(length)):
            fail(where, "the direction of a directional emitter is zero (or not finite)")
        return d / length


#: the first bytes of the image files an envmap may name besides .hdr: OpenEXR, PNG, JPEG
ENVMAP_MAGIC = (b"\x76\x2f\x31\x01", b"\x89PNG\r\n\x1a\n", b"\xff\xd8\xff")


def _next_prime(n: int) -> int:
    while any(n % k == 0 for k in range(2, math.isqrt(n) + 1)):
        n += 1
    return n


#: the sample count Mitsuba's samplers take for a requested one (their constructors)
SAMPLE_COUNT: dict[str, Callable[[int], int]] = {
    "independent": lambda n: n,
    "stratified": lambda n: math.ceil(math.sqrt(n)) ** 2,
    "multijitter": lambda n: math.isqrt(n) * -(-n // math.isqrt(n)),
    "orthogonal": lambda n: _next_prime(max(2, math.ceil(math.sqrt(n)))) ** 2,
    "ldsampler": lambda n: 4 ** max(1, math.ceil(math.log(n, 4) - 1e-12)),
}


def _horizontal_fov(fov: float, axis: str, aspect: float) -> float:
    """The x field of view in degrees, as Mitsuba's parse_fov computes it."""
    if axis == "smaller":
        axis = "y" if aspect > 1 else "x"
    elif axis == "larger":
        axis = "x" if aspect > 1 else "y"
    half = math.radians(fov) / 2
    if axis == "x":
        return fov
    if axis == "y":
        return math.degrees(2 * math.atan(math.tan(half) * aspect))
    diagonal = 2 * math.tan(half)
    width = diagonal / math.sqrt(1 + 1 / (aspect * aspect))
    return math.degrees(2 * math.atan(width / 2))
