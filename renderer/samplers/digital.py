"""What the stratified and the Sobol samplers share: a 2-D digital sequence per dimension
pair, its index shuffled and its coordinates Owen-scrambled, per pixel and per pair.

A digital sequence in base 2 is given by two 32×32 bit matrices Cx, Cy: point j is
(Cx·j, Cy·j), each read as a 32-bit binary fraction. Both samplers here have the property
that every aligned block of 2^m (Sobol) or 4^m (stratified) consecutive indices is a
stratified point set. Sample k (the pass) of pixel p, in dimension pair d, is

    j      = σ(k)                  the shuffled index: an Owen scramble of k's bits (bit b
                                   flipped by the bits above it), seeded by (seed, p, d)
    (x, y) = (Ox(Cx·j), Oy(Cy·j))  the point, each coordinate Owen-scrambled by its own seed

so it is a function of (seed, k, p, d) alone: the same whatever the batching, chunking or
threads. Why each step:

  Owen scrambling of the coordinates keeps every dyadic stratum of the point set and makes
  each point uniform in [0, 1)²: unbiased. Its seed depends on the pixel, so pixels are
  decorrelated (no structured pattern across the image).
  The shuffle σ maps the first 2^m indices onto an aligned block of 2^m (of the same
  sequence, so still stratified) whatever m is: the render need not know its spp in
  advance; every power-of-two prefix of the passes (powers of four for `stratified`) is
  stratified, and so is every aligned block of passes after it. σ depends on the pair d,
  so the pairs a bounce uses (light selection, light point, BSDF direction, lobe and
  roulette) are not correlated with each other: without it, every pair's first digit would
  be the same function of k's lowest bit in one pixel, and two pairs would fall into
  matching halves at every sample (Burley 2020, "Practical hash-based Owen scrambling";
  pbrt-v4's ZSobolSampler permutes the index digits to the same end, for a known spp).

The work is a few dozen uint32 steps per pair (bits.py): the shuffle and the scrambles are
hashes on bit-reversed numbers, the matrices shifts and masks.
"""
from __future__ import annotations

import numpy as np

from .. import rng
from .bits import hash32, owen_reversed, reverse, to_unit

MAX_PASSES = 1 << 32
_GOLD32 = 0x9E3779B9
_X_SEED, _Y_SEED = np.uint32(0x68E31DA4), np.uint32(0xB5297A4D)


class DigitalSamples:
    """The numbers of a wave of samples (sample i: pass passes[i] of pixel pixels[i])."""

    def __init__(self, sampler: "DigitalSampler", seed: int, passes, pixels):
        passes = np.asarray(passes, np.int64)
        if len(passes) and (passes.min() < 0 or passes.max() >= MAX_PASSES):
            raise ValueError(f"pass indices must lie in 0..{MAX_PASSES - 1}")
        self.sampler = sampler
        self.passes = passes.astype(np.uint32)
        # each pixel's key, 64 bits as two halves: the seeds of its pairs
        halves = rng.sample_keys(seed, np.asarray(pixels, np.int64)).reshape(-1).view(np.uint32)
        self.key_lo, self.key_hi = halves[rng._LO::2].copy(), halves[rng._HI::2].copy()
        self.n = len(self.passes)

    def uniform2(self, sid, dim: int):
        """The pair of dimension `dim` (rng's table) of the samples sid (None: all)."""
        k, lo, hi = ((self.passes, self.key_lo, self.key_hi) if sid is None else
                     (self.passes[sid], self.key_lo[sid], self.key_hi[sid]))
        s_shuffle = hash32(lo + np.uint32((dim + 1) * _GOLD32 % (1 << 32))) ^ hi
        s_x = hash32(s_shuffle ^ _X_SEED)
        s_y = hash32(s_shuffle ^ _Y_SEED)
        j = reverse(owen_reversed(reverse(k), s_shuffle))         # σ(k)
        x_rev, y_rev = self.sampler.coordinates_reversed(j, s_shuffle)
        return (to_unit(reverse(owen_reversed(x_rev, s_x))),
                to_unit(reverse(owen_reversed(y_rev, s_y))))


class DigitalSampler:
    """A sampler from a 2-D digital sequence: coordinates_reversed(j, seed) gives the
    bit-reversed coordinates (Cx·j, Cy·j) of point j (uint32 arrays), the form the scrambles
    work on."""
    name = ""

    def coordinates_reversed(self, j, seed):
        """seed: a 32-bit seed per point, for a sequence that randomises its digits."""
        raise NotImplementedError

    def unscrambled(self, j, seed=0):
        """Point j of the sequence itself, as two uint32 fractions (for tests and the lab)."""
        j = np.asarray(j, np.uint32)
        x_rev, y_rev = self.coordinates_reversed(j, np.full(j.shape, seed, np.uint32))
        return reverse(x_rev), reverse(y_rev)

    def samples(self, seed: int, passes, pixels, n_pixels: int | None = None) -> DigitalSamples:
        """n_pixels is not needed (each pixel has its own seeds); it is taken for the
        interface the independent sampler shares."""
        return DigitalSamples(self, seed, passes, pixels)
