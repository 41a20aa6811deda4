"""Reconstruction filters (Mitsuba's `rfilter` plugins).

A pixel with centre c is the filtered image  I(c) = ∫ w(x − c) L(x) dx / ∫ w(x − c) dx,
the integrals over the film (Mitsuba's hdrfilm samples only the image, [0, W) × [0, H),
unless sample_border is set). As Mitsuba does, PathLab places each camera sample uniformly
in its pixel and the film splats it into all the pixels its filter covers (film.py):
    I(c) ≈ Σ_i w(x_i − c) L_i / Σ_i w(x_i − c).
With sample_border, Mitsuba also traces a border of pixels around the image; PathLab
instead draws each sample's film position from the whole normalised filter,
p(x) = w(x − c) / ∫ w, so that I(c) = E[L(x)] (filter importance sampling; pbrt-v4's
FilterSampler): unbiased as well, but each sample then belongs to one pixel only.

The filters are separable, w(x, y) = w(x) w(y), so each axis is handled on its own:
`positions(index, u, size)` turns a pixel's column (or row) and a uniform u ∈ [0, 1) into a
film coordinate along that axis, `eval(t)` is the weight at offset t from a pixel centre.

  box:       w = 1 on the pixel: x = index + u (the uniform jitter), no splatting.
  gaussian:  w(t) = max(0, exp(−t²/(2σ²)) − exp(−r²/(2σ²))), r = 4σ, σ = stddev
             (Mitsuba's src/rfilters/gaussian.cpp). Mitsuba's scalar variants weight
             samples with a table of it, 31 values v_k = w(k·r/31) each held constant on
             |t| ∈ [k·r/31, (k+1)·r/31) (ReconstructionFilter::eval_discretized); that
             step function is the weight used here, and the density that sample_border
             samples, exactly, by inverting its piecewise-linear CDF.
"""
from __future__ import annotations

import numpy as np

#: the number of steps of Mitsuba's tabulated filter over [0, radius] (MI_FILTER_RESOLUTION)
RESOLUTION = 31


class BoxFilter:
    """The box filter: a sample lands uniformly inside its own pixel."""
    name = "box"
    radius = 0.5
    #: whether the film splats samples into the neighbouring pixels
    splats = False

    def positions(self, index, u, size: int, sample_border: bool = False):
        return np.asarray(index).astype(np.float64) + u

    def variance_inflation(self, sample_border: bool = False) -> float:
        """Pixels are independent estimates: their errors add as they are."""
        return 1.0


class GaussianFilter:
    """Mitsuba's windowed Gaussian of standard deviation `stddev` pixels, radius 4·stddev,
    as the step function of its scalar variants' table (see the module docstring)."""
    name = "gaussian"
    splats = True

    def __init__(self, stddev: float = 0.5):
        self.stddev = float(stddev)
        self.radius = 4 * self.stddev
        h = self.radius / RESOLUTION                       # the width of one step
        # v_k = w(k h): with r = 4σ, (k h)² / (2σ²) = (4k / 31)² / 2, whatever σ
        k = np.arange(RESOLUTION)
        v = np.maximum(0.0, np.exp(-0.5 * (4.0 * k / RESOLUTION) ** 2) - np.exp(-8.0))
        #: the 2·31 steps of the density over [−r, r], left to right, normalised
        self.steps = np.concatenate((v[::-1], v)) / (2 * v.sum() * h)
        self.edges = -self.radius + h * np.arange(2 * RESOLUTION + 1)
        # the CDF at the edges, computed without h so that any σ > 0 stays finite
        self.cdf = np.concatenate(([0.0], np.cumsum(np.concatenate((v[::-1], v)))))
        self.cdf /= self.cdf[-1]

    def eval(self, t):
        """The normalised step density at offsets t from the pixel centre (0 outside r)."""
        t = np.asarray(t, np.float64)
        h = self.radius / RESOLUTION
        k = np.minimum(np.floor(np.abs(t) / h), RESOLUTION).astype(np.int64)
        inside = k < RESOLUTION
        return np.where(inside, self.steps[RESOLUTION + np.minimum(k, RESOLUTION - 1)], 0.0)

    def cumulative(self, t):
        """P(T ≤ t) for the untruncated density (piecewise linear between the edges)."""
        return np.interp(t, self.edges, self.cdf)

    def sample(self, u):
        """Offsets T from the density on [−r, r]: T = F⁻¹(u), the inverse of the
        piecewise-linear CDF."""
        t = np.interp(np.asarray(u, np.float64), self.cdf, self.edges)
        return np.clip(t, -self.radius, self.radius)

    def positions(self, index, u, size: int, sample_border: bool = False):
        """Film coordinates along one axis for pixels `index` of an axis of `size` pixels:
        uniform in the pixel, index + u (the film splats them), or with sample_border the
        centre index + ½ plus an offset drawn from the whole filter."""
        if not sample_border:
            return np.asarray(index).astype(np.float64) + u
        return np.asarray(index).astype(np.float64) + 0.5 + self.sample(u)

    def splat_weights(self, u):
        """The weights w(x − c) of samples at x = index + u (u ∈ [0, 1), one per sample)
        for the pixels o = −R .. R to the right (below) of their own, along one axis:
        (2R + 1, n), row R + o for offset o, with R the reach of the filter in pixels."""
        offsets = np.arange(-self.reach, self.reach + 1, dtype=np.float64)
        return self.eval(np.asarray(u, np.float64)[None, :] - 0.5 - offsets[:, None])

    def variance_inflation(self, sample_border: bool = False) -> float:
        """Var(Σ_p I(p)) / Σ_p Var(I(p)) over a patch of pixels: a splatted sample i adds
        w_ip·L_i to every pixel p it reaches, so neighbours share its error and
            Cov(I(p), I(q)) ∝ Σ_i w_ip w_iq,   the factor = E[(Σ_p w_p)²] / E[Σ_p w_p²],
        with w_p the weights of one sample at a uniform position in its pixel: per axis,
        squared for the separable 2-D filter (the mean over a fine grid of positions). With
        sample_border each sample belongs to one pixel: 1."""
        if sample_border:
            return 1.0
        w = self.splat_weights((np.arange(4096) + 0.5) / 4096)
        axis = np.mean(w.sum(axis=0) ** 2) / np.mean((w * w).sum(axis=0))
        return float(axis * axis)

    @property
    def reach(self) -> int:
        """R: the farthest pixel a sample in [index, index + 1) can weight is R away
        (|x − c| < r for a centre c = index + o + ½ needs |o| < r + ½)."""
        return int(np.ceil(self.radius + 0.5)) - 1


def make_filter(name: str, stddev: float = 0.5):
    """The filter of a scene's <rfilter type=name>. Mitsuba treats any filter of radius
    exactly ½ pixel as the box (ReconstructionFilter::is_box_filter): a gaussian with
    stddev 0.125 (in single precision) is one."""
    if name == "box" or float(np.float32(stddev)) * 4 == 0.5:
        return BoxFilter()
    return GaussianFilter(stddev)
