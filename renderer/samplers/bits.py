"""The 32-bit integer machinery of the stratified and Sobol samplers, vectorised over uint32
arrays: a handful of shifts, masks and multiplications each, no tables, no Python per sample.

  reverse            bit reversal
  owen_reversed      a nested uniform (Owen) scramble of a bit-reversed number: every bit
                     flipped by a hash of the bits below it and the seed
  owen               the same on a number as it is: bit b flipped by the bits above it
  superset_xor       y_a = XOR of x_c over the bit positions c ⊇ a (the Pascal matrix mod 2)
  even_bits          bits 0, 2, 4, … of x packed into bits 0 … 15
  hash32             a 32-bit integer hash (Wellons' lowbias32)
  to_unit            the top 24 bits as float32 in [0, 1)

Owen scrambling (Owen 1995) permutes [0, 1) by a random tree of swaps: the first digit is
flipped or not, each half's second digit by its own coin, and so on. It maps every dyadic
interval [a·2⁻ᵐ, (a+1)·2⁻ᵐ) onto another, so a point set with one point in each such interval
keeps that property, and each scrambled point is uniform in [0, 1). The coins come from the
hash of Laine and Karras (2011), with the constants of Vegdahl (2021) that Burley (2020) and
pbrt-v4 also use: written on the bit-reversed number, where "the bits above" are the low
bits, each step (x ^= x·even, x += seed, x *= odd) changes bit b by a function of the bits
below b only, which is exactly a nested permutation.
"""
from __future__ import annotations

import numpy as np

_U32 = np.uint32


def _u(*values):
    return tuple(_U32(v) for v in values)


_REVERSE = tuple(zip(_u(1, 2, 4, 8), _u(0x55555555, 0x33333333, 0x0F0F0F0F, 0x00FF00FF)))
_S16 = _U32(16)


def reverse(x: np.ndarray) -> np.ndarray:
    """Bits 0..31 of each uint32 in reverse order (swap neighbours, pairs, nibbles, ...)."""
    x = np.asarray(x, _U32)
    for s, m in _REVERSE:
        x = ((x >> s) & m) | ((x & m) << s)
    return (x >> _S16) | (x << _S16)


_K1, _K2, _K3 = _u(0x3D20ADEA, 0x05526C56, 0x53A22864)
_ONE = _U32(1)


def owen_reversed(r: np.ndarray, seed: np.ndarray) -> np.ndarray:
    """Owen-scramble the number whose bits, reversed, are r (uint32); the result reversed
    too. Bit b of r is flipped by a hash of bits 0..b−1 and the seed (per element)."""
    x = r * _K1
    x ^= r
    x += seed
    x *= (seed >> _S16) | _ONE
    x ^= x * _K2
    x ^= x * _K3
    return x


def owen(x: np.ndarray, seed: np.ndarray) -> np.ndarray:
    """Owen-scramble x read as the fraction x / 2³²: bit b flipped by the bits above it."""
    return reverse(owen_reversed(reverse(x), seed))


_SUPERSET = tuple(zip(_u(1, 2, 4, 8, 16), _u(0x55555555, 0x33333333, 0x0F0F0F0F, 0x00FF00FF, 0xFFFF)))


def superset_xor(x: np.ndarray) -> np.ndarray:
    """y_a = ⊕ x_c over the bit positions c whose 5-bit index contains a's bits (c ⊇ a),
    the transform over the subsets of {1, 2, 4, 8, 16}, one stage per bit: by Lucas'
    theorem C(c, a) is odd exactly then, so this is the Pascal matrix mod 2."""
    y = np.array(x, _U32)
    for s, m in _SUPERSET:
        y ^= (y >> s) & m
    return y


_EVEN = tuple(zip(_u(1, 2, 4, 8), _u(0x33333333, 0x0F0F0F0F, 0x00FF00FF, 0x0000FFFF)))


def even_bits(x: np.ndarray) -> np.ndarray:
    """Bits 0, 2, 4, …, 30 of x as bits 0 … 15."""
    x = x & _U32(0x55555555)
    for s, m in _EVEN:
        x = (x | (x >> s)) & m
    return x


_H1, _H2 = _u(0x7FEB352D, 0x846CA68B)
_S15 = _U32(15)


def hash32(x: np.ndarray) -> np.ndarray:
    """A bijective 32-bit hash with good avalanche (Wellons' lowbias32), on a fresh array."""
    x = x ^ (x >> _S16)
    x *= _H1
    x ^= x >> _S15
    x *= _H2
    x ^= x >> _S16
    return x


_2M24 = np.float32(2.0 ** -24)
_S8 = _U32(8)


def to_unit(x: np.ndarray) -> np.ndarray:
    """The top 24 bits of each uint32 as float32 in [0, 1): exact, like rng.uniform2."""
    u = (x >> _S8).view(np.int32).astype(np.float32)
    u *= _2M24
    return u
