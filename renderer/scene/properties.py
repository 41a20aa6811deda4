"""Property elements -> values: <float>, <integer>, <boolean>, <string>, <rgb>,
<spectrum>, <point>/<vector> and <transform> (its translate, scale, rotate, matrix and
lookat children, composed in document order as Mitsuba does)."""
from __future__ import annotations

import numpy as np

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
    if tag == "spectrum":
        check_attrs(node, {"name", "value", "filename"}, {"name"})
        return read_spectrum(node)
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


def read_spectrum(node: Node) -> np.ndarray:
    if "filename" in node.attrs:
        fail(node, "spectrum files are not supported (RGB mode); use <rgb>")
    if "value" not in node.attrs:
        fail(node, "missing attribute 'value'")
    text = node.attrs["value"]
    tokens = tokenize(text)
    if len(tokens) != 1 or ":" in text:
        fail(node, f"only a constant <spectrum> (a single number) is supported, not "
                   f"'{text[:60]}'; use <rgb> for colours")
    return gray(parse_float(tokens[0], node, "spectrum value"))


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
