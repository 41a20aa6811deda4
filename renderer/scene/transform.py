"""4x4 homogeneous transforms (float64, acting on column vectors: p' = M @ [p, 1]).

These follow Mitsuba 3's Transform4f constructors. A `<transform>` element composes its
children in document order, each later one multiplying from the left: M = T_n ... T_2 T_1,
so the first child acts on the object first (see `compose`).
"""
from __future__ import annotations

from typing import Iterable, Sequence

import numpy as np


def _vec3(v, name: str = "vector") -> np.ndarray:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.shape != (3,):
        raise ValueError(f"{name} must have 3 components, got {a.size}")
    return a


def translate(v) -> np.ndarray:
    """Translation by the 3-vector v."""
    m = np.eye(4)
    m[:3, 3] = _vec3(v, "translation")
    return m


def scale(v) -> np.ndarray:
    """Scale by a scalar (uniform) or a 3-vector (per axis)."""
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size == 1:
        a = np.repeat(a, 3)
    return np.diag(np.append(_vec3(a, "scale"), 1.0))


def rotate(axis, angle_deg: float) -> np.ndarray:
    """Right-handed rotation by angle_deg degrees about `axis`, normalized here. (Mitsuba 3's
    rotate does not normalize: there a non-unit axis also scales, and the loader refuses
    one; see properties.rotate_op.) Raises ValueError for a zero or non-finite axis."""
    a = _vec3(axis, "rotation axis")
    if not np.all(np.isfinite(a)) or not np.any(a):
        raise ValueError("rotation axis must be a non-zero finite vector")
    a = a / np.max(np.abs(a))                      # avoids overflow in the norm
    x, y, z = a / np.linalg.norm(a)
    theta = np.deg2rad(float(angle_deg))
    c, s = np.cos(theta), np.sin(theta)
    t = 1.0 - c
    m = np.eye(4)
    m[:3, :3] = [[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
                 [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
                 [t * x * z - s * y, t * y * z + s * x, t * z * z + c]]
    return m


def lookat(origin, target, up) -> np.ndarray:
    """Mitsuba 3's Transform4f::look_at: local +z points from origin to target, local +y is
    `up` made orthogonal, local +x = cross(up, dir) ("left"). The columns of the result are
    [left, newup, dir, origin]. Raises ValueError when origin == target or up is parallel to
    the view direction (Mitsuba reports "invalid lookat transformation" for both)."""
    o, t, u = _vec3(origin, "origin"), _vec3(target, "target"), _vec3(up, "up")
    d = t - o
    if not (np.all(np.isfinite(d)) and np.all(np.isfinite(u))):
        raise ValueError("origin, target and up must be finite")
    if not np.any(d):
        raise ValueError("origin and target coincide, so there is no view direction")
    d = _unit(d)
    left = np.cross(_unit(u), d) if np.any(u) else np.zeros(3)
    ln = np.linalg.norm(left)
    if ln <= 1e-9:
        raise ValueError("'up' is zero or parallel to the view direction (target - origin)")
    left = left / ln
    newup = np.cross(d, left)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = left, newup, d, o
    return m


def _unit(v: np.ndarray) -> np.ndarray:
    v = v / np.max(np.abs(v))                      # avoids overflow in the norm
    return v / np.linalg.norm(v)


def coordinate_system(n) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing the unit vector n to an orthonormal basis, exactly as
    Mitsuba's coordinate_system() (Duff et al. 2017). Used for a lookat without `up`."""
    x, y, z = _vec3(n, "normal")
    sign = 1.0 if z >= 0.0 else -1.0            # drjit's sign(): +1 for +-0
    a = -1.0 / (sign + z)
    b = x * y * a
    s = np.array([x * x * a * sign + 1.0, b * sign, -x * sign])
    t = np.array([b, sign + y * y * a, -y])
    return s, t


def matrix(values: Sequence[float]) -> np.ndarray:
    """A matrix from 16 (4x4) or 9 (3x3, embedded in the identity) row-major values."""
    a = np.asarray(values, dtype=np.float64).reshape(-1)
    if a.size == 16:
        return a.reshape(4, 4).copy()
    if a.size == 9:
        m = np.eye(4)
        m[:3, :3] = a.reshape(3, 3)
        return m
    raise ValueError(f"a matrix needs 16 or 9 values, got {a.size}")


def compose(transforms: Iterable[np.ndarray]) -> np.ndarray:
    """Compose in document order: the first transform acts first (M = T_n ... T_1)."""
    m = np.eye(4)
    for t in transforms:
        m = np.asarray(t, dtype=np.float64) @ m
    return m


def is_affine(m: np.ndarray, tol: float = 1e-9) -> bool:
    """True if the last row is [0, 0, 0, 1] (no projective part)."""
    return bool(np.all(np.abs(np.asarray(m)[3] - [0.0, 0.0, 0.0, 1.0]) <= tol))


def is_singular(m: np.ndarray, rel_tol: float = 1e-9) -> bool:
    """True if the linear part is singular or non-finite. Scale-independent: the determinant
    is compared with the product of the column lengths, so a tiny but regular scale passes."""
    lin = np.asarray(m, dtype=np.float64)[:3, :3]
    if not np.all(np.isfinite(lin)):
        return True
    lin = lin / max(float(np.max(np.abs(lin))), 1e-300)      # overflow-safe norms
    norms = np.linalg.norm(lin, axis=0)
    if np.any(norms == 0.0):
        return True
    return bool(abs(np.linalg.det(lin / norms)) <= rel_tol)


def is_rigid(m: np.ndarray, tol: float = 1e-3) -> bool:
    """True if m is affine with an orthonormal linear part (rotation, possibly a mirror, plus
    translation). This is Mitsuba's Transform::has_scale() test negated: every entry of
    L @ L.T must be within tol of the identity (Mitsuba uses tol = 1e-3)."""
    m = np.asarray(m, dtype=np.float64)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)) or not is_affine(m):
        return False
    lin = m[:3, :3]
    return bool(np.all(np.abs(lin @ lin.T - np.eye(3)) <= tol))


