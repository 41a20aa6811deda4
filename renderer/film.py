"""The progressive film: per-pixel running sums in float64.

Each pass adds one sample per pixel. From the sum S and the sum of squares Q of n samples:
    mean      = S / n
    variance  = (Q − S²/n) / (n − 1)          (the unbiased sample variance of one sample)
    std error = √(variance / n)                (of the mean: it falls as 1/√n)
Passes are accumulated in pass order, pixel by pixel, so the result is bit-identical however
the work was chunked. Optional named buffers (emitted / direct / indirect, per bounce, per MIS
strategy) keep sums only.
"""
from __future__ import annotations

import numpy as np


class Film:
    def __init__(self, width: int, height: int, buffers: tuple[str, ...] = ()):
        self.width, self.height = width, height
        n = width * height
        self.sum = np.zeros((3, n))
        self.sumsq = np.zeros((3, n))
        self.spp = 0
        self.buffers = {name: np.zeros((3, n)) for name in buffers}

    def add(self, pixels: slice, radiance, extra: dict | None = None):
        """Add one pass's samples (3, k) for a contiguous pixel range (one sample each)."""
        x = radiance.astype(np.float64, copy=False)
        self.sum[:, pixels] += x
        self.sumsq[:, pixels] += x * x
        if extra:
            for name, value in extra.items():
                self.buffers[name][:, pixels] += value

    def add_sums(self, total, total_sq, buffers: dict, spp: int):
        """Add the sums of `spp` passes rendered elsewhere (another film's sum, sumsq and
        buffers, e.g. a chunk of passes with a seed of its own): the mean and variance below
        then hold for all the passes together. Added in a fixed order, the result is
        bit-identical wherever the parts were rendered."""
        self.sum += total
        self.sumsq += total_sq
        for name, value in buffers.items():
            self.buffers[name] += value
        self.spp += spp

    def _image(self, flat):
        return flat.T.reshape(self.height, self.width, 3)

    def mean(self):
        """(H, W, 3) float32 linear RGB, row 0 at the top."""
        n = max(self.spp, 1)
        return self._image(self.sum / n).astype(np.float32, copy=False)

    def variance(self):
        """Per-pixel sample variance of one sample, (H, W, 3) float32 (zero below 2 spp)."""
        n = self.spp
        if n < 2:
            return np.zeros((self.height, self.width, 3), np.float32)
        var = np.maximum(self.sumsq - self.sum * self.sum / n, 0) / (n - 1)
        return self._image(var).astype(np.float32, copy=False)

    def stderr(self):
        """Standard error of the mean, √(variance / n)."""
        return np.sqrt(self.variance() / max(self.spp, 1)).astype(np.float32, copy=False)

    def buffer(self, name):
        """The mean of a named buffer, (H, W, 3) float32."""
        return self._image(self.buffers[name] / max(self.spp, 1)).astype(np.float32, copy=False)
