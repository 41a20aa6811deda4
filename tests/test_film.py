"""The splatting film's bands (renderer/film.py): Film.splat works on bands of rows that fit
in the processor's cache; every pixel sums the same products in the same order whatever the
bands, so the film is bit-identical to the whole-image splat; a pass's buffers are splatted
when read or when the next pass comes, to the same sums."""
from __future__ import annotations

import numpy as np
import pytest

from renderer import film as film_module
from renderer.film import Film
from renderer.filters import GaussianFilter


def whole_image_splat(rfilter, W, H, planes, jx, jy):
    """Every offset over the whole padded image at once, offsets in the film's order."""
    R = rfilter.reach
    v = np.concatenate([np.asarray(p, np.float64) for p in planes] + [np.ones((1, H * W))]).reshape(-1, H, W)
    wx = rfilter.splat_weights(jx).reshape(-1, H, W)
    wy = rfilter.splat_weights(jy).reshape(-1, H, W)
    acc = np.zeros((len(v), H + 2 * R, W + 2 * R))
    for oy in range(2 * R + 1):
        vy = v * wy[oy]
        for ox in range(2 * R + 1):
            acc[:, oy:oy + H, ox:ox + W] += vy * wx[ox]
    return acc[:, R:R + H, R:R + W].reshape(len(v), H * W)


@pytest.mark.parametrize("W, H, stddev", [(37, 23, 0.5), (16, 40, 1.3), (1, 6, 0.5), (7, 1, 0.8)])
@pytest.mark.parametrize("band_bytes", [1, 1 << 13, 1 << 30])
def test_the_splat_is_the_same_whatever_the_bands(monkeypatch, W, H, stddev, band_bytes):
    monkeypatch.setattr(film_module, "SPLAT_BAND_BYTES", band_bytes)
    rng = np.random.default_rng(W * H)
    f = GaussianFilter(stddev)
    film = Film(W, H, ("direct",), f)
    sums = np.zeros((7, W * H))
    for _ in range(3):
        L = (rng.random((3, W * H)) * 4).astype(np.float32)
        direct = rng.random((3, W * H))
        jx, jy = rng.random(W * H), rng.random(W * H)
        film.splat(L, jx, jy, {"direct": direct})
        acc = whole_image_splat(f, W, H, [L, direct], jx, jy)
        N, D = acc[:3], acc[-1]
        sums[:3] += N
        sums[3] += D
        sums[4:] += acc[3:6]
    assert np.array_equal(film.sum, sums[:3]) and np.array_equal(film.weight, sums[3])
    film.flush()                              # (the last pass's buffers wait until read)
    assert np.array_equal(film.buffers["direct"], sums[4:])
