"""Property elements -> values: <float>, <integer>, <boolean>, <string>, <rgb>,
<spectrum> (read_spectrum, which needs to know where it stands), <point>/<vector> and <transform> (its translate, scale, rotate, matrix and
lookat children, composed in document order as Mitsuba does)."""
from __future__ import annotations

import math
import os

import numpy as np

from . import spectra
from . import transform as tf
from .specs import gray
from .xml import (Node, check_attrs, fail, no_children, parse_bool, parse_float, parse_floats,
                  parse_int, tokenize)

TRANSFORM_OPS = ("translate", "scale", "rotate", "matrix", "lookat")
#: how far from 1 a rotation axis's length may be (rounded unit axes in exported scenes)
AXIS_TOLERANCE = 1e-3


def property_value(node: Node):
    """The value of a property element, by its tag (checked against its kind later)."""
    tag, attrs = node.tag, node.attrs
    if tag == "transform":
        check_attrs(node, {"name"}, {"name"})
        return read_transform(node)
    no_children(node)
    if tag in ("point", "vector"):
        return read_xyz(node, default=None, extra={"name"})
    check_attrs(node, {"name", "value"}, {"name", "value"})
    text = attrs["value"]
    if tag == "float":
        return parse_float(text, node)
    if tag == "integer":
        return parse_int(text, node)
    if tag == "boolean":
        return parse_bool(text, node)
    if tag == "rgb":                     # one value means gray, as in Mitsuba
        return gray(0) + parse_floats(text, node, (1, 3), "rgb value")
    return text                          # string


#: spectrum files (.spd: "wavelength value" lines) are read up to this size
MAX_SPECTRUM_FILE_BYTES = 1 << 20
#: the parameters of each <spectrum type=...> (Mitsuba's spectra plugins) and their defaults
SPECTRUM_TYPES = {"d65": {"scale": 1.0}, "uniform": {"value": 1.0},
                  "blackbody": {"temperature": None}}


def read_spectrum(node: Node, resolve, emitter: bool, bounded: bool) -> np.ndarray:
    """A <spectrum> as a linear-sRGB triple (spectra.py says how): `value="v"`,
    `value="λ:v, ..."`, `filename="x.spd"` (found by `resolve`), or `type="d65" | "uniform" |
    "blackbody"` with its parameters as children. `emitter`: inside an emitter (integrated
    without D65, unbounded); `bounded`: a reflectance clamped to [0, 1]."""
    if "type" in node.attrs:
        return _spectrum_plugin(node)
    no_children(node)
    check_attrs(node, {"name", "value", "filename"}, {"name"})
    if ("value" in node.attrs) == ("filename" in node.attrs):
        fail(node, "a <spectrum> needs either a value or a filename (not both)")
    if "filename" in node.attrs:
        wavelengths, values = _spectrum_file(node, resolve(node.attrs["filename"]))
    else:
        text = node.attrs["value"]
        tokens = tokenize(text)
        if len(tokens) == 1 and ":" not in text:
            v = parse_float(tokens[0], node, "spectrum value")
            return spectra.flat_emitter(v) if emitter else gray(v)
        pairs = []
        for token in tokens:
            parts = token.split(":")
            if len(parts) != 2:
                fail(node, f"spectrum entry '{token[:40]}' is not wavelength:value (e.g. "
                           f"\"400:0.5, 500:0.7\")")
            pairs.append((parse_float(parts[0], node, "wavelength"),
                          parse_float(parts[1], node, "spectrum value")))
        wavelengths, values = (np.array(c, np.float64) for c in zip(*pairs))
    _check_wavelengths(node, wavelengths)
    return spectra.list_to_srgb(wavelengths, values, reflectance=not emitter, bounded=bounded)


def _check_wavelengths(node: Node, wavelengths: np.ndarray):
    if len(wavelengths) < 2:
        fail(node, "a spectrum list needs at least two wavelength:value entries")
    if np.any(np.diff(wavelengths) <= 0):
        k = int(np.flatnonzero(np.diff(wavelengths) <= 0)[0])
        fail(node, f"the wavelengths of a spectrum must increase ({wavelengths[k]:g} is "
                   f"followed by {wavelengths[k + 1]:g})")


def _spectrum_file(node: Node, path: str) -> tuple[np.ndarray, np.ndarray]:
    """The (wavelengths, values) of a spectrum file: lines of two numbers, '#' comments."""
    name = node.attrs["filename"]
    if not os.path.isfile(path):
        fail(node, f"spectrum file '{name}' not found" if not os.path.exists(path) else
             f"spectrum file '{name}' is a directory")
    size = os.path.getsize(path)
    if size > MAX_SPECTRUM_FILE_BYTES:
        fail(node, f"spectrum file '{name}' is {size} bytes; spectrum files are limited to "
                   f"{MAX_SPECTRUM_FILE_BYTES >> 20} MiB")
    with open(path, "rb") as fh:
        data = fh.read()
    rows = []
    for number, raw in enumerate(data.split(b"\n"), start=1):
        line = raw.split(b"#", 1)[0].strip()
        if not line:
            continue
        words = line.split()
        try:
            row = [float(w) for w in words]
        except ValueError:
            row = []
        if len(row) != 2 or not all(math.isfinite(x) for x in row):
            shown = line[:40].decode("utf-8", "replace")
            fail(node, f"spectrum file '{name}', line {number}: '{shown}' is not two numbers "
                       f"(a wavelength in nm and a value)")
        rows.append(row)
    if not rows:
        fail(node, f"spectrum file '{name}' holds no wavelength value lines")
    table = np.array(rows)
    return table[:, 0], table[:, 1]


