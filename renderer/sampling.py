"""Sampling warps: uniform points in [0,1)^2 mapped to directions and points, with their pdfs.

Every warp has a matching pdf function; tests/test_warps.py checks each pair with a χ²
goodness-of-fit test. Directions are local (z = the normal) SoA arrays of shape (3, N).
"""
from __future__ import annotations

import numpy as np

INV_PI = np.float32(1.0 / np.pi)
INV_2PI = np.float32(0.5 / np.pi)
INV_4PI = np.float32(0.25 / np.pi)
TWO_PI = np.float32(2.0 * np.pi)


def square_to_uniform_hemisphere(u1, u2):
    """z = u1 is uniform on [0,1): equal solid angle per dz (Archimedes); p(ω) = 1/(2π)."""
    z = u1
    r = np.sqrt(np.maximum(0, 1 - z * z))
    phi = TWO_PI * u2
    return np.stack((r * np.cos(phi), r * np.sin(phi), z))


def pdf_uniform_hemisphere(w):
    return np.where(w[2] > 0, INV_2PI, np.float32(0))


def square_to_concentric_disk(u1, u2):
    """Shirley-Chiu concentric map of the square onto the unit disk (area preserving)."""
    a = 2 * u1 - 1
    b = 2 * u2 - 1
    first = np.abs(a) > np.abs(b)
    r = np.where(first, a, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        phi = np.where(first, (np.pi / 4) * (b / a), (np.pi / 2) - (np.pi / 4) * (a / b))
    phi = np.where((a == 0) & (b == 0), 0, phi).astype(np.float32, copy=False)
    return r * np.cos(phi), r * np.sin(phi)


def square_to_cosine_hemisphere(u1, u2):
    """Malley's method: a uniform disk point lifted to the hemisphere; p(ω) = cosθ/π."""
    x, y = square_to_concentric_disk(u1, u2)
    z = np.sqrt(np.maximum(0, 1 - x * x - y * y))
    return np.stack((x, y, z))


def pdf_cosine_hemisphere(w):
    return np.maximum(w[2], 0) * INV_PI


def square_to_uniform_sphere(u1, u2):
    """z uniform on [-1, 1]; p(ω) = 1/(4π)."""
    z = 1 - 2 * u1
    r = np.sqrt(np.maximum(0, 1 - z * z))
    phi = TWO_PI * u2
    return np.stack((r * np.cos(phi), r * np.sin(phi), z))


def pdf_uniform_sphere(w):
    return np.full(w.shape[1:], INV_4PI, dtype=np.float32)


def square_to_uniform_cone(u1, u2, one_minus_cos_max):
    """Directions within angle θmax of +z, uniform in solid angle:
    1 − cosθ = u1·(1 − cosθmax); p(ω) = 1 / (2π (1 − cosθmax)).
    Takes 1 − cosθmax itself so that tiny cones keep their precision; the sin θ comes from
    (1 − cosθ)(1 + cosθ) for the same reason, so that a float32 array of 1 − cosθmax (one
    per direction) gives float32 directions as exact as float64 ones; anything else is
    computed in float64."""
    dtype = np.float32 if getattr(one_minus_cos_max, "dtype", None) == np.float32 else np.float64
    one_minus_z = np.asarray(u1, dtype) * one_minus_cos_max
    z = 1 - one_minus_z
    r = np.sqrt(np.maximum(0, one_minus_z * (1 + z)))
    phi = dtype(2 * np.pi) * np.asarray(u2, dtype)
    return np.stack((r * np.cos(phi), r * np.sin(phi), z))


def pdf_uniform_cone(one_minus_cos_max):
    """p(ω) = 1 / (2π (1 − cosθmax)) inside the cone."""
    return 1 / (2 * np.pi * one_minus_cos_max)


def square_to_uniform_triangle(u1, u2):
    """Barycentrics (b1, b2) uniform on the triangle: fold the square along its diagonal.
    p = 1 / area on the triangle."""
    fold = u1 + u2 > 1
    b1 = np.where(fold, 1 - u1, u1)
    b2 = np.where(fold, 1 - u2, u2)
    return b1, b2
