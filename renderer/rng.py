"""Counter-based random numbers: every sample owns its stream.

The value of random dimension `dim` of sample `index` under `seed` is a hash of the three
(a SplitMix64-style finaliser), so a pixel's image is the same however the samples are
batched, chunked or spread over threads. uniform() returns float32 in [0, 1).

Which dimension serves what is one table: each entry is a uniform2 pair.

  dim                          pair used for
  LENS = -1                    the point on a thin lens (numbered before the pixel's so
                               that adding it left every other dimension as it was)
  PIXEL = 0                    the jitter inside the pixel
  then per bounce d, dimension 1 + DIMS_PER_BOUNCE·d + offset:
    LIGHT_SELECT = 0           which light (alias table: column, alias)
    LIGHT_POINT = 1            the point on that light
    BSDF_DIR = 2               the BSDF sample's direction
    BSDF_LOBE_RR = 3           [0] the lobe (reflect or refract), [1] Russian roulette
  the j-th further sample of a strategy at a vertex (j ≥ 1: the light samples and the first
  vertex's BSDF samples beyond one, settings.light_samples / bsdf_samples) takes the same
  pairs SPLIT·j further on, so that a split of (1, 1) draws exactly what it always drew.
"""
from __future__ import annotations

import sys

import numpy as np

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_GOLD = np.uint64(0x9E3779B97F4A7C15)
_S30, _S27, _S31, _S40 = (np.uint64(k) for k in (30, 27, 31, 40))


def _mix(z):
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    return z ^ (z >> _S31)


def _mix_into(z, tmp):
    """_mix of the uint64 array z, in place (tmp: scratch of z's shape): no temporaries."""
    for shift, mul in ((_S30, _M1), (_S27, _M2), (_S31, None)):
        np.right_shift(z, shift, out=tmp)
        z ^= tmp
        if mul is not None:
            z *= mul
    return z


def seed_key(seed: int) -> np.uint64:
    return _mix(np.uint64((int(seed) * 0x632BE59BD9B4E019 + 0x1234567) % (1 << 64)))


def sample_keys(seed: int, index: np.ndarray) -> np.ndarray:
    """One 64-bit key per sample: the start of its private stream."""
    with np.errstate(over="ignore"):
        z = index.astype(np.uint64)
        z *= _GOLD
        z ^= seed_key(seed)
        return _mix_into(z, np.empty_like(z))


def pixel_sample_keys(seed: int, passes: np.ndarray, pixels: np.ndarray, n_pixels: int) -> np.ndarray:
    """The keys of the samples of pass k in pixel p (of n_pixels = P): sample index k·P + p,
    so every (pass, pixel) owns one stream however the passes are grouped."""
    return sample_keys(seed, np.asarray(passes, np.int64) * n_pixels + np.asarray(pixels, np.int64))


LENS = -1
PIXEL = 0
LIGHT_SELECT, LIGHT_POINT, BSDF_DIR, BSDF_LOBE_RR = range(4)
DIMS_PER_BOUNCE = 4


#: the distance between the pairs of the j-th and the (j+1)-th sample of a strategy at a
#: vertex: beyond the pairs of any path's bounces
SPLIT = 1 << 20


def bounce_dim(depth: int, offset: int, j: int = 0) -> int:
    """The dimension of pair `offset` (LIGHT_SELECT, ...) at bounce `depth`, for the j-th
    sample of its strategy there."""
    return 1 + DIMS_PER_BOUNCE * depth + offset + SPLIT * j


_MASK24 = np.uint32((1 << 24) - 1)
_2M24 = np.float32(2.0 ** -24)
_S8 = np.uint32(8)
#: where the low and the high 32 bits of a uint64 lie in its view as two uint32
_LO, _HI = (0, 1) if sys.byteorder == "little" else (1, 0)


def uniform2(keys: np.ndarray, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """Two independent uniforms from one hash (bits 40..63 and 0..23): dimensions 2·dim
    and 2·dim+1 of the stream, for 2-D sample points. The 24-bit integers are cut from the
    hash's two 32-bit halves and converted as int32, which is exact and much faster than
    converting uint64."""
    with np.errstate(over="ignore"):
        z = np.add(keys, np.uint64(2 * dim + 2) * _GOLD)
        _mix_into(z, np.empty_like(z))
    half = z.reshape(-1).view(np.uint32)
    u1 = np.right_shift(half[_HI::2], _S8).view(np.int32).astype(np.float32)     # bits 40..63
    u1 *= _2M24
    u2 = np.bitwise_and(half[_LO::2], _MASK24).view(np.int32).astype(np.float32)  # bits 0..23
    u2 *= _2M24
    return u1.reshape(z.shape), u2.reshape(z.shape)
