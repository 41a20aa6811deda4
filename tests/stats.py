"""Statistical helpers for the sampling and rendering tests.

χ² goodness of fit of 2-D sample distributions (after Nori's warptest) lives in
renderer/chi2.py, which the viewer's sampling lab shares; it is re-exported here
(Domain and its charts, integrate, chi2_counts, chi2_test_2d, uniforms).

Mean tests (z / t) compare Monte Carlo estimates against closed forms; `image_test` does so
for rendered images pixel by pixel from the film's per-pixel variance.

Every test returns a result with a p-value and `passed = p ≥ α`, where α is the family-wise
level divided by the number of tests (Bonferroni). `summary()` gives a readable report,
printed by `check()` before failing.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats as sps

from renderer.chi2 import (Domain, chi2_counts, chi2_test_2d, cone_domain,  # noqa: F401
                           disk_domain, domain_density, ggx_domain, halfvector_domain,
                           hemisphere_domain, integrate, sphere_domain, triangle_domain,
                           uniforms)

#: the level of the sampling modules (test_warps, test_bsdf_sampling, test_lights): each χ²
#: or mean test runs at α / n_tests, n_tests an upper bound on the statistical tests of one
#: module (Bonferroni), so that a correct sampler fails a module with probability below α.
#: Their random numbers come from fixed seeds: every run sees the same samples.
SAMPLING_LEVEL = dict(alpha=0.01, n_tests=200)

# --------------------------------------------------------------------------------------------
# Mean tests
# --------------------------------------------------------------------------------------------
@dataclass
class MeanResult:
    name: str
    estimate: float
    expected: float
    stderr: float
    statistic: float
    p_value: float
    alpha: float
    n: int
    detail: str = ""

    @property
    def passed(self) -> bool:
        return self.p_value >= self.alpha

    def summary(self) -> str:
        rel = (self.estimate - self.expected) / self.expected if self.expected else float("nan")
        s = (f"mean test {self.name}: {'PASS' if self.passed else 'REJECT'}  "
             f"estimate={self.estimate:.6g} ± {self.stderr:.3g}  expected={self.expected:.6g}  "
             f"(rel. diff {rel:+.3%})  stat={self.statistic:+.3f}  p={self.p_value:.3g}  "
             f"α={self.alpha:.3g}  n={self.n}")
        return s + ("\n" + self.detail if self.detail else "")


def z_test(estimate: float, expected: float, stderr: float, *, alpha: float = 0.01,
           n_tests: int = 1, name: str = "", n: int = 0, abs_tol: float = 0.0) -> MeanResult:
    """Two-sided z-test of an estimate with known (or well estimated) standard error.
    abs_tol: a floor on the error scale for quantities computed in float32 (rounding), so
    that a deterministic result equal to the expectation up to rounding passes."""
    scale = float(np.hypot(stderr, abs_tol))
    diff = float(estimate) - float(expected)
    if scale > 0:
        z = diff / scale
    else:
        z = 0.0 if diff == 0 else np.inf * np.sign(diff)
    p = float(2 * sps.norm.sf(abs(z))) if np.isfinite(z) else 0.0
    return MeanResult(name, float(estimate), float(expected), float(stderr), float(z), p,
                      alpha / n_tests, n)


def t_test_mean(samples, expected: float, *, alpha: float = 0.01, n_tests: int = 1,
                name: str = "") -> MeanResult:
    """Two-sided one-sample t-test that the samples' mean equals `expected`."""
    x = np.asarray(samples, np.float64).ravel()
    n = len(x)
    m = float(x.mean())
    se = float(x.std(ddof=1) / np.sqrt(n)) if n > 1 else 0.0
    if se > 0:
        t = (m - expected) / se
        p = float(2 * sps.t.sf(abs(t), n - 1))
    else:
        t = 0.0 if m == expected else np.inf
        p = 1.0 if m == expected else 0.0
    return MeanResult(name, m, float(expected), se, float(t), p, alpha / n_tests, n)


def binomial_test(successes: int, trials: int, p: float, *, alpha: float = 0.01,
                  n_tests: int = 1, name: str = "") -> MeanResult:
    """Exact two-sided binomial test of a success probability."""
    r = sps.binomtest(int(successes), int(trials), float(p))
    se = np.sqrt(p * (1 - p) / trials)
    return MeanResult(name, successes / trials, p, float(se),
                      (successes / trials - p) / se if se > 0 else 0.0, float(r.pvalue),
                      alpha / n_tests, trials)


