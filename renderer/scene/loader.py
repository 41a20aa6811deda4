"""Mitsuba 3 XML scene files -> SceneDescription (see description.py).

The supported subset, its defaults and its limits follow Mitsuba 3 (src/core/xml.cpp and the
plugins' constructors); where PathLab supports less, the error says so. Every problem with a
scene is a SceneError naming the file, the line and the element, never a traceback.

Structure:
  1. `_parse_xml`: the file is read (size-capped, UTF-8, no DOCTYPE / entities, which also
     rules out entity-expansion bombs) and turned by expat into a small tree of `Node`s
     that remember their line.
  2. `$name` substitution from `<default>` elements and the caller's overrides, in
     document order as Mitsuba does.
  3. `PLUGINS`, one table of every supported plugin with its parameters (tag kind, default,
     check) and the nested objects it may hold; `_Loader.read_plugin` checks an element
     against it, and one small builder per category turns the result into a record.
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from typing import Any, Callable, NoReturn
from xml.parsers import expat

import numpy as np

from . import transform as tf
from .description import (BSDFDesc, EmitterDesc, IntegratorDesc, SceneDescription,
                          SensorDesc, ShapeDesc, Source)
from ..errors import SceneError
from .obj import read_obj

MAX_FILE_BYTES = 64 * 1024 * 1024       # a scene file larger than this is not a scene
MAX_DEPTH = 32                          # element nesting; real scenes use < 8
MAX_INT = 2**63 - 1


# ============================================================================ XML tree ==

@dataclass
class Node:
    tag: str
    attrs: dict[str, str]
    line: int
    file: str
    children: list["Node"] = field(default_factory=list)


def fail(node: Node, message: str) -> NoReturn:
    raise SceneError(message, node.file, node.line, node.tag)


def _read_scene_bytes(path: str) -> bytes:
    if not os.path.exists(path):
        raise SceneError("scene file not found", path)
    if os.path.isdir(path):
        raise SceneError("is a directory, not a scene file", path)
    try:
        size = os.path.getsize(path)
        if size > MAX_FILE_BYTES:
            raise SceneError(f"file is {size / 2**20:.0f} MiB; scene files are limited to "
                             f"{MAX_FILE_BYTES // 2**20} MiB (put meshes in OBJ files)", path)
        with open(path, "rb") as fh:
            data = fh.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        raise SceneError(f"cannot read the file: {e.strerror or e}", path) from None
    if not data.strip():
        raise SceneError("file is empty; expected a Mitsuba 3 <scene version=\"3.0.0\">", path)
    if b"\0" in data:
        line = data.count(b"\n", 0, data.index(b"\0")) + 1
        raise SceneError("file is binary (it contains NUL bytes), not XML text "
                         "(UTF-16 files are not supported either)", path, line)
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise SceneError(f"file is not UTF-8 text (invalid byte 0x{data[e.start]:02x}); scene "
                         f"files must be UTF-8 encoded", path, line) from None
    return data


class _TreeBuilder:
    """expat callbacks -> Node tree. DOCTYPE and entity declarations are refused outright
    (Mitsuba scenes never need them, and entity expansion is a denial-of-service vector)."""

    def __init__(self, file: str):
        self.file = file
        self.stack: list[Node] = []
        self.root: Node | None = None
        # the bytes were checked to be UTF-8; this also overrides any encoding="..." declared
        p = self.parser = expat.ParserCreate(encoding="utf-8")
        p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
        p.StartElementHandler = self.start
        p.EndElementHandler = self.end
        p.CharacterDataHandler = self.text
        p.StartDoctypeDeclHandler = self.doctype
        p.EntityDeclHandler = self.entity

    def error(self, message: str):
        raise SceneError(message, self.file, self.parser.CurrentLineNumber)

    def start(self, tag: str, attrs: dict[str, str]):
        if len(self.stack) >= MAX_DEPTH:
            self.error(f"elements are nested more than {MAX_DEPTH} levels deep")
        node = Node(tag, dict(attrs), self.parser.CurrentLineNumber, self.file)
        if self.stack:
            self.stack[-1].children.append(node)
        elif tag != "scene":
            self.error(f"the root element is <{tag}>, expected <scene version=\"3.0.0\"> "
                       f"(is this a Mitsuba 3 scene file?)")
        else:
            self.root = node
        self.stack.append(node)

    def end(self, tag: str):
        self.stack.pop()

    def text(self, data: str):
        if data.strip():
            where = f"inside <{self.stack[-1].tag}>" if self.stack else "outside the elements"
            self.error(f"unexpected text '{data.strip()[:40]}' {where}; Mitsuba scenes put "
                       f"every value in an attribute")

    def doctype(self, name, *args):
        self.error(f"DOCTYPE declarations are not allowed in scene files (<!DOCTYPE {name}>): "
                   f"entity definitions are refused for safety")

    def entity(self, name, *args):
        self.error(f"entity declarations are not allowed in scene files (entity '{name}')")

    def parse(self, data: bytes) -> Node:
        try:
            self.parser.Parse(data, True)
        except expat.ExpatError as e:
            raise SceneError(f"malformed XML: {expat.ErrorString(e.code)} (column "
                             f"{e.offset + 1})", self.file, e.lineno) from None
        assert self.root is not None
        return self.root


def _parse_xml(path: str) -> Node:
    return _TreeBuilder(path).parse(_read_scene_bytes(path))


# ================================================================ values and checks ==

_FLOAT_RE = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_NONFINITE_RE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_INT_RE = re.compile(r"[+-]?\d+")
_SPLIT_RE = re.compile(r"[,\s]+")       # Mitsuba's tokenize(): commas and/or blanks


def parse_float(text: str, node: Node, what: str = "value") -> float:
    t = text.strip()
    if _FLOAT_RE.fullmatch(t):
        v = float(t)
        if math.isfinite(v):
            return v
        fail(node, f"{what} '{text}' is too large to be a finite number")
    if _NONFINITE_RE.fullmatch(t):
        fail(node, f"{what} '{text}' is not a finite number (NaN and infinity are not allowed)")
    fail(node, f"{what} '{text}' is not a number")


def parse_int(text: str, node: Node, what: str = "value") -> int:
    t = text.strip()
    if _INT_RE.fullmatch(t):
        v = int(t)
        if abs(v) <= MAX_INT:
            return v
        fail(node, f"{what} '{text}' is out of range")
    if _FLOAT_RE.fullmatch(t) or _NONFINITE_RE.fullmatch(t):
        fail(node, f"{what} '{text}' is not an integer")
    fail(node, f"{what} '{text}' is not a number")


def parse_bool(text: str, node: Node) -> bool:
    t = text.strip().lower()                # Mitsuba lower-cases boolean values
    if t in ("true", "false"):
        return t == "true"
    fail(node, f"boolean value '{text}' must be \"true\" or \"false\"")


def parse_floats(text: str, node: Node, counts: tuple[int, ...], what: str) -> list[float]:
    tokens = [t for t in _SPLIT_RE.split(text.strip()) if t]
    if len(tokens) not in counts:
        need = " or ".join(map(str, counts))
        fail(node, f"{what} needs {need} numbers, got {len(tokens)} ('{text}')")
    return [parse_float(t, node, what) for t in tokens]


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


def _max_depth_check(v: int) -> str | None:
    if v == -1 or 1 <= v <= 2**31 - 1:
        return None
    return "must be -1 (unlimited) or >= 1 (0 would render nothing but black)"


def _must_be_true(v: bool) -> str | None:
    return None if v else "only true (Mitsuba's default: sample visible normals) is supported"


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


# ====================================================================== plugin table ==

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
               "emitter")
# Mitsuba tags PathLab does not implement (a clearer message than "unknown tag").
UNSUPPORTED_TAGS = {"texture", "medium", "phase", "volume", "include", "alias", "path"}
TRANSFORM_OPS = ("translate", "scale", "rotate", "matrix", "lookat")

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


@dataclass(frozen=True)
class Spec:
    params: dict[str, P]
    nested: dict[str, int] = field(default_factory=dict)    # category -> how many at most


def _gray(v: float) -> np.ndarray:
    return np.full(3, v, dtype=np.float64)


SHAPE_COMMON = {"to_world": P("transform", np.eye(4)), "flip_normals": P("boolean", False)}
SHAPE_NESTED = {"bsdf": 1, "emitter": 1}
FRESNEL = {"material": P("string"), "eta": P("color", None, NONNEG),
           "k": P("color", None, NONNEG), "specular_reflectance": P("color", _gray(1), UNIT)}

PLUGINS: dict[str, dict[str, Spec]] = {
    "integrator": {
        "path": Spec({"max_depth": P("integer", -1, _max_depth_check),
                      "rr_depth": P("integer", 5, in_range(1, 2**31 - 1)),
                      "hide_emitters": P("boolean", False)}),
    },
    "sensor": {
        "perspective": Spec({
            "fov": P("float", None, in_range(0, 180, lo_open=True, hi_open=True)),
            "fov_axis": P("string", None, None, ("x", "y", "diagonal", "smaller", "larger")),
            "focal_length": P("string"),
            "near_clip": P("float", 0.01, POSITIVE),
            "far_clip": P("float", 10000.0, POSITIVE),
            "to_world": P("transform", np.eye(4)),
        }, nested={"film": 1, "sampler": 1}),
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
    "rfilter": {"box": Spec({})},
    "sampler": {
        "independent": Spec({"sample_count": P("integer", 4, in_range(1, 2**31 - 1)),
                             "seed": P("integer", 0)}),
    },
    "bsdf": {
        "diffuse": Spec({"reflectance": P("color", _gray(0.5), UNIT)}),
        "roughconductor": Spec({
            "distribution": P("string", None, None, ("ggx", "beckmann")),
            "alpha": P("float", None, in_range(0, 1, lo_open=True)),
            "alpha_u": P("float", None, in_range(0, 1, lo_open=True)),
            "alpha_v": P("float", None, in_range(0, 1, lo_open=True)),
            "sample_visible": P("boolean", True, _must_be_true),
            **FRESNEL}),
        "conductor": Spec(dict(FRESNEL)),
        "dielectric": Spec({
            "int_ior": P("ior", IOR_TABLE["bk7"], POSITIVE),
            "ext_ior": P("ior", IOR_TABLE["air"], POSITIVE),
            "specular_reflectance": P("color", _gray(1), UNIT),
            "specular_transmittance": P("color", _gray(1), UNIT)}),
        "twosided": Spec({}, nested={"bsdf": 2}),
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
    },
    "emitter": {
        "area": Spec({"radiance": P("color", _gray(1), NONNEG)}),
        "point": Spec({"position": P("point"), "to_world": P("transform"),
                       "intensity": P("color", _gray(1), NONNEG)}),
        "constant": Spec({"radiance": P("color", _gray(1), NONNEG)}),
    },
}

# Hints for plugin types Mitsuba has and PathLab lacks.
TYPE_HINTS = {
    ("shape", "ply"): "convert the mesh to OBJ",
    ("shape", "serialized"): "convert the mesh to OBJ",
    ("rfilter", "gaussian"): "gaussian is Mitsuba's default, use <rfilter type=\"box\"/>",
}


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


@dataclass
class _Film:
    width: int
    height: int
    source: Source


# ============================================================================ loader ==

class _Loader:
    def __init__(self, path: str):
        self.file = path
        self.base_dir = os.path.dirname(os.path.abspath(path))
        self.objects: dict[str, tuple[str, Node, Any]] = {}   # id -> (category, node, obj)
        self.declared: dict[str, Node] = {}                   # every id in the file
        self.warnings: list[str] = []

    def source(self, node: Node) -> Source:
        return Source(self.file, node.line, node.tag)

    def warn(self, node: Node, message: str):
        self.warnings.append(f"{self.source(node)}: {message}")

    # -- attributes ---------------------------------------------------------------------
    @staticmethod
    def check_attrs(node: Node, allowed: set[str], required: set[str] = frozenset()):
        for name in node.attrs:
            if name not in allowed:
                fail(node, f"unexpected attribute '{name}' (<{node.tag}> accepts: "
                           f"{', '.join(sorted(allowed))})")
        for name in sorted(required):
            if name not in node.attrs:
                fail(node, f"missing attribute '{name}'")

    @staticmethod
    def no_children(node: Node):
        if node.children:
            fail(node.children[0], f"<{node.tag}> cannot contain other elements")

    # -- scene --------------------------------------------------------------------------
    def load(self, root: Node, overrides: dict[str, str]) -> SceneDescription:
        self.check_attrs(root, {"version"}, {"version"})
        self.check_version(root)
        self.collect_ids(root)
        params = dict(overrides)
        integrator: tuple[Node, IntegratorDesc] | None = None
        sensor: tuple[Node, SensorDesc] | None = None
        shapes: list[ShapeDesc] = []
        emitters: list[EmitterDesc] = []
        for child in root.children:
            _substitute(child, params)
            tag = child.tag
            if tag == "default":
                self.read_default(child, params, overrides)
            elif tag in ("integrator", "sensor"):
                previous = integrator if tag == "integrator" else sensor
                if previous is not None:
                    fail(child, f"a scene may have only one <{tag}> (the first is at line "
                                f"{previous[0].line})")
                built = (child, self.build(child, "scene"))
                if tag == "integrator":
                    integrator = built
                else:
                    sensor = built
            elif tag == "bsdf":
                if "id" not in child.attrs:
                    self.warn(child, "a top-level <bsdf> without an id can never be used")
                self.build(child, "scene")
            elif tag == "shape":
                shapes.append(self.build(child, "scene"))
            elif tag == "emitter":
                emitters.append(self.build(child, "scene"))
                self.check_single_constant(child, emitters)
            else:
                self.reject_tag(child, "scene", ("default", "integrator", "sensor", "bsdf",
                                                 "shape", "emitter"))
        if sensor is None:
            fail(root, "the scene has no <sensor>; add <sensor type=\"perspective\"> with a "
                       "<film> to say what to render")
        return SceneDescription(
            path=self.file, sensor=sensor[1],
            integrator=integrator[1] if integrator else IntegratorDesc(),
            shapes=shapes, emitters=emitters, warnings=self.warnings)

    @staticmethod
    def check_version(root: Node):
        text = root.attrs["version"]
        parts = [p for p in re.split(r"[ .]", text) if p]     # Mitsuba: "major.minor.patch"
        if len(parts) != 3 or not all(p.isdigit() for p in parts):
            fail(root, f"version '{text}' must be three period-separated numbers, e.g. "
                       f"\"3.0.0\"")
        if int(parts[0]) not in (2, 3):
            fail(root, f"scene version {text} is not supported: PathLab reads Mitsuba 3 "
                       f"(and 2) scenes; older files use camelCase parameter names")

    def collect_ids(self, root: Node):
        """Remember where every id is defined, to explain references made too early."""
        stack = list(root.children)
        while stack:
            node = stack.pop()
            ident = node.attrs.get("id")
            if ident and node.tag != "ref" and "$" not in ident:
                self.declared.setdefault(ident, node)
            stack.extend(node.children)

    def read_default(self, node: Node, params: dict[str, str], overrides: dict[str, str]):
        self.check_attrs(node, {"name", "value"}, {"name", "value"})
        self.no_children(node)
        name = node.attrs["name"]
        if not name:
            fail(node, "<default> needs a non-empty name")
        if name in params and name not in overrides:
            fail(node, f"<default name=\"{name}\"> is given twice")
        if name not in overrides:            # the caller's values win, like mitsuba -D
            params[name] = node.attrs["value"]

    @staticmethod
    def check_single_constant(node: Node, emitters: list[EmitterDesc]):
        if emitters[-1].type == "constant":
            first = [e for e in emitters if e.type == "constant"]
            if len(first) > 1:
                fail(node, f"only one constant emitter is allowed (the first is at line "
                           f"{first[0].source.line})")

    @staticmethod
    def reject_tag(node: Node, parent: str, allowed: tuple[str, ...]):
        tag = node.tag
        if tag in UNSUPPORTED_TAGS:
            fail(node, f"<{tag}> is not supported by PathLab")
        if tag in PROPERTY_TAGS:
            fail(node, f"<{parent}> takes no parameters here; a <{tag}> must be inside a "
                       f"plugin element")
        if tag in OBJECT_TAGS or tag == "ref":
            fail(node, f"<{tag}> cannot appear directly inside <{parent}> (allowed there: "
                       f"{', '.join(allowed)})")
        fail(node, f"unknown element <{tag}> (allowed inside <{parent}>: "
                   f"{', '.join(allowed)})")

    # -- generic plugin reading ---------------------------------------------------------
    def build(self, node: Node, parent: str):
        """Build an object element (bsdf, shape, ...) and register its id."""
        self.check_attrs(node, {"type", "id", "name"}, {"type"})
        ident = node.attrs.get("id")
        if ident is not None:
            if not ident or ident.startswith("_"):
                fail(node, f"invalid id '{ident}': ids must be non-empty and may not start "
                           f"with '_' (reserved by Mitsuba)")
            if ident in self.objects:
                fail(node, f"duplicate id '{ident}' (first defined at line "
                           f"{self.objects[ident][1].line})")
        obj = BUILDERS[node.tag](self, node, parent)
        if ident is not None:
            if ident in self.objects:        # taken by an object nested inside this one
                fail(node, f"duplicate id '{ident}' (also used at line "
                           f"{self.objects[ident][1].line})")
            self.objects[ident] = (node.tag, node, obj)
        return obj

    def read_plugin(self, node: Node) -> Plugin:
        category, kind = node.tag, node.attrs["type"]
        specs = PLUGINS[category]
        if kind not in specs:
            hint = TYPE_HINTS.get((category, kind))
            fail(node, f"unsupported {category} type '{kind}' (supported: "
                       f"{', '.join(specs)})" + (f"; {hint}" if hint else ""))
        spec = specs[kind]
        plugin = Plugin(node, category, kind, {}, {}, {})
        for child in node.children:
            if child.tag in PROPERTY_TAGS:
                self.read_param(child, plugin, spec)
            elif child.tag in OBJECT_TAGS or child.tag == "ref":
                self.read_nested(child, plugin, spec)
            else:
                self.reject_tag(child, category, tuple(spec.params) + tuple(spec.nested))
        for name, p in spec.params.items():
            if name not in plugin.values:
                if p.default is REQUIRED:
                    fail(node, f"<{category} type=\"{kind}\"> needs a '{name}' parameter")
                plugin.values[name] = (p.default.copy() if isinstance(p.default, np.ndarray)
                                       else p.default)
        return plugin

    def read_param(self, node: Node, plugin: Plugin, spec: Spec):
        name = node.attrs.get("name")
        if not name:
            fail(node, "a parameter needs a 'name' attribute")
        what = f"{plugin.category} '{plugin.type}'"
        if name not in spec.params:
            accepted = ", ".join(spec.params) or "none"
            fail(node, f"unknown parameter '{name}' for {what} (accepted: {accepted})")
        if name in plugin.given:
            fail(node, f"parameter '{name}' is given twice (first at line "
                       f"{plugin.given[name].line})")
        p = spec.params[name]
        tags = KIND_TAGS[p.kind]
        if node.tag not in tags:
            fail(node, f"parameter '{name}' of {what} must be given as "
                       f"{' or '.join(f'<{t}>' for t in tags)}, not <{node.tag}>")
        value = self.convert(p, self.property_value(node), node)
        problem = p.check(value) if p.check else None
        if problem:
            fail(node, f"{name} = {_shown(node)} is invalid: {problem}")
        plugin.values[name] = value
        plugin.given[name] = node

    def convert(self, p: P, value: Any, node: Node):
        """A property tag's value -> the parameter kind's value."""
        if p.kind == "float":
            return float(value)
        if p.kind == "color" and node.tag == "float":
            return _gray(value)
        if p.kind == "ior":
            if node.tag != "string":
                return float(value)
            name = value.strip().lower()
            if name not in IOR_TABLE:
                fail(node, f"unknown index of refraction '{value}' (known: "
                           f"{', '.join(IOR_TABLE)}; or give a number)")
            return IOR_TABLE[name]
        if p.choices is not None:
            choice = value.strip().lower()
            if choice not in p.choices:
                fail(node, f"{node.attrs['name']} = '{value}' is invalid: must be one of "
                           f"{', '.join(p.choices)}")
            return choice
        return value

    def read_nested(self, node: Node, plugin: Plugin, spec: Spec):
        if node.tag == "ref":
            category, obj = self.resolve_ref(node)
            if category != "bsdf":           # an emitter belongs to exactly one shape
                fail(node, f"'{node.attrs['id']}' is a <{category}>; only BSDFs can be "
                           f"referenced")
        else:
            category, obj = node.tag, None
        holder = f"<{plugin.category} type=\"{plugin.type}\">"
        if category not in spec.nested:
            allowed = ", ".join(f"<{c}>" for c in spec.nested)
            fail(node, f"{holder} cannot contain a <{category}>" +
                 (f" (it may contain {allowed})" if allowed else " (it takes no nested objects)"))
        items = plugin.nested.setdefault(category, [])
        if len(items) >= spec.nested[category]:
            most = spec.nested[category]
            fail(node, f"{holder} holds at most {'one' if most == 1 else most} <{category}> "
                       f"(the first is at line {items[0][0].line})")
        if obj is None:
            obj = self.build(node, plugin.category)
        items.append((node, obj))

    def resolve_ref(self, node: Node) -> tuple[str, Any]:
        self.check_attrs(node, {"id", "name"}, {"id"})
        self.no_children(node)
        ident = node.attrs["id"]
        if ident in self.objects:
            category, _, obj = self.objects[ident]
            return category, obj
        if ident in self.declared:
            fail(node, f"reference to '{ident}' before its definition at line "
                       f"{self.declared[ident].line}; Mitsuba requires objects to be defined "
                       f"before they are referenced")
        known = ", ".join(sorted(self.objects)) or "none"
        fail(node, f"reference to unknown id '{ident}' (defined ids: {known})")

    # -- property values ----------------------------------------------------------------
    def property_value(self, node: Node):
        tag, attrs = node.tag, node.attrs
        if tag == "transform":
            self.check_attrs(node, {"name"}, {"name"})
            return self.read_transform(node)
        self.no_children(node)
        if tag in ("point", "vector"):
            return self.read_xyz(node, default=None, extra={"name"})
        if tag == "spectrum":
            self.check_attrs(node, {"name", "value", "filename"}, {"name"})
            return self.read_spectrum(node)
        self.check_attrs(node, {"name", "value"}, {"name", "value"})
        text = attrs["value"]
        if tag == "float":
            return parse_float(text, node)
        if tag == "integer":
            return parse_int(text, node)
        if tag == "boolean":
            return parse_bool(text, node)
        if tag == "rgb":                     # one value means gray, as in Mitsuba
            return _gray(0) + parse_floats(text, node, (1, 3), "rgb value")
        return text                          # string

    @staticmethod
    def read_spectrum(node: Node) -> np.ndarray:
        if "filename" in node.attrs:
            fail(node, "spectrum files are not supported (RGB mode); use <rgb>")
        if "value" not in node.attrs:
            fail(node, "missing attribute 'value'")
        text = node.attrs["value"]
        tokens = [t for t in _SPLIT_RE.split(text.strip()) if t]
        if len(tokens) != 1 or ":" in text:
            fail(node, f"only a constant <spectrum> (a single number) is supported, not "
                       f"'{text[:60]}'; use <rgb> for colours")
        return _gray(parse_float(tokens[0], node, "spectrum value"))

    @classmethod
    def read_xyz(cls, node: Node, default: float | None, extra: set[str] = frozenset(),
                 required=None) -> np.ndarray:
        """`value="x, y, z"` (one number means all three, as Mitsuba's expand_value_to_xyz)
        or x/y/z attributes (each defaulting to `default`; None: all three required).
        `extra` are further allowed attributes, required unless `required` says otherwise."""
        attrs = node.attrs
        cls.check_attrs(node, {"value", "x", "y", "z"} | extra,
                        extra if required is None else set(required))
        if "value" in attrs:
            if any(k in attrs for k in "xyz"):
                fail(node, "use either value=\"...\" or x/y/z attributes, not both")
            vals = parse_floats(attrs["value"], node, (1, 3), f"<{node.tag}> value")
            return _gray(0) + vals
        if default is None:
            missing = [k for k in "xyz" if k not in attrs]
            if missing:
                fail(node, f"missing attribute '{missing[0]}' (give value=\"x, y, z\" or all "
                           f"of x, y, z)")
        return np.array([parse_float(attrs[k], node, k) if k in attrs else default
                         for k in "xyz"], dtype=np.float64)

    # -- transforms ---------------------------------------------------------------------
    def read_transform(self, node: Node) -> np.ndarray:
        m = np.eye(4)
        for op in node.children:
            if op.tag not in TRANSFORM_OPS:
                fail(op, f"<{op.tag}> cannot appear inside <transform> (allowed: "
                         f"{', '.join(TRANSFORM_OPS)})")
            self.no_children(op)
            m = self.transform_op(op) @ m    # later children act after earlier ones
        if not np.all(np.isfinite(m)):
            fail(node, "transform is not finite (overflow?)")
        if tf.is_singular(m):
            fail(node, "transform is singular (it flattens everything onto a plane, line or "
                       "point)")
        return m

    def transform_op(self, op: Node) -> np.ndarray:
        if op.tag == "translate":
            return tf.translate(self.read_xyz(op, default=0.0))
        if op.tag == "scale":
            s = self.read_xyz(op, default=1.0)
            if np.any(s == 0):
                fail(op, "a scale factor of 0 makes the transform singular")
            return tf.scale(s)
        if op.tag == "rotate":
            return self.rotate_op(op)
        if op.tag == "matrix":
            return self.matrix_op(op)
        return self.lookat_op(op)

    def rotate_op(self, op: Node) -> np.ndarray:
        """Mitsuba: the axis from x/y/z (default 0) or value="x, y, z"; we also accept
        axis="x, y, z". The angle is in degrees, right-handed."""
        attrs = op.attrs
        self.check_attrs(op, {"x", "y", "z", "value", "axis", "angle"}, {"angle"})
        if "axis" in attrs:
            if any(k in attrs for k in ("x", "y", "z", "value")):
                fail(op, "use either axis=\"...\" or x/y/z attributes, not both")
            axis = parse_floats(attrs["axis"], op, (3,), "rotation axis")
        else:
            axis = self.read_xyz(op, default=0.0, extra={"angle"}, required=())
        angle = parse_float(attrs["angle"], op, "angle")
        if not np.any(axis):
            fail(op, "rotation axis is zero; give x=\"1\", y=\"1\" or z=\"1\" (or axis=\"x, y, "
                     "z\")")
        try:
            return tf.rotate(axis, angle)
        except ValueError as e:
            fail(op, f"invalid rotation: {e}")

    def matrix_op(self, op: Node) -> np.ndarray:
        self.check_attrs(op, {"value"}, {"value"})
        m = tf.matrix(parse_floats(op.attrs["value"], op, (16, 9), "matrix"))
        if not tf.is_affine(m, 0.0):
            fail(op, "only affine matrices are supported: the last row must be 0 0 0 1")
        if tf.is_singular(m):
            fail(op, "matrix is singular (its 3x3 part has no inverse)")
        return m

    def lookat_op(self, op: Node) -> np.ndarray:
        self.check_attrs(op, {"origin", "target", "up"}, {"origin", "target"})
        origin = parse_floats(op.attrs["origin"], op, (3,), "origin")
        target = parse_floats(op.attrs["target"], op, (3,), "target")
        up = parse_floats(op.attrs.get("up", "0, 0, 0"), op, (3,), "up")
        if not np.any(up) and np.any(np.subtract(target, origin)):
            # Mitsuba: a missing or zero `up` is replaced by a vector orthogonal to the view
            d = np.subtract(target, origin)
            up = tf.coordinate_system(d / np.linalg.norm(d))[0]
        try:
            return tf.lookat(origin, target, up)
        except ValueError as e:
            fail(op, f"invalid lookat: {e}")

    # -- builders -----------------------------------------------------------------------
    def build_integrator(self, node: Node, parent: str) -> IntegratorDesc:
        v = self.read_plugin(node).values
        return IntegratorDesc(max_depth=v["max_depth"], rr_depth=v["rr_depth"],
                              hide_emitters=v["hide_emitters"])

    def build_sensor(self, node: Node, parent: str) -> SensorDesc:
        p = self.read_plugin(node)
        v = p.values
        film = p.one("film")
        if film is None:
            film = _Film(768, 576, self.source(node))
            self.warn(node, "no <film>: using hdrfilm 768x576 with a box filter (Mitsuba's "
                            "default filter is gaussian)")
        spp = p.one("sampler") or 4
        fov, axis = self.field_of_view(p, film.width / film.height)
        if v["far_clip"] <= v["near_clip"]:
            fail(p.where("far_clip"), f"far_clip ({v['far_clip']:g}) must be greater than "
                                      f"near_clip ({v['near_clip']:g})")
        to_world = v["to_world"]
        if not tf.is_rigid(to_world):
            fail(p.where("to_world"), "the camera's to_world may only rotate and translate: "
                                      "Mitsuba rejects scale factors (and shear) in a camera "
                                      "transform")
        return SensorDesc(fov=fov, fov_axis=axis, near_clip=v["near_clip"],
                          far_clip=v["far_clip"], to_world=to_world, width=film.width,
                          height=film.height, spp=spp, source=self.source(node))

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
        if p.one("rfilter") is None:
            self.warn(node, "no <rfilter>: PathLab uses the box filter, but Mitsuba's default "
                            "is gaussian, so a Mitsuba render would be slightly smoother")
        return _Film(p.values["width"], p.values["height"], self.source(node))

    def build_rfilter(self, node: Node, parent: str) -> str:
        self.read_plugin(node)
        return node.attrs["type"]

    def build_sampler(self, node: Node, parent: str) -> int:
        return self.read_plugin(node).values["sample_count"]

    def build_bsdf(self, node: Node, parent: str) -> BSDFDesc:
        p = self.read_plugin(node)
        v = p.values
        params: dict[str, Any]
        nested: list[BSDFDesc] = []
        if p.type == "diffuse":
            params = {"reflectance": v["reflectance"]}
        elif p.type == "roughconductor":
            params = {"alpha": self.roughness(p), **self.fresnel(p)}
        elif p.type == "conductor":
            params = self.fresnel(p)
        elif p.type == "dielectric":
            params = {k: v[k] for k in ("int_ior", "ext_ior", "specular_reflectance",
                                        "specular_transmittance")}
        else:
            params, nested = {}, self.twosided_children(p)
        return BSDFDesc(type=p.type, params=params, source=self.source(node),
                        id=node.attrs.get("id"), nested=nested)

    @staticmethod
    def roughness(p: Plugin) -> float:
        v, given = p.values, p.given
        dist = v["distribution"]
        if dist is None:
            fail(p.node, "roughconductor needs <string name=\"distribution\" value=\"ggx\"/>: "
                         "Mitsuba's default is beckmann, which PathLab does not implement")
        if dist != "ggx":
            fail(p.where("distribution"), f"distribution '{dist}' is not supported; PathLab "
                                          f"implements ggx only")
        if "alpha_u" in given or "alpha_v" in given:
            if "alpha" in given:
                fail(given["alpha"], "give either alpha or alpha_u/alpha_v, not both")
            if "alpha_u" not in given or "alpha_v" not in given:
                fail(p.node, "both alpha_u and alpha_v must be given (as in Mitsuba)")
            if v["alpha_u"] != v["alpha_v"]:
                fail(given["alpha_v"], f"anisotropic roughness (alpha_u {v['alpha_u']:g} != "
                                       f"alpha_v {v['alpha_v']:g}) is not supported")
            return v["alpha_u"]
        return 0.1 if v["alpha"] is None else v["alpha"]   # Mitsuba's default alpha

    @staticmethod
    def fresnel(p: Plugin) -> dict[str, Any]:
        """Mitsuba's conductor Fresnel parameters: with neither `eta`/`k` nor a material the
        material is "none" (eta 0, k 1: F = 1); given eta/k default to 0 / 1; a named
        material would be read from spectral data files, which PathLab does not have."""
        v, given = p.values, p.given
        material = v["material"]
        has_ior = "eta" in given or "k" in given
        if material is not None and material.strip().lower() != "none":
            if has_ior:
                fail(given["material"], "give either material or eta and k, not both (Mitsuba "
                                        "rejects this too)")
            fail(given["material"], f"named conductor material '{material}' is not supported: "
                                    f"give eta and k as <rgb> values, or material=\"none\" for "
                                    f"a perfect mirror (F = 1)")
        eta = v["eta"] if v["eta"] is not None else _gray(0)
        k = v["k"] if v["k"] is not None else _gray(1)
        return {"eta": eta, "k": k, "specular_reflectance": v["specular_reflectance"],
                "fresnel_none": not has_ior}

    @staticmethod
    def twosided_children(p: Plugin) -> list[BSDFDesc]:
        items = p.nested.get("bsdf", [])
        if not items:
            fail(p.node, "twosided needs a nested <bsdf> (or <ref>) for its front side "
                         "(and optionally a second one for the back)")
        for node, bsdf in items:
            if bsdf.type in ("dielectric", "twosided"):
                fail(node, f"a {bsdf.type} BSDF cannot be nested in twosided (Mitsuba allows "
                           f"only materials without transmission)")
        return [bsdf for _, bsdf in items]

    def build_shape(self, node: Node, parent: str) -> ShapeDesc:
        p = self.read_plugin(node)
        v = p.values
        shape = ShapeDesc(type=p.type, to_world=v["to_world"], source=self.source(node),
                          bsdf=p.one("bsdf"), emitter=p.one("emitter"),
                          id=node.attrs.get("id"), flip_normals=v["flip_normals"])
        if p.type == "sphere":
            self.fold_sphere(p, shape)
        elif p.type == "obj":
            self.attach_mesh(p, shape)
        return shape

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
        path = os.path.join(self.base_dir, name)      # absolute names stay absolute
        if not name.lower().endswith(".obj"):
            self.warn(p.where("filename"), f"'{name}' does not end in .obj; reading it as OBJ")
        mesh = read_obj(path, Source(self.file, p.where("filename").line, "shape"))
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
        if v["position"] is not None and v["to_world"] is not None:
            fail(p.given["to_world"], "give either position or to_world, not both (as in "
                                      "Mitsuba)")
        position = v["to_world"][:3, 3].copy() if v["to_world"] is not None else (
            v["position"] if v["position"] is not None else np.zeros(3))
        return EmitterDesc(type="point", source=source, intensity=v["intensity"],
                           position=position)


BUILDERS: dict[str, Callable[[_Loader, Node, str], Any]] = {
    "integrator": _Loader.build_integrator, "sensor": _Loader.build_sensor,
    "film": _Loader.build_film, "rfilter": _Loader.build_rfilter,
    "sampler": _Loader.build_sampler, "bsdf": _Loader.build_bsdf,
    "shape": _Loader.build_shape, "emitter": _Loader.build_emitter,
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


def _shown(node: Node) -> str:
    if "value" in node.attrs:
        return node.attrs["value"]
    return ", ".join(f"{k}={node.attrs[k]}" for k in "xyz" if k in node.attrs) or "?"


def _substitute(node: Node, params: dict[str, str]):
    """Replace `$name` in every attribute of the subtree, longest names first, then reject
    any `$` left over (Mitsuba: "undefined parameter(s) in string")."""
    names = sorted(params, key=len, reverse=True)
    stack = [node]
    while stack:
        n = stack.pop()
        for key, value in n.attrs.items():
            if "$" not in value:
                continue
            new = value
            for name in names:
                new = new.replace("$" + name, params[name])
            if "$" in new:
                m = re.search(r"\$(\w*)", new)
                defined = ", ".join(sorted(params)) or "none"
                fail(n, f"undefined parameter '${m.group(1)}' in {key}=\"{value}\" (defined: "
                        f"{defined}); declare it with <default name=\"{m.group(1)}\" "
                        f"value=\"...\"/> before its first use")
            n.attrs[key] = new
        stack.extend(n.children)


def load_description(path: str | os.PathLike,
                     defaults: dict[str, str] | None = None) -> SceneDescription:
    """Load a Mitsuba 3 XML scene. `defaults` override its <default name= value=> values
    (like mitsuba -D name=value). Raises SceneError for every problem with the scene."""
    path = os.fspath(path)
    overrides = {}
    for name, value in (defaults or {}).items():
        if not isinstance(name, str) or not name:
            raise SceneError(f"invalid default name {name!r}: must be a non-empty string", path)
        overrides[name] = value if isinstance(value, str) else str(value)
    root = _parse_xml(path)
    with np.errstate(all="ignore"):         # absurd values are caught as non-finite results
        return _Loader(path).load(root, overrides)
