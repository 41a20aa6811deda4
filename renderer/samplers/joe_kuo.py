"""Sobol's generator matrices from the published primitive polynomials and initial direction
numbers of Joe and Kuo ("Constructing Sobol sequences with better two-dimensional
projections", SIAM J. Sci. Comput. 30, 2008; their table new-joe-kuo-6.21201).

Dimension j of the Sobol sequence has a primitive polynomial over GF(2) of degree s,
    x^s + a_1 x^(s−1) + … + a_(s−1) x + 1      (a = the bits a_1 … a_(s−1), a_1 the highest),
and odd initial numbers m_1 … m_s with m_k < 2^k. The rest follow from the recurrence
    m_k = 2 a_1 m_(k−1) ⊕ 2² a_2 m_(k−2) ⊕ … ⊕ 2^(s−1) a_(s−1) m_(k−s+1) ⊕ 2^s m_(k−s) ⊕ m_(k−s),
and the direction numbers are v_k = m_k / 2^k. Point i's coordinate is the XOR of the v_k of
the bits k of i that are set: column k − 1 of the generator matrix is v_k as a 32-bit
fraction. The first dimension (all m_k = 1) is the van der Corput sequence, not in the table.
"""
from __future__ import annotations

import numpy as np

BITS = 32

#: d, s, a, m_1 … m_s: the first lines of Joe and Kuo's table (dimension 1 is implicit)
TABLE = """\
2  1  0   1
3  2  1   1 3
4  3  1   1 3 1
5  3  2   1 1 1
6  4  1   1 1 3 3
7  4  4   1 3 5 13
8  5  2   1 1 5 5 17
9  5  4   1 1 5 5 5
10 5  7   1 1 7 11 19
11 5  11  1 1 5 1 1
12 5  13  1 1 1 3 11
13 5  14  1 3 5 5 31
14 6  1   1 3 3 9 7 49
15 6  13  1 1 1 15 21 21
16 6  16  1 3 1 13 27 49
"""


def _rows():
    for line in TABLE.splitlines():
        d, s, a, *m = (int(t) for t in line.split())
        if len(m) != s:
            raise ValueError(f"dimension {d}: {len(m)} initial numbers for degree {s}")
        yield d, s, a, m


#: how many Sobol dimensions the table gives
DIMENSIONS = 1 + len(TABLE.splitlines())


def direction_numbers(s: int, a: int, m_init) -> list[int]:
    """m_1 … m_32 of one dimension by the recurrence above."""
    m = [0] + list(m_init)                       # 1-based
    for k in range(s + 1, BITS + 1):
        mk = m[k - s] ^ (m[k - s] << s)
        for j in range(1, s):
            if (a >> (s - 1 - j)) & 1:
                mk ^= m[k - j] << j
        m.append(mk)
    return m[1:]


def generator_columns(dim: int) -> np.ndarray:
    """Column b (b = 0 … 31) of dimension dim's generator matrix: the image of bit b of the
    index, v_(b+1) scaled to a 32-bit fraction (uint32). dim 0 is van der Corput."""
    if not 0 <= dim < DIMENSIONS:
        raise ValueError(f"Sobol dimension {dim} is outside 0..{DIMENSIONS - 1}")
    if dim == 0:
        m = [1] * BITS
    else:
        _, s, a, m_init = list(_rows())[dim - 1]
        m = direction_numbers(s, a, m_init)
    return np.array([mk << (BITS - k) for k, mk in enumerate(m, start=1)], np.uint64).astype(np.uint32)


def sobol_points(n: int, dims) -> np.ndarray:
    """The first n points of the unscrambled Sobol sequence in the given dimensions,
    (n, len(dims)) float64 (for tests and the sampling lab; the samplers use bits.LinearMap)."""
    i = np.arange(n, dtype=np.uint64)
    out = np.zeros((n, len(dims)))
    for c, dim in enumerate(dims):
        cols = generator_columns(dim).astype(np.uint64)
        v = np.zeros(n, np.uint64)
        for b in range(BITS):
            v ^= np.where((i >> np.uint64(b)) & np.uint64(1), cols[b], np.uint64(0))
        out[:, c] = v / 2.0 ** BITS
    return out
