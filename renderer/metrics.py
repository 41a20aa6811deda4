"""The accuracy yardstick: how far an image lies from a converged reference.

One module for every place that judges an image (tests, `pathlab compare` / `bench`, the
benchmark scripts, the server's live statistics):

  relMSE            mean over pixels and channels of (x − r)² / (r² + 0.01)
  masked mean       per-channel image mean over the pixels whose reference stays ≤ 1 in every
                    channel (emitters seen directly are left out: their pixel-coverage noise
                    would swamp the mean of a scene with small bright lights)
  stderr of mean    √(a · Σ se²) / n over the same pixels, with a = 1 when pixels are
                    independent estimates (box film) and a = the filter's variance inflation
                    when a splatting filter makes neighbours share samples (3.3 for
                    Mitsuba's default gaussian: filters.GaussianFilter.variance_inflation)
  bias z-score      (mean(x) − mean(r)) / √(se_x² + se_r²): a biased estimator's |z| grows
                    like √N, an unbiased one's stays of order 1

  HDR-FLIP          NVIDIA's perceptual error (Andersson et al. 2021, "Visualizing Errors in
                    Rendered High Dynamic Range Images"): the linear images are tone mapped
                    (ACES) at exposures from c_start to c_stop, which FLIP derives from the
                    reference, LDR-FLIP compares each pair as seen at 67 pixels per degree, and
                    the per-pixel maximum over the exposures is the error, 0 (alike) .. 1

`check` applies the acceptance rule of the references: every channel mean within 0.5 % of the
reference's and, where Mitsuba 3's own relMSE at the same spp is known, relMSE ≤ 1.5× it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["relmse", "relmse_map", "rel_stderr", "relmse_estimate", "mean_mask", "masked_mean",
           "stderr_of_mean", "mean_difference", "bias_z", "flip_evaluate", "flip_map", "flip",
           "Check", "check", "RELMSE_EPSILON", "EMITTER_THRESHOLD", "MEAN_TOLERANCE", "RATIO_TOLERANCE"]

RELMSE_EPSILON = 1e-2
EMITTER_THRESHOLD = 1.0
MEAN_TOLERANCE = 0.005
RATIO_TOLERANCE = 1.5


def _f64(a) -> np.ndarray:
    return np.asarray(a, np.float64)


def relmse(image, reference) -> float:
    """mean((x − r)² / (r² + 0.01)) over every pixel and channel."""
    x, r = _f64(image), _f64(reference)
    return float(np.mean((x - r) ** 2 / (r * r + RELMSE_EPSILON)))


def relmse_map(image, reference) -> np.ndarray:
    """(H, W) per-pixel relMSE, the mean over channels: the error image."""
    x, r = _f64(image), _f64(reference)
    return ((x - r) ** 2 / (r * r + RELMSE_EPSILON)).mean(axis=-1)


def rel_stderr(mean, stderr) -> float:
    """mean of se / √(x² + 0.01): the relative standard error a render reports of itself."""
    m, se = _f64(mean), _f64(stderr)
    return float(np.mean(se / np.sqrt(m * m + RELMSE_EPSILON)))


def relmse_estimate(mean, stderr) -> float:
    """mean of se² / (x² + 0.01): the relMSE that the render's own variance implies (no
    reference needed; equal to the expected relMSE of an unbiased estimator)."""
    m, se = _f64(mean), _f64(stderr)
    return float(np.mean(se * se / (m * m + RELMSE_EPSILON)))


def mean_mask(reference) -> np.ndarray:
    """(H, W) bool: the pixels that enter the masked mean (reference ≤ 1 in every channel)."""
    return _f64(reference).max(axis=-1) <= EMITTER_THRESHOLD


def masked_mean(image, mask) -> np.ndarray:
    """(3,) per-channel mean of the image over the masked pixels."""
    return _f64(image)[mask].mean(axis=0)


def stderr_of_mean(stderr, mask, inflation: float = 1.0) -> np.ndarray:
    """(3,) standard error of the masked image mean, from the per-pixel standard errors;
    inflation: Var(sum) / Σ Var of neighbouring pixels (the film's rfilter.variance_inflation)."""
    se = _f64(stderr)[mask]
    return np.sqrt(inflation * (se * se).sum(axis=0)) / max(len(se), 1)


def mean_difference(image, reference) -> np.ndarray:
    """(3,) relative difference of the masked means, (mean x − mean r) / |mean r|."""
    keep = mean_mask(reference)
    mx, mr = masked_mean(image, keep), masked_mean(reference, keep)
    return (mx - mr) / np.maximum(np.abs(mr), 1e-12)


def bias_z(image, stderr, reference, reference_stderr=None, inflation: float = 1.0) -> np.ndarray:
    """(3,) z-score of the masked image mean against the reference's; the reference's own
    standard error is added in quadrature when given (both films of one filter, whose
    variance inflation is `inflation`)."""
    keep = mean_mask(reference)
    diff = masked_mean(image, keep) - masked_mean(reference, keep)
    var = stderr_of_mean(stderr, keep, inflation) ** 2
    if reference_stderr is not None:
        var = var + stderr_of_mean(reference_stderr, keep, inflation) ** 2
    return diff / np.maximum(np.sqrt(var), 1e-300)


def flip_evaluate(image, reference) -> tuple[np.ndarray, dict]:
    """(H, W) HDR-FLIP error map of a linear image against a linear reference (both (H, W, 3),
    non-negative; non-finite and negative values count as 0), and the parameters FLIP used
    (ppd, startExposure, stopExposure, numExposures, tonemapper). Needs flip-evaluator."""
    try:
        import flip_evaluator
    except ImportError:
        raise ImportError("FLIP needs the flip-evaluator package: pip install flip-evaluator") from None
    x, r = (np.clip(np.nan_to_num(np.asarray(a, np.float32), nan=0.0, posinf=0.0), 0.0, None)
            for a in (image, reference))
    if x.shape != r.shape:
        raise ValueError(f"image shape {x.shape} != reference shape {r.shape}")
    error, _, parameters = flip_evaluator.evaluate(r, x, "HDR", inputsRGB=True, applyMagma=False,
                                                   computeMeanError=False)
    return np.asarray(error, np.float32).reshape(r.shape[:2]), parameters


def flip_map(image, reference) -> np.ndarray:
    """(H, W) HDR-FLIP error map (see flip_evaluate)."""
    return flip_evaluate(image, reference)[0]


def flip(image, reference) -> float:
    """Mean HDR-FLIP error over the pixels, the mean of flip_map: 0 for identical images."""
    return float(np.mean(flip_map(image, reference), dtype=np.float64))


@dataclass
class Check:
    """The verdict of `check`, with the figures it rests on."""
    mean_difference: np.ndarray                  # (3,) relative, per channel
    relmse: float
    ratio: float | None = None                   # relMSE / Mitsuba 3's at the same spp
    nonfinite: int = 0
    problems: list[str] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return not self.problems

    def report(self) -> str:
        lines = [f"mean {c}: {100 * d:+.3f} %" for c, d in zip("RGB", self.mean_difference)]
        lines.append(f"relMSE: {self.relmse:.6g}")
        if self.ratio is not None:
            lines.append(f"relMSE / Mitsuba 3 relMSE: {self.ratio:.3f}")
        lines += self.problems
        lines.append("PASS" if self.passed else "FAIL")
        return "\n".join(lines)


def check(image, reference, mitsuba_relmse: float | None = None,
          mean_tol: float = MEAN_TOLERANCE, ratio_tol: float = RATIO_TOLERANCE) -> Check:
    """Judge an image against a reference (both (H, W, 3) linear RGB)."""
    x, r = _f64(image), _f64(reference)
    if x.shape != r.shape:
        raise ValueError(f"image shape {x.shape} != reference shape {r.shape}")
    bad = int(np.count_nonzero(~np.isfinite(x)))
    x = np.nan_to_num(x, nan=0.0, posinf=0.0, neginf=0.0) if bad else x
    diff = mean_difference(x, r)
    e = relmse(x, r)
    ratio = e / mitsuba_relmse if mitsuba_relmse else None
    res = Check(diff, e, ratio, bad)
    if bad:
        res.problems.append(f"non-finite values: {bad}")
    for c, d in zip("RGB", diff):
        if not abs(d) <= mean_tol:
            res.problems.append(f"mean {c} off by {100 * d:+.3f} % (tolerance {100 * mean_tol:g} %)")
    if ratio is not None and not ratio <= ratio_tol:
        res.problems.append(f"relMSE {ratio:.3f}x Mitsuba 3's (tolerance {ratio_tol:g}x)")
    return res
