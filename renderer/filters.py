"""Reconstruction filters (Mitsuba's `rfilter` plugins) by filter importance sampling.

A pixel with centre c is the filtered image  I(c) = ∫ w(x − c) L(x) dx / ∫ w(x − c) dx,
the integrals over the film (Mitsuba's hdrfilm samples only the image, [0, W) × [0, H),
unless sample_border is set). Mitsuba estimates it by splatting every sample into all the
pixels its filter covers, weighted by w, and dividing by the summed weights. PathLab instead
draws each camera sample's film position x from the normalised filter itself,
p(x) = w(x − c) / ∫ w, so that I(c) = E[L(x)] (filter importance sampling; pbrt-v4's
FilterSampler). The two agree at convergence, and every sample still belongs to exactly
one pixel, so the film's per-pixel variance and standard error stay valid.

The filters are separable, w(x, y) = w(x) w(y), and the film is a rectangle, so each axis
is sampled on its own: `positions(index, u, size)` turns a pixel's column (or row) and a
uniform u ∈ [0, 1) into a film coordinate along that axis.

  box:       w = 1 on the pixel: x = index + u (the uniform jitter).
  gaussian:  w(t) = max(0, exp(−t²/(2σ²)) − exp(−r²/(2σ²))), r = 4σ, σ = stddev
             (Mitsuba's src/rfilters/gaussian.cpp). Mitsuba's scalar variants weight
             samples with a table of it, 31 values v_k = w(k·r/31) each held constant on
             |t| ∈ [k·r/31, (k+1)·r/31) (ReconstructionFilter::eval_discretized); that
             step function is the density sampled here, exactly, by inverting its
             piecewise-linear CDF, restricted to the part of [−r, r] that lies on the film.
"""
from __future__ import annotations

import numpy as np

#: the number of steps of Mitsuba's tabulated filter over [0, radius] (MI_FILTER_RESOLUTION)
RESOLUTION = 31


class BoxFilter:
    """The box filter: a sample lands uniformly inside its own pixel."""
    name = "box"
    radius = 0.5

    def positions(self, index, u, size: int, sample_border: bool = False):
        return np.asarray(index).astype(np.float64) + u


class GaussianFilter:
    """Mitsuba's windowed Gaussian of standard deviation `stddev` pixels, radius 4·stddev,
    as the step function of its scalar variants' table (see the module docstring)."""
    name = "gaussian"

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

    def sample(self, u, lo, hi):
        """Offsets T from the density restricted to [lo, hi] ⊂ [−r, r] (lo < 0 < hi):
        T = F⁻¹(F(lo) + u·(F(hi) − F(lo))), the inverse of the piecewise-linear CDF."""
        f_lo, f_hi = self.cumulative(lo), self.cumulative(hi)
        t = np.interp(f_lo + np.asarray(u, np.float64) * (f_hi - f_lo), self.cdf, self.edges)
        return np.clip(t, lo, hi)

    def pdf(self, t, lo, hi):
        """The density of `sample`'s offsets: the step density renormalised on [lo, hi]."""
        t = np.asarray(t, np.float64)
        mass = self.cumulative(hi) - self.cumulative(lo)
        return np.where((t >= lo) & (t <= hi), self.eval(t) / mass, 0.0)

    def bounds(self, index, size: int, sample_border: bool = False):
        """The offsets [lo, hi] a pixel's samples may take along an axis of `size` pixels:
        [−r, r], cut to the film unless sample_border (Mitsuba then renders a border of
        pixels around the film as well)."""
        centre = np.asarray(index).astype(np.float64) + 0.5
        lo = np.full_like(centre, -self.radius)
        hi = np.full_like(centre, self.radius)
        if not sample_border:
            lo = np.maximum(lo, -centre)
            hi = np.minimum(hi, size - centre)
        return centre, lo, hi

    def positions(self, index, u, size: int, sample_border: bool = False):
        """Film coordinates along one axis for pixels `index` of an axis of `size` pixels:
        the centre index + ½ plus an offset drawn from the filter within `bounds`."""
        centre, lo, hi = self.bounds(index, size, sample_border)
        return centre + self.sample(u, lo, hi)


def make_filter(name: str, stddev: float = 0.5):
    """The filter of a scene's <rfilter type=name>. Mitsuba treats any filter of radius
    exactly ½ pixel as the box (ReconstructionFilter::is_box_filter): a gaussian with
    stddev 0.125 (in single precision) is one."""
    if name == "box" or float(np.float32(stddev)) * 4 == 0.5:
        return BoxFilter()
    return GaussianFilter(stddev)
