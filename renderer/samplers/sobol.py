"""The low-discrepancy sampler: Owen-scrambled Sobol points, one 2-D (0, 2)-sequence per
dimension pair, shuffled and scrambled per pixel (digital.py).

The first two Sobol dimensions (van der Corput and the Pascal matrix mod 2; joe_kuo.py)
form a (0, 2)-sequence: every aligned block of 2^m points has exactly one point in each
elementary interval of area 2^−m — each of the 2^a × 2^(m−a) grids of boxes, for every a.
Every pair of rng's table (pixel jitter, light selection, light point, BSDF direction, lobe
and roulette) draws from its own such sequence ("padding", as pbrt-v4's ZSobolSampler and
Mitsuba's ldsampler do), rather than from higher Sobol dimensions, whose 2-D projections
are worse for small sample counts.

Where the integrand is smooth, the error falls faster than independent sampling's 1/√N
(relMSE slope steeper than −1, down to −2 and beyond for a smooth 2-D integrand); at an
edge or a discontinuity it tends to N^(−3/4). Every sample is uniform: unbiased.
"""
from __future__ import annotations

from .bits import superset_xor
from .digital import DigitalSampler


class SobolSampler(DigitalSampler):
    """Sobol dimension 0 is the van der Corput sequence, C = the identity read backwards
    (bit b of j is digit b + 1): its reversed coordinate is j itself. Dimension 1's matrix
    is the Pascal matrix mod 2 (joe_kuo.py's direction numbers for x + 1, m_1 = 1): digit a
    is the XOR of the index bits c with C(c, a) odd (superset_xor). The tests check both
    against the generator matrices built from Joe and Kuo's table."""
    name = "sobol"

    def coordinates_reversed(self, j, seed=None):
        return j, superset_xor(j)