def _spectrum_plugin(node: Node) -> np.ndarray:
    """<spectrum type="d65" | "uniform" | "blackbody"> and its <float> parameters."""
    check_attrs(node, {"name", "type"}, {"name", "type"})
    kind = node.attrs["type"]
    if kind not in SPECTRUM_TYPES:
        fail(node, f"unsupported spectrum type '{kind}' (supported: "
                   f"{', '.join(SPECTRUM_TYPES)}; or a value or filename)")
    values = dict(SPECTRUM_TYPES[kind])
    for child in node.children:
        check_attrs(child, {"name", "value"}, {"name", "value"})
        no_children(child)
        name = child.attrs["name"]
        if child.tag not in ("float", "integer") or name not in values:
            accepted = ", ".join(f'<float name="{n}">' for n in values)
            fail(child, f"<spectrum type=\"{kind}\"> takes only {accepted}")
        values[name] = parse_float(child.attrs["value"], child, name)
    if kind == "d65":
        return gray(values["scale"])
    if kind == "uniform":
        return gray(values["value"])
    t = values["temperature"]
    if t is None or t <= 0:
        fail(node, "a blackbody spectrum needs a positive <float name=\"temperature\"> (K)")
    return spectra.blackbody(t)


def read_xyz(node: Node, default: float | None, extra: set[str] = frozenset(),
             required=None) -> np.ndarray:
    """`value="x, y, z"` (one number means all three, as Mitsuba's expand_value_to_xyz)
    or x/y/z attributes (each defaulting to `default`; None: all three required).
    `extra` are further allowed attributes, required unless `required` says otherwise."""
    attrs = node.attrs
    check_attrs(node, {"value", "x", "y", "z"} | extra,
                extra if required is None else set(required))
    if "value" in attrs:
        if any(k in attrs for k in "xyz"):
            fail(node, "use either value=\"...\" or x/y/z attributes, not both")
        vals = parse_floats(attrs["value"], node, (1, 3), f"<{node.tag}> value")
        return gray(0) + vals
    if default is None:
        missing = [k for k in "xyz" if k not in attrs]
        if missing:
            fail(node, f"missing attribute '{missing[0]}' (give value=\"x, y, z\" or all "
                       f"of x, y, z)")
    return np.array([parse_float(attrs[k], node, k) if k in attrs else default
                     for k in "xyz"], dtype=np.float64)


# ============================================================= transforms ==

def read_transform(node: Node) -> np.ndarray:
    m = np.eye(4)
    for op in node.children:
        if op.tag not in TRANSFORM_OPS:
            fail(op, f"<{op.tag}> cannot appear inside <transform> (allowed: "
                     f"{', '.join(TRANSFORM_OPS)})")
        no_children(op)
        m = transform_op(op) @ m    # later children act after earlier ones
    if not np.all(np.isfinite(m)):
        fail(node, "transform is not finite (overflow?)")
    if tf.is_singular(m):
        fail(node, "transform is singular (it flattens everything onto a plane, line or "
                   "point)")
    return m


def transform_op(op: Node) -> np.ndarray:
    if op.tag == "translate":
        return tf.translate(read_xyz(op, default=0.0))
    if op.tag == "scale":
        s = read_xyz(op, default=1.0)
        if np.any(s == 0):
            fail(op, "a scale factor of 0 makes the transform singular")
        return tf.scale(s)
    if op.tag == "rotate":
        return rotate_op(op)
    if op.tag == "matrix":
        return matrix_op(op)
    return lookat_op(op)


def rotate_op(op: Node) -> np.ndarray:
    """Mitsuba: the axis from x/y/z (default 0) or value="x, y, z"; we also accept
    axis="x, y, z". The angle is in degrees, right-handed."""
    attrs = op.attrs
    check_attrs(op, {"x", "y", "z", "value", "axis", "angle"}, {"angle"})
    if "axis" in attrs:
        if any(k in attrs for k in ("x", "y", "z", "value")):
            fail(op, "use either axis=\"...\" or x/y/z attributes, not both")
        axis = parse_floats(attrs["axis"], op, (3,), "rotation axis")
    else:
        axis = read_xyz(op, default=0.0, extra={"angle"}, required=())
    angle = parse_float(attrs["angle"], op, "angle")
    if not np.any(axis):
        fail(op, "rotation axis is zero; give x=\"1\", y=\"1\" or z=\"1\" (or axis=\"x, y, "
                 "z\")")
    norm = float(np.linalg.norm(axis)) if np.all(np.isfinite(axis)) else float("inf")
    if abs(norm - 1) > AXIS_TOLERANCE:
        # Mitsuba 3 builds t·aaᵀ + cos·I + sin·[a]× from the axis as given, which for
        # |a| ≠ 1 is no rotation: a scene that means a rotation renders otherwise there
        fail(op, f"rotation axis has length {norm:.6g}, not 1: Mitsuba 3 does not normalize "
                 f"it (the transform would also scale); give a unit axis")
    try:
        return tf.rotate(axis, angle)
    except ValueError as e:
        fail(op, f"invalid rotation: {e}")


def matrix_op(op: Node) -> np.ndarray:
    check_attrs(op, {"value"}, {"value"})
    m = tf.matrix(parse_floats(op.attrs["value"], op, (16, 9), "matrix"))
    if not tf.is_affine(m, 0.0):
        fail(op, "only affine matrices are supported: the last row must be 0 0 0 1")
    if tf.is_singular(m):
        fail(op, "matrix is singular (its 3x3 part has no inverse)")
    return m


def lookat_op(op: Node) -> np.ndarray:
    check_attrs(op, {"origin", "target", "up"}, {"origin", "target"})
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
