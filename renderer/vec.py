"""Structure-of-arrays vector helpers.

A batch of N vectors is an array of shape (3, N): row 0 holds every x, row 1 every y, row 2
every z, each contiguous, so that dot products and norms are three multiplies and two adds
on contiguous rows instead of axis-1 reductions. A single vector broadcasts as shape (3, 1).
"""
from __future__ import annotations

import numpy as np


def cols(a, idx):
    """a[..., idx]: a view for a slice, else np.take along the last axis, which is several
    times faster than the fancy index a[:, idx] of a (3, N) array."""
    return a[..., idx] if isinstance(idx, slice) else np.take(a, idx, axis=-1)


def put_cols(a, idx, value):
    """a[..., idx] = value; a (3, N) array row by row (several times faster than a[:, idx])."""
    if not isinstance(idx, slice):
        idx = np.asarray(idx, np.intp)
    if a.ndim == 1:
        a[idx] = value
        return
    for row, v in zip(a, value if np.ndim(value) == 2 else [value] * len(a)):
        row[idx] = v


def aos(a):
    """The (N, 3) float32 C-contiguous copy of a (3, N) array that Embree reads, filled column
    by column: several times faster than np.ascontiguousarray(a.T)."""
    out = np.empty((a.shape[1], 3), np.float32)
    for k in range(3):
        out[:, k] = a[k]
    return out


def dot(a, b):
    """a · b for every column."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return np.stack((a[1] * b[2] - a[2] * b[1],
                     a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]))


def length(a):
    return np.sqrt(dot(a, a))


def normalize(a):
    n = length(a)
    return a / np.where(n > 0, n, 1)


def max_component(a):
    m = np.maximum(a[0], a[1])
    return np.maximum(m, a[2], out=m)


def max_abs_component(a):
    return np.maximum(np.maximum(np.abs(a[0]), np.abs(a[1])), np.abs(a[2]))


def onb(n):
    """An orthonormal basis (s, t) around unit normals n (Duff et al. 2017, with copysign so
    that n.z = 0 gives no infinity):
        s = (1 + sign·x²·a, sign·b, −sign·x),  t = (b, sign + y²·a, −y),
        a = −1 / (sign + z),  b = x·y·a.
    Each row is computed in place in its output (the same roundings as the expressions)."""
    x, y, z = n
    sign = np.copysign(np.ones_like(z), z)
    a = -1.0 / (sign + z)
    b = x * y * a
    s = np.empty((3,) + z.shape, b.dtype)
    t = np.empty_like(s)
    np.multiply(sign, x, out=s[0])
    s[0] *= x
    s[0] *= a
    s[0] += 1.0
    np.multiply(sign, b, out=s[1])
    np.negative(sign, out=s[2])
    s[2] *= x
    t[0] = b
    np.multiply(y, y, out=t[1])
    t[1] *= a
    t[1] += sign
    np.negative(y, out=t[2])
    return s, t


def tangent_frame(n, dpdu):
    """Mitsuba's shading frame (s, t) around unit normals n: s = dp/du made orthogonal to
    n (Gram-Schmidt), t = n × s; where dp/du vanishes or is parallel to n, onb(n)'s."""
    s = dpdu - n * dot(n, dpdu)
    ln = length(s)
    ok = ln > 0
    s = np.where(ok, s / np.where(ok, ln, 1), onb(n)[0])
    return s, cross(n, s)


def to_local(v, s, t, n):
    """World vectors v expressed in the frame (s, t, n): (v·s, v·t, v·n), each row summed in
    place in the output when all four share one dtype (the same roundings as dot)."""
    if len({a.dtype for a in (v, s, t, n)}) > 1:
        return np.stack((dot(v, s), dot(v, t), dot(v, n)))
    out = np.empty(np.broadcast_shapes(v.shape, s.shape, t.shape, n.shape), v.dtype)
    for row, axis in zip(out, (s, t, n)):
        np.multiply(v[0], axis[0], out=row)
        row += v[1] * axis[1]
        row += v[2] * axis[2]
    return out


def to_world(v, s, t, n):
    """Local vectors v = (x, y, z) in the frame (s, t, n) back to world space:
    x·s + y·t + z·n, row by row in place in the output when all four share one dtype and
    shape (the same roundings as the expression)."""
    if (len({a.dtype for a in (v, s, t, n)}) > 1
            or not v.shape == s.shape == t.shape == n.shape):
        return v[0] * s + v[1] * t + v[2] * n
    out = np.empty(v.shape, v.dtype)
    tmp = np.empty(v.shape[1:], v.dtype)
    for row, k in zip(out, range(3)):
        np.multiply(v[0], s[k], out=row)
        row += np.multiply(v[1], t[k], out=tmp)
        row += np.multiply(v[2], n[k], out=tmp)
    return out


def luminance(rgb):
    """Rec. 709 luminance of linear-sRGB triples (shape (3, ...) or (3,))."""
    return 0.212671 * rgb[0] + 0.715160 * rgb[1] + 0.072169 * rgb[2]
