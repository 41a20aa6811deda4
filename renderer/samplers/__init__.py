"""Samplers: where the random numbers of a path come from.

  independent   every number its own hash (rng.py): error ∝ 1/√N whatever the integrand
  stratified    jittered strata per pixel that refine progressively (stratified.py)
  sobol         Owen-scrambled Sobol (0, 2)-sequences per pixel (sobol.py)

All three give, for sample k (the pass) of pixel p, the pair of dimension `dim` (rng.py's
table: pixel jitter, then per bounce light selection, light point, BSDF direction, lobe and
Russian roulette) as a function of (seed, k, p, dim) alone, so images do not depend on how
the passes are batched, chunked or spread over threads. Each sample is uniform in every
pair and the pairs are independent of each other: all three are unbiased; the stratified
and Sobol samplers only place the samples of one pixel more evenly across its passes.

The interface the integrator uses: `samples = sampler.samples(seed, passes, pixels, P)` for
a wave (arrays, one entry per sample; P the image's pixel count), then
`u1, u2 = samples.uniform2(sid, dim)` for the samples sid of the wave (None: all of them).

Mitsuba's sampler plugins map onto them (MITSUBA_SAMPLERS): independent → independent;
stratified, multijitter and orthogonal → stratified; ldsampler → sobol.
"""
from __future__ import annotations

from .independent import IndependentSampler
from .sobol import SobolSampler
from .stratified import StratifiedSampler

SAMPLERS = ("independent", "stratified", "sobol")

MITSUBA_SAMPLERS = {"independent": "independent", "stratified": "stratified",
                    "multijitter": "stratified", "orthogonal": "stratified",
                    "ldsampler": "sobol"}

_CLASSES = {"independent": IndependentSampler, "stratified": StratifiedSampler,
            "sobol": SobolSampler}
_MADE: dict = {}


def make_sampler(name: str):
    """The sampler of that name (one shared instance each: they hold only tables)."""
    if name not in _CLASSES:
        raise ValueError(f"unknown sampler {name!r}; choose one of {', '.join(SAMPLERS)}")
    if name not in _MADE:
        _MADE[name] = _CLASSES[name]()
    return _MADE[name]


def point_set(name: str, n: int, *, seed: int = 0, pixel: int = 0, dim: int = 0):
    """The first n samples of one pixel in one dimension pair: (n, 2) float32 — what a
    pixel sees of the sampler over n passes (for the sampling lab and the tests)."""
    import numpy as np
    samples = make_sampler(name).samples(seed, np.arange(n), np.full(n, pixel), pixel + 1)
    return np.stack(samples.uniform2(None, dim), axis=1)
