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
             (Mitsuba's src/rfilters/gaussian.cpp).
  tent:      w(t) = max(0, 1 − |t|/r), r = radius (default 1).
  mitchell:  Mitchell and Netravali's cubic of parameters B, C (default 1/3, 1/3), r = 2:
             6w = (12 − 9B − 6C)|t|³ + (−18 + 12B + 6C)t² + (6 − 2B)            for |t| < 1,
                  (−B − 6C)|t|³ + (6B + 30C)t² + (−12B − 48C)|t| + (8B + 24C)   for |t| < 2.
  catmullrom: the same cubic with B = 0, C = ½.
  lanczos:   w(t) = sinc(πt)·sinc(πt/a) for |t| < a, a = lobes (default 3), r = a.
The last three have negative lobes: a pixel's filtered value Σ w L / Σ w may leave the range
of the samples, and Mitsuba's hdrfilm divides by Σ w whatever its sign (only a zero sum gives
0), as Film does. Mitsuba's scalar variants weight samples with a table of the filter, 31
values v_k = w(k·r/31) each held constant on |t| ∈ [k·r/31, (k+1)·r/31)
(ReconstructionFilter::eval_discretized); that step function is the weight used here (and,
for the gaussian, the density that sample_border samples, exactly, by inverting its
piecewise-linear CDF; a filter with negative lobes is no density and takes no sample_border).
Mitsuba's JIT variants (llvm_ad_rgb) evaluate w itself: a slightly different image.
"""
from __future__ import annotations

import numpy as np

#: the number of steps of Mitsuba's tabulated filter over [0, radius] (MI_FILTER_RESOLUTION)
RESOLUTION = 31
#: samples whose splat weights are computed at once (a few hundred kB of temporaries)
WEIGHT_BLOCK = 1 << 13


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


class TabulatedFilter:
    """A splatting filter as Mitsuba's scalar variants weight samples: the step function of
    its table of RESOLUTION values over [0, radius] (see the module docstring). Subclasses
    give `profile(k)`, the filter at k·radius/RESOLUTION for the integers k."""
    name = ""
    splats = True
    #: whether the filter has negative lobes (then it is no density: no sample_border)
    negative = False

    def __init__(self, radius: float):
        self.radius = float(radius)
        h = self.radius / RESOLUTION                       # the width of one step
        v = self.profile(np.arange(RESOLUTION))
        #: the 2·31 steps of the filter over [−r, r], left to right, normalised to ∫ = 1
        self.steps = np.concatenate((v[::-1], v)) / (2 * v.sum() * h)
        self.edges = -self.radius + h * np.arange(2 * RESOLUTION + 1)
        # the CDF at the edges, computed without h so that any radius > 0 stays finite
        self.cdf = np.concatenate(([0.0], np.cumsum(np.concatenate((v[::-1], v)))))
        self.cdf /= self.cdf[-1]
        #: the steps over [0, r] and a 0 past r: eval's table, looked up by step index
        self.table = np.append(self.steps[RESOLUTION:], 0.0)

    def profile(self, k):
        raise NotImplementedError

    def eval(self, t):
        """The normalised step density at offsets t from the pixel centre (0 outside r)."""
        t = np.asarray(t, np.float64)
        k = np.abs(t).reshape(-1)                       # the step index, in place:
        k /= self.radius / RESOLUTION
        np.floor(k, out=k)
        np.minimum(k, RESOLUTION, out=k)                # (RESOLUTION: past r)
        return self.table[k.astype(np.intp)].reshape(t.shape)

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
        offsets = np.arange(-self.reach, self.reach + 1, dtype=np.float64)[:, None]
        u = np.asarray(u, np.float64).reshape(-1)
        w = np.empty((len(offsets), len(u)))
        for a in range(0, len(u), WEIGHT_BLOCK):     # (blocks whose temporaries stay in cache)
            w[:, a:a + WEIGHT_BLOCK] = self.eval(u[None, a:a + WEIGHT_BLOCK] - 0.5 - offsets)
        return w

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


class GaussianFilter(TabulatedFilter):
    """Mitsuba's windowed Gaussian of standard deviation `stddev` pixels, radius 4·stddev."""
    name = "gaussian"

    def __init__(self, stddev: float = 0.5):
        self.stddev = float(stddev)
        super().__init__(4 * self.stddev)

    def profile(self, k):
        # v_k = w(k h): with r = 4σ, (k h)² / (2σ²) = (4k / 31)² / 2, whatever σ
        return np.maximum(0.0, np.exp(-0.5 * (4.0 * k / RESOLUTION) ** 2) - np.exp(-8.0))


class TentFilter(TabulatedFilter):
    name = "tent"

    def __init__(self, radius: float = 1.0):
        super().__init__(radius)

    def profile(self, k):
        return np.maximum(0.0, 1.0 - k / RESOLUTION)


class MitchellFilter(TabulatedFilter):
    """Mitchell–Netravali's cubic (B, C), radius 2; Catmull–Rom is B = 0, C = ½."""
    name = "mitchell"
    negative = True

    def __init__(self, B: float = 1 / 3, C: float = 1 / 3):
        self.B, self.C = float(B), float(C)
        super().__init__(2.0)

    def profile(self, k):
        x = 2.0 * k / RESOLUTION
        B, C = self.B, self.C
        inner = (12 - 9 * B - 6 * C) * x ** 3 + (-18 + 12 * B + 6 * C) * x ** 2 + (6 - 2 * B)
        outer = ((-B - 6 * C) * x ** 3 + (6 * B + 30 * C) * x ** 2 + (-12 * B - 48 * C) * x
                 + (8 * B + 24 * C))
        return np.where(x < 1, inner, np.where(x < 2, outer, 0.0)) / 6


class LanczosFilter(TabulatedFilter):
    """The Lanczos windowed sinc of `lobes` lobes, radius = lobes."""
    name = "lanczos"
    negative = True

    def __init__(self, lobes: int = 3):
        self.lobes = int(lobes)
        super().__init__(float(self.lobes))

    def profile(self, k):
        x = self.radius * k / RESOLUTION
        return np.sinc(x) * np.sinc(x / self.lobes)          # np.sinc(x) = sin(πx)/(πx)


FILTERS = {"gaussian": GaussianFilter, "tent": TentFilter, "mitchell": MitchellFilter,
           "catmullrom": lambda: MitchellFilter(0.0, 0.5), "lanczos": LanczosFilter}


def make_filter(name: str, stddev: float = 0.5, **params):
    """The filter of a scene's <rfilter type=name> (the gaussian's stddev, the others'
    radius, B, C or lobes in params). Mitsuba treats any filter of radius exactly ½ pixel as
    the box (ReconstructionFilter::is_box_filter): a gaussian with stddev 0.125 (in single
    precision) is one, and so is a tent of radius ½."""
    if name == "box" or (name == "gaussian" and float(np.float32(stddev)) * 4 == 0.5):
        return BoxFilter()
    if name == "gaussian":
        return GaussianFilter(stddev)
    f = FILTERS[name](**params)
    return BoxFilter() if float(np.float32(f.radius)) == 0.5 else f
