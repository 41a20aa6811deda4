"""The independent sampler: every number its own hash (rng.py's counter-based streams).

Sample k of pixel p owns the stream of index k·P + p (P pixels in the image): the same
numbers PathLab has always drawn, bit for bit. Its error falls as 1/√N, N the samples per
pixel, whatever the integrand: the relMSE-against-spp slope is −1.
"""
from __future__ import annotations

import numpy as np

from .. import rng


class IndependentSamples:
    """The random numbers of a wave of samples, sample i being pass passes[i] of pixel
    pixels[i]: one 64-bit key each."""

    def __init__(self, seed: int, passes, pixels, n_pixels: int):
        self.keys = rng.pixel_sample_keys(seed, passes, pixels, n_pixels)
        self.n = len(self.keys)

    def uniform2(self, sid, dim: int):
        """The pair of dimension `dim` (rng's table) of the samples sid (None: all)."""
        return rng.uniform2(self.keys if sid is None else self.keys[sid], dim)


class IndependentSampler:
    name = "independent"
    Samples = IndependentSamples

    def samples(self, seed: int, passes, pixels, n_pixels: int) -> IndependentSamples:
        return IndependentSamples(seed, passes, pixels, n_pixels)
