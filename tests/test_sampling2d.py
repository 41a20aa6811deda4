"""The 2-D distribution's searches (renderer/sampling2d.py): the guide tables' search gives
np.searchsorted's index for every key, and the samples drawn are the inversion's."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.sampling2d import PiecewiseConstant2D, guide_table, last_at_most


def weights_of(kind, rng):
    """Grids of weights, smooth and skewed: a sun among dark cells, empty rows and columns."""
    if kind == "random":
        return rng.random((13, 21))
    if kind == "sun":
        w = rng.random((64, 128)) ** 40
        w[40, 100] = 1e6
        return w
    if kind == "holes":
        w = rng.random((30, 50))
        w[3:20] = 0
        w[:, 10:40] *= 1e-12
        return w
    if kind == "one cell":
        w = np.zeros((16, 16))
        w[5, 7] = 1
        return w
    return np.zeros((4, 6))                 # nothing to prefer: uniform


@pytest.mark.parametrize("kind", ["random", "sun", "holes", "one cell", "zeros"])
def test_guided_search_is_searchsorted(kind):
    """last_at_most against searchsorted(side='right') − 1 at random keys, at the cdf's own
    values and their neighbours (the ties), at 0 and 1, for the rows and the columns."""
    rng = np.random.default_rng(11)
    D = PiecewiseConstant2D(weights_of(kind, rng))
    ties = np.concatenate([D.cdf_v, np.nextafter(D.cdf_v, 2), np.nextafter(D.cdf_v, -1)])
    u1 = np.clip(np.concatenate([rng.random(20000), [0.0, np.nextafter(1, 0), 1.0], ties]), 0, 1)
    expected = np.searchsorted(D.cdf_v, u1, side="right") - 1
    assert np.array_equal(last_at_most(D.cdf_v, u1, D.guide_v, u1 * len(D.guide_v)), expected)
    j = np.clip(expected, 0, D.nv - 1)
    u2 = rng.random(len(j))
    u2[:D.nv * 3] = D.cdf_u[np.arange(D.nv * 3) % D.nv, rng.integers(0, D.nu + 1, D.nv * 3)]
    q = j + u2
    expected = np.searchsorted(D.flat_u, q, side="right") - 1
    assert np.array_equal(last_at_most(D.flat_u, q, D.guide_u, j * D.nu + u2 * D.nu), expected)


def test_a_wrong_guide_is_caught():
    """Starts past the answer (a guide of the wrong table) still give searchsorted's
    index: every key is checked, and those not settled are searched."""
    rng = np.random.default_rng(2)
    cdf = np.concatenate([[0.0], np.cumsum(rng.random(50))])
    cdf /= cdf[-1]
    keys = rng.random(5000)
    guide = guide_table(cdf, np.full(8, 0.9))          # every bucket starts near the end
    got = last_at_most(cdf, keys, guide, keys * 8)
    assert np.array_equal(got, np.searchsorted(cdf, keys, side="right") - 1)


def test_samples_are_the_inversions():
    """sample() against the inversion written with np.searchsorted: the same (u, v) and
    density for every pair."""
    rng = np.random.default_rng(5)
    D = PiecewiseConstant2D(weights_of("sun", rng))
    u1, u2 = rng.random(50000), rng.random(50000)
    j = np.clip(np.searchsorted(D.cdf_v, u1, side="right") - 1, 0, D.nv - 1)
    lo, hi = D.cdf_v[j], D.cdf_v[j + 1]
    dv = np.clip((u1 - lo) / np.where(hi > lo, hi - lo, 1.0), 0.0, 1.0)
    k = np.searchsorted(D.flat_u, j + u2, side="right") - 1
    i = np.clip(k - j * (D.nu + 1), 0, D.nu - 1)
    lo, hi = D.cdf_u[j, i], D.cdf_u[j, i + 1]
    du = np.clip((u2 - lo) / np.where(hi > lo, hi - lo, 1.0), 0.0, 1.0)
    one = np.nextafter(1.0, 0.0)
    u, v, p = D.sample(u1, u2)
    assert np.array_equal(u, np.minimum((i + du) / D.nu, one))
    assert np.array_equal(v, np.minimum((j + dv) / D.nv, one))
    assert np.array_equal(p, D.density[j, i])