def image_test(mean, variance, spp: int, expected, *, alpha: float = 0.01, n_tests: int = 1,
               name: str = "", rel_floor: float = 0.0, block: int | None = 4) -> MeanResult:
    """Compare a rendered image with a closed-form expectation.

    mean, variance: the film's (H, W) or (H, W, C) per-pixel mean and per-sample variance
    after `spp` independent samples. Pixels are independent of each other (each has its own
    random streams); the channels of one pixel are not (they share the path), so the
    channels are tested separately. Two z-tests, Bonferroni over both and the channels:
      * the image-wide mean of (mean − expected), standard error √(Σ var / spp) / P:
        sensitive to a small systematic bias everywhere;
      * the worst block of block×block pixels (Bonferroni over the blocks): sensitive to an
        error confined to a part of the image. Blocks rather than single pixels, because one
        pixel's few samples are far from normal for skewed estimators (a pixel whose paths
        all miss a small light, or all end at the first Russian roulette, has a sample
        variance of zero). block=None skips this test.
    rel_floor: the relative float32 rounding allowed for (systematic, so it is not divided
    by √P): rel_floor·mean|expected| is added in quadrature to each standard error."""
    m = np.asarray(mean, np.float64)
    if m.ndim == 2:
        m = m[..., None]
    v = np.asarray(variance, np.float64).reshape(m.shape)
    e = np.asarray(expected, np.float64)
    if e.ndim == 2:                          # (H, W): the same in every channel
        e = e[..., None]
    e = np.broadcast_to(e, m.shape)          # scalars and (C,) colours broadcast too
    H, W, C = m.shape
    diff = m - e
    rows, cols = np.meshgrid(np.arange(H), np.arange(W), indexing="ij")
    lines, p_parts = [], []

    def group_z(label):
        # z of the mean residual over each group of pixels (label: (H, W) group ids)
        k = label.max() + 1
        cnt = np.bincount(label.ravel(), minlength=k)
        out = []
        for c in range(C):
            d = np.bincount(label.ravel(), diff[..., c].ravel(), minlength=k) / cnt
            var = np.bincount(label.ravel(), v[..., c].ravel(), minlength=k) / spp / cnt ** 2
            em = np.bincount(label.ravel(), np.abs(e[..., c]).ravel(), minlength=k) / cnt
            se = np.sqrt(var + (rel_floor * em) ** 2)
            with np.errstate(divide="ignore", invalid="ignore"):
                z = np.where(se > 0, d / se, np.where(d == 0, 0.0, np.inf))
            out.append((d, se, z, em))
        return out

    whole = group_z(np.zeros((H, W), int))
    p_agg = []
    for c, (d, se, z, em) in enumerate(whole):
        p_c = float(2 * sps.norm.sf(abs(z[0]))) if np.isfinite(z[0]) else 0.0
        p_agg.append(p_c)
        lines.append(f"  channel {c}: image mean {m[..., c].mean():.6g} vs expected "
                     f"{e[..., c].mean():.6g}; residual {d[0]:+.4g} ± {se[0]:.3g} "
                     f"(rel. {d[0] / em[0] if em[0] else float('nan'):+.3%}), z={z[0]:+.2f}, "
                     f"p={p_c:.3g}")
    p_parts.append(min(1.0, C * min(p_agg)))
    if block:
        nbx = -(-W // block)
        label = (rows // block) * nbx + cols // block
        parts = group_z(label)
        zs = np.stack([z for _, _, z, _ in parts])            # (C, blocks)
        k = np.unravel_index(int(np.argmax(np.abs(zs))), zs.shape)
        zmax = float(np.abs(zs[k]))
        p1 = float(2 * sps.norm.sf(zmax)) if np.isfinite(zmax) else 0.0
        p_blk = float(min(1.0, -np.expm1(zs.size * np.log1p(-min(p1, 1.0 - 1e-16))))) if p1 < 1 else 1.0
        p_parts.append(p_blk)
        c, j = k
        d, se, _, em = parts[c]
        by, bx = divmod(int(j), nbx)
        lines.append(f"  worst {block}×{block} block: rows {by * block}..{min(H, (by + 1) * block) - 1}, "
                     f"cols {bx * block}..{min(W, (bx + 1) * block) - 1}, channel {c}: residual "
                     f"{d[j]:+.4g} ± {se[j]:.3g} on {em[j]:.6g} (z={zs[k]:+.2f}), "
                     f"p(max over {zs.size} blocks)={p_blk:.3g}")
    p = min(1.0, len(p_parts) * min(p_parts))
    lines.append(f"  spp={spp}, finite: {bool(np.isfinite(m).all())}, "
                 f"min variance {float(v.min()):.3g}")
    worst = int(np.argmin(p_agg))
    d, se, z, _ = whole[worst]
    return MeanResult(name, float(m.mean()), float(e.mean()), float(se[0]), float(z[0]), p,
                      alpha / n_tests, H * W, "\n".join(lines))


def check(result) -> None:
    """Assert that a test passed, printing its summary first (pytest shows it on failure)."""
    print(result.summary())
    assert result.passed, result.summary()


def check_rejects(result) -> None:
    """Assert that a test REJECTED (negative controls)."""
    print(result.summary())
    assert not result.passed, "expected a rejection:\n" + result.summary()
