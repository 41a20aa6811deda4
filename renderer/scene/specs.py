"""Plugin specs: what each plugin element of a scene file may hold.

A `Spec` lists a plugin's parameters, each a `P` (its kind, default, check, choices), and the
nested objects it may contain. `KIND_TAGS` says which XML tags may give a parameter of each
kind; `P.convert` turns a tag's value into the kind's value (an IOR name via `IOR_TABLE`, a
float into a gray colour). A check returns None for a fine value, else what is allowed.
An element checked against its Spec is a `Plugin`. The BSDFs keep their own Specs (the
`params` of each class in renderer/bsdfs/); `PLUGINS` holds those of the other plugins.
The defaults and limits follow Mitsuba 3 (the plugins' constructors).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from .description import Source
from .xml import Node, fail


def gray(v: float) -> np.ndarray:
    """A uniform (gray) colour."""
    return np.full(3, v, dtype=np.float64)


# ================================================================= checks ==

# A check returns None if the value is fine, else what is allowed.
Check = Callable[[Any], "str | None"]


def in_range(lo: float | None = None, hi: float | None = None, *, lo_open: bool = False,
             hi_open: bool = False) -> Check:
    def check(v):
        vals = np.atleast_1d(np.asarray(v, dtype=np.float64))
        ok = True
        if lo is not None:
            ok &= bool(np.all(vals > lo) if lo_open else np.all(vals >= lo))
        if hi is not None:
            ok &= bool(np.all(vals < hi) if hi_open else np.all(vals <= hi))
        if ok:
            return None
        every = "every component " if vals.size > 1 else ""
        if lo is not None and hi is not None:
            return (f"{every}must be in {'(' if lo_open else '['}{_num(lo)}, {_num(hi)}"
                    f"{')' if hi_open else ']'}")
        if lo is not None:
            return f"{every}must be {'>' if lo_open else '>='} {_num(lo)}"
        return f"{every}must be {'<' if hi_open else '<='} {_num(hi)}"
    return check


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else f"{x:g}"


def max_depth_check(v: int) -> str | None:
    if v == -1 or 1 <= v <= 2**31 - 1:
        return None
    return "must be -1 (unlimited) or >= 1 (0 would render nothing but black)"


UNIT = in_range(0.0, 1.0)
NONNEG = in_range(0.0)
POSITIVE = in_range(0.0, lo_open=True)

# Mitsuba's named indices of refraction (include/mitsuba/render/ior.h).
IOR_TABLE = {
    "vacuum": 1.0, "helium": 1.000036, "hydrogen": 1.000132, "air": 1.000277,
    "carbon dioxide": 1.00045, "water": 1.3330, "acetone": 1.36, "ethanol": 1.361,
    "carbon tetrachloride": 1.461, "glycerol": 1.4729, "benzene": 1.501,
    "silicone oil": 1.52045, "bromine": 1.661, "water ice": 1.31, "fused quartz": 1.458,
    "pyrex": 1.470, "acrylic glass": 1.49, "polypropylene": 1.49, "bk7": 1.5046,
    "sodium chloride": 1.544, "amber": 1.55, "pet": 1.5750, "diamond": 2.419,
}


# ============================================================ parameters ==

# Which XML tags may give a parameter of each kind.
KIND_TAGS = {
    "float": ("float", "integer"),
    "integer": ("integer",),
    "boolean": ("boolean",),
    "string": ("string",),
    "color": ("rgb", "spectrum", "float"),   # a float is a uniform (gray) spectrum
    "ior": ("float", "integer", "string"),   # a number or a name from IOR_TABLE
    "point": ("point", "vector"),
    "transform": ("transform",),
}
PROPERTY_TAGS = {"float", "integer", "boolean", "string", "rgb", "spectrum", "point", "vector",
                 "transform"}
OBJECT_TAGS = ("integrator", "sensor", "film", "rfilter", "sampler", "bsdf", "shape",
               "emitter", "texture")
#: Mitsuba's objects of participating media: outside PathLab's domain (see OUT_OF_DOMAIN)
MEDIA_TAGS = ("medium", "phase", "volume")

REQUIRED = object()                      # marks a parameter without a default


@dataclass(frozen=True)
class P:
    """One plugin parameter: its kind (see KIND_TAGS), its default (None: absent unless
    given; REQUIRED: must be given), an optional check, and for strings the choices
    (compared case-insensitively, as Mitsuba does)."""
    kind: str
    default: Any = None
    check: Check | None = None
    choices: tuple[str, ...] | None = None

    def default_value(self):
        """The default, copied when it is an array (records must not share it)."""
        return self.default.copy() if isinstance(self.default, np.ndarray) else self.default

    def convert(self, value: Any, node: Node):
        """A property tag's value -> this parameter kind's value."""
        if self.kind == "float":
            return float(value)
        if self.kind == "color" and node.tag == "float":
            return gray(value)
        if self.kind == "ior":
            if node.tag != "string":
                return float(value)
            name = value.strip().lower()
            if name not in IOR_TABLE:
                fail(node, f"unknown index of refraction '{value}' (known: "
                           f"{', '.join(IOR_TABLE)}; or give a number)")
            return IOR_TABLE[name]
        if self.choices is not None:
            choice = value.strip().lower()
            if choice not in self.choices:
                fail(node, f"{node.attrs['name']} = '{value}' is invalid: must be one of "
                           f"{', '.join(self.choices)}")
            return choice
        return value


@dataclass(frozen=True)
class Spec:
    params: dict[str, P]
    nested: dict[str, int] = field(default_factory=dict)    # category -> how many at most
    #: the parameters a <texture> may give (the BSDFs say theirs in their classes)
    textured: tuple[str, ...] = ()

    def defaults(self) -> dict[str, Any]:
        """Every parameter at its default (for a plugin element with no parameters)."""
        return {name: p.default_value() for name, p in self.params.items()}


@dataclass
class Plugin:
    """An element checked against its Spec: every parameter's value (given or default),
    the nodes of the given ones, and the nested objects built so far."""
    node: Node
    category: str
    type: str
    values: dict[str, Any]
    given: dict[str, Node]
    nested: dict[str, list[tuple[Node, Any]]]

    def one(self, category: str):
        items = self.nested.get(category, [])
        return items[0][1] if items else None

    def where(self, name: str) -> Node:
        """The node to blame for a parameter: its own element if given, else the plugin."""
        return self.given.get(name, self.node)

    @property
    def source(self) -> Source:
        return Source(self.node.file, self.node.line, self.node.tag)


# ============================================================ plugin table ==

SHAPE_COMMON = {"to_world": P("transform", np.eye(4)), "flip_normals": P("boolean", False)}
SHAPE_NESTED = {"bsdf": 1, "emitter": 1}

#: the parameters of Mitsuba's perspective camera (the thin lens adds its aperture); the
#: focus distance (default: far_clip) matters to the thin lens only
PERSPECTIVE = {
    "fov": P("float", None, in_range(0, 180, lo_open=True, hi_open=True)),
    "fov_axis": P("string", None, None, ("x", "y", "diagonal", "smaller", "larger")),
    "focal_length": P("string"),
    "near_clip": P("float", 0.01, POSITIVE),
    "far_clip": P("float", 10000.0, POSITIVE),
    "focus_distance": P("float", None, POSITIVE),
    "to_world": P("transform", np.eye(4)),
}
SENSOR_NESTED = {"film": 1, "sampler": 1}
SAMPLER = {"sample_count": P("integer", 4, in_range(1, 2**31 - 1)),
           "seed": P("integer", 0, in_range(0, 2**63 - 1))}

#: every supported plugin but the BSDFs (each BSDF class holds its own Spec, in bsdfs/)
PLUGINS: dict[str, dict[str, Spec]] = {
    "integrator": {
        "path": Spec({"max_depth": P("integer", -1, max_depth_check),
                      "rr_depth": P("integer", 5, in_range(1, 2**31 - 1)),
                      "hide_emitters": P("boolean", False)}),
        "direct": Spec({"shading_samples": P("integer", None, in_range(0, 2**20)),
                        "emitter_samples": P("integer", None, in_range(0, 2**20)),
                        "bsdf_samples": P("integer", None, in_range(0, 2**20)),
                        "hide_emitters": P("boolean", False)}),
    },
    "sensor": {
        "perspective": Spec(PERSPECTIVE, SENSOR_NESTED),
        "thinlens": Spec({**PERSPECTIVE, "aperture_radius": P("float", REQUIRED, NONNEG)},
                         SENSOR_NESTED),
        "orthographic": Spec({key: PERSPECTIVE[key] for key in
                              ("near_clip", "far_clip", "focus_distance", "to_world")},
                             SENSOR_NESTED),
    },
    "film": {
        "hdrfilm": Spec({
            "width": P("integer", 768, in_range(1, 16384)),
            "height": P("integer", 576, in_range(1, 16384)),
            # accepted for compatibility; PathLab always produces linear RGB float images
            "file_format": P("string", "openexr", None, ("openexr", "exr", "rgbe", "pfm")),
            "pixel_format": P("string", "rgb", None, ("luminance", "luminance_alpha", "rgb",
                                                      "rgba", "xyz", "xyza")),
            "component_format": P("string", "float16", None, ("float16", "float32",
                                                              "uint32")),
            "sample_border": P("boolean", False),
        }, nested={"rfilter": 1}),
    },
    "rfilter": {"box": Spec({}),
                # (0, 100]: a wider filter (radius 4·stddev) would blur the whole image
                "gaussian": Spec({"stddev": P("float", 0.5, in_range(0, 100, lo_open=True))}),
                "tent": Spec({"radius": P("float", 1.0, in_range(0, 100, lo_open=True))}),
                "mitchell": Spec({"B": P("float", 1 / 3), "C": P("float", 1 / 3)}),
                "catmullrom": Spec({}),
                "lanczos": Spec({"lobes": P("integer", 3, in_range(1, 32))})},
    "sampler": {
        "independent": Spec(SAMPLER),
        "stratified": Spec({**SAMPLER, "jitter": P("boolean", True)}),
        "multijitter": Spec({**SAMPLER, "jitter": P("boolean", True)}),
        "orthogonal": Spec({**SAMPLER, "jitter": P("boolean", True),
                            "strength": P("integer", 2, in_range(2, 2))}),
        "ldsampler": Spec(SAMPLER),
    },
    "shape": {
        "rectangle": Spec(SHAPE_COMMON, SHAPE_NESTED),
        "disk": Spec(SHAPE_COMMON, SHAPE_NESTED),
        "cube": Spec(SHAPE_COMMON, SHAPE_NESTED),
        "sphere": Spec({**SHAPE_COMMON, "center": P("point", np.zeros(3)),
                        "radius": P("float", 1.0, POSITIVE)}, SHAPE_NESTED),
        "obj": Spec({**SHAPE_COMMON, "filename": P("string", REQUIRED),
                     "face_normals": P("boolean", False),
                     "flip_tex_coords": P("boolean", True)}, SHAPE_NESTED),
        "ply": Spec({**SHAPE_COMMON, "filename": P("string", REQUIRED),
                     "face_normals": P("boolean", False)}, SHAPE_NESTED),
        "serialized": Spec({**SHAPE_COMMON, "filename": P("string", REQUIRED),
                            "shape_index": P("integer", 0, in_range(0, 2**31 - 1)),
                            "face_normals": P("boolean", False)}, SHAPE_NESTED),
        "cylinder": Spec({**SHAPE_COMMON, "radius": P("float", 1.0, POSITIVE),
                          "p0": P("point", np.zeros(3)), "p1": P("point", np.array([0, 0, 1.0]))},
                         SHAPE_NESTED),
    },
    # a texture gives a colour or a number of a BSDF (renderer/textures.py)
    "texture": {
        "bitmap": Spec({"filename": P("string", REQUIRED),
                        "filter_type": P("string", "bilinear", None, ("bilinear", "nearest")),
                        "wrap_mode": P("string", "repeat", None, ("repeat", "mirror", "clamp")),
                        "raw": P("boolean", False),
                        "to_uv": P("transform", np.eye(4))}),
        "checkerboard": Spec({"color0": P("color", gray(0.4)), "color1": P("color", gray(0.2)),
                              "to_uv": P("transform", np.eye(4))}),
        "mesh_attribute": Spec({"name": P("string", REQUIRED), "scale": P("float", 1.0)}),
    },
    "emitter": {
        "area": Spec({"radiance": P("color", gray(1), NONNEG)}),
        "point": Spec({"position": P("point"), "to_world": P("transform"),
                       "intensity": P("color", gray(1), NONNEG)}),
        "constant": Spec({"radiance": P("color", gray(1), NONNEG)}),
        "spot": Spec({"intensity": P("color", gray(1), NONNEG),
                      "cutoff_angle": P("float", 20.0, in_range(0, 180, lo_open=True)),
                      "beam_width": P("float", None, in_range(0, 180)),
                      "texture": P("color"),
                      "to_world": P("transform", np.eye(4))}, textured=("texture",)),
        "projector": Spec({"irradiance": P("color", REQUIRED, NONNEG),
                           "scale": P("float", 1.0, NONNEG),
                           **{k: PERSPECTIVE[k] for k in ("fov", "fov_axis", "focal_length",
                                                          "to_world")}},
                          textured=("irradiance",)),
        "directional": Spec({"irradiance": P("color", gray(1), NONNEG),
                             "direction": P("point"), "to_world": P("transform")}),
        "envmap": Spec({"filename": P("string", REQUIRED), "scale": P("float", 1.0, NONNEG),
                        "to_world": P("transform", np.eye(4))}),
    },
}

# ====================================================== outside the domain ==

_POLARIZED = ("polarized light (PathLab renders unpolarized RGB radiance)",
              "use an unpolarized BSDF (plastic, roughplastic, conductor, ...) and the path "
              "integrator")
_MEDIA = ("participating media (PathLab renders surface light transport only)",
          "remove the medium and its references (interior, exterior), or render this scene "
          "with Mitsuba 3's volpath integrator")
#: (category, type) -> (what it needs that PathLab does not model, what to do instead)
OUT_OF_DOMAIN: dict[tuple[str, str], tuple[str, str]] = {
    ("integrator", "stokes"): ("polarized light (PathLab renders unpolarized RGB radiance)",
                               "render with the integrator it wraps (e.g. <integrator "
                               "type=\"path\">) and unpolarized BSDFs"),
    ("bsdf", "polarizer"): _POLARIZED,
    ("bsdf", "pplastic"): _POLARIZED,
    ("bsdf", "measured_polarized"): _POLARIZED,
    ("bsdf", "hair"): ("hair fibres", "give the shape a surface BSDF instead"),
    ("shape", "bsplinecurve"): ("curves", "model the strands as meshes"),
    ("shape", "linearcurve"): ("curves", "model the strands as meshes"),
    ("shape", "sdfgrid"): ("signed distance fields",
                           "convert the grid to a mesh (e.g. by marching cubes)"),
    ("shape", "instance"): ("instancing", "put a copy of the shapes where each instance is"),
    ("shape", "shapegroup"): ("instancing", "put a copy of the shapes where each instance is"),
    ("integrator", "aov"): ("arbitrary output variables (PathLab renders radiance)",
                            "use <integrator type=\"path\"> (or direct)"),
    ("integrator", "volpath"): _MEDIA,
    ("integrator", "volpathmis"): _MEDIA,
    ("integrator", "prbvolpath"): _MEDIA,
    **{(tag, ""): _MEDIA for tag in MEDIA_TAGS},
}


def out_of_domain(node: Node, category: str, kind: str = ""):
    """Refuse a plugin outside PathLab's domain, if it is one (nothing if it is not)."""
    reason = OUT_OF_DOMAIN.get((category, kind if category not in MEDIA_TAGS else ""))
    if reason is None:
        return
    what = f"<{category} type=\"{kind}\">" if kind else f"<{category}>"
    fail(node, f"{what} is outside PathLab's domain: it needs {reason[0]}; {reason[1]}")