def uniform_scale(m: np.ndarray, tol: float = 1e-6) -> float | None:
    """The factor s if the linear part of the affine m is s times an orthonormal matrix
    (a uniform scale with rotation/mirror), else None. tol is relative to s**2."""
    m = np.asarray(m, dtype=np.float64)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)) or not is_affine(m):
        return None
    lin = m[:3, :3]
    gram = lin @ lin.T
    s2 = float(np.trace(gram)) / 3.0
    if s2 <= 0.0:
        return None
    if np.any(np.abs(gram - s2 * np.eye(3)) > tol * s2):
        return None
    return float(np.sqrt(s2))


def transform_points(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Apply m to points p of shape (N, 3) (or (3,)); divides by w for projective m."""
    m = np.asarray(m, dtype=np.float64)
    p = np.asarray(p, dtype=np.float64)
    out = p @ m[:3, :3].T + m[:3, 3]
    if not is_affine(m, 0.0):
        w = p @ m[3, :3] + m[3, 3]
        out = out / w[..., None]
    return out


def transform_vectors(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Apply the linear part of m to directions v of shape (N, 3) (or (3,))."""
    m = np.asarray(m, dtype=np.float64)
    return np.asarray(v, dtype=np.float64) @ m[:3, :3].T


def transform_normals(m: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Transform normals n (N, 3) by the inverse transpose of m's linear part, normalized."""
    inv = np.linalg.inv(np.asarray(m, dtype=np.float64)[:3, :3])
    out = np.asarray(n, dtype=np.float64) @ inv      # == (inv.T @ n.T).T
    length = np.linalg.norm(out, axis=-1, keepdims=True)
    return out / np.where(length > 0.0, length, 1.0)
