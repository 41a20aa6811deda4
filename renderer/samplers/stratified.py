"""The stratified sampler: jittered strata per pixel that refine as the passes come,
progressive jittered sampling (Christensen, Kensler and Kilpatrick 2018), one sequence per
dimension pair (digital.py).

A progressive render does not know its spp, so there is no fixed n × n grid. Instead the
strata nest: the first sample falls anywhere in the square; the second in the quadrant
diagonally opposite; the third and fourth in the two others; then samples 4..15 fill the
sixteen cells of the 4 × 4 grid, each new one in an empty cell of its quadrant; and so on.

  passes 0 .. 4^m − 1       one sample in each cell of the 2^m × 2^m grid
  passes 0 .. 2·4^m − 1     two in each of those cells, in diagonally opposite sub-cells
                            (so each axis is stratified into 2^(m+1) intervals)

and the same for every aligned block of passes after them. Inside its finest cell (2^−16)
a sample is jittered uniformly. As a digital sequence: base-4 digit i of the index, bits
(b1, b0), chooses the sub-cell (x bit, y bit) = (b0 ⊕ b1, b0) at level i + 1, so digits 0
and 1 are diagonally opposite, 2 and 3 the other diagonal; the Owen scramble of x and y
permutes the sub-cells of every cell at random (StratifiedSampler) and jitters each sample
in its finest cell.

It is what Mitsuba's stratified (and, with this mapping, multijitter and orthogonal)
samplers do for a known sample count: jittered strata, without the Latin-hypercube
projections of the Sobol sampler (stratified's first 4^m samples stratify each axis into
2^m intervals, Sobol's into 4^m). Every sample is uniform: unbiased.
"""
from __future__ import annotations

import numpy as np

from .bits import even_bits, hash32, owen_reversed
from .digital import DigitalSampler

LEVELS = 16
_S1 = np.uint32(1)
_ODD, _EVEN = np.uint32(0xAAAAAAAA), np.uint32(0x55555555)
_CELL_SEED = np.uint32(0x2C1B3C6D)


class StratifiedSampler(DigitalSampler):
    """Digit i of j (bits b1 = 2i + 1, b0 = 2i) gives the sub-cell at level i + 1:
    x = b0 ⊕ b1, y = b0 (in bit-reversed form, bit i of each coordinate).

    The sub-cell a sample takes in its cell must depend on the cell, not only on its column
    or its row: the Owen scramble of each coordinate alone would put the samples of one
    column of cells at the same x inside their cells. So first the digits are scrambled
    nested in base 4: digit i is XORed with a mask that a hash of the digits below it (the
    coarser cells) chooses, its b1 by those alone and its b0 by those and b1, which keeps
    digits 0 and 1 (and 2 and 3) a diagonal pair. With the bits of each digit swapped
    (b1 below b0), that is one Laine-Karras hash: bit b flipped by the bits below b."""
    name = "stratified"

    def coordinates_reversed(self, j, seed):
        v = ((j >> _S1) & _EVEN) | ((j & _EVEN) << _S1)           # b1 at 2i, b0 at 2i + 1
        v = owen_reversed(v, hash32(seed ^ _CELL_SEED))
        b0 = v >> _S1
        return even_bits(b0 ^ v), even_bits(b0)
