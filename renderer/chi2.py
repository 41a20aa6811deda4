"""χ² goodness of fit of sampling routines to their pdfs, after Nori's warptest.

A routine maps uniforms in [0, 1)^d to samples (directions, points, lights). To test it,
samples are mapped to a rectangle of coordinates (a `Domain`), histogrammed on a grid, and
compared with the expected counts N·∫_bin p, where the density is integrated over every bin
numerically (adaptive Gauss-Legendre in float64). Bins expecting fewer than 5 samples are
pooled, and samples that fall outside the domain (or that the sampler marks invalid) are
counted in one extra "remainder" cell whose expectation is N·(1 − ∫p): a sampler that
produces too many or too few valid samples fails as well. Pearson's statistic
    χ² = Σ_cells (O − E)² / E
is referred to the χ² distribution with (cells − 1) degrees of freedom; its survival
function is the regularized upper incomplete gamma Q(k/2, χ²/2) (`chi2_sf`).

The test suite (tests/stats.py and the sampling tests) and the sampling lab (warptest.py)
use this module.
"""

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

TWO_PI = 2 * np.pi


# --------------------------------------------------------------------------------------------
# Domains: sample space  <->  a rectangle of 2-D coordinates
# --------------------------------------------------------------------------------------------
@dataclass
class Domain:
    """A chart of the sample space.

    to_coords(samples) -> (x, y, inside)  coordinates of each sample (float64) and whether the
                                          sample lies in the charted region
    from_coords(x, y)  -> (samples, jac)  the sample at each coordinate and the Jacobian
                                          |d(measure of pdf) / dx dy| there
    bounds: ((x0, x1), (y0, y1))
    """
    name: str
    bounds: tuple
    to_coords: Callable
    from_coords: Callable
    labels: tuple = ("x", "y")


def _spherical(w):
    w = np.asarray(w, np.float64)
    phi = np.mod(np.arctan2(w[1], w[0]), TWO_PI)
    return phi


def _dir_from(cos_t, phi):
    sin_t = np.sqrt(np.maximum(0.0, 1.0 - cos_t * cos_t))
    return np.stack((sin_t * np.cos(phi), sin_t * np.sin(phi), cos_t))


def hemisphere_domain() -> Domain:
    """Directions with z > 0 in coordinates (cosθ, φ): dω = dcosθ dφ, Jacobian 1."""
    def to(w):
        w = np.asarray(w, np.float64)
        ln = np.sqrt(w[0] ** 2 + w[1] ** 2 + w[2] ** 2)
        return w[2] / np.where(ln > 0, ln, 1), _spherical(w), (w[2] > 0) & np.isfinite(ln)

    def frm(c, phi):
        return _dir_from(c, phi), np.ones_like(c)
    return Domain("hemisphere", ((0.0, 1.0), (0.0, TWO_PI)), to, frm, ("cosθ", "φ"))


def sphere_domain() -> Domain:
    """All directions in coordinates (cosθ, φ) ∈ [−1, 1] × [0, 2π)."""
    def to(w):
        w = np.asarray(w, np.float64)
        ln = np.sqrt(w[0] ** 2 + w[1] ** 2 + w[2] ** 2)
        return w[2] / np.where(ln > 0, ln, 1), _spherical(w), np.isfinite(ln) & (ln > 0)

    def frm(c, phi):
        return _dir_from(c, phi), np.ones_like(c)
    return Domain("sphere", ((-1.0, 1.0), (0.0, TWO_PI)), to, frm, ("cosθ", "φ"))


def cone_domain(one_minus_cos_max: float) -> Domain:
    """Directions within θmax of +z in the rescaled coordinate s = (1 − cosθ)/(1 − cosθmax)
    ∈ [0, 1] and φ. 1 − cosθ is taken as (x² + y²)/(1 + z) above the equator, which keeps
    its relative precision for tiny cones (1 − cosθmax down to 1e-6 and below).
    dω = dcosθ dφ = (1 − cosθmax) ds dφ."""
    omc = float(one_minus_cos_max)

    def to(w):
        w = np.asarray(w, np.float64)
        s2 = w[0] ** 2 + w[1] ** 2
        with np.errstate(divide="ignore", invalid="ignore"):
            one_minus_z = np.where(w[2] > 0, s2 / (1 + w[2]), 1 - w[2])
        s = one_minus_z / omc
        return s, _spherical(w), (s >= 0) & (s <= 1)

    def frm(s, phi):
        one_minus_z = s * omc
        z = 1 - one_minus_z
        r = np.sqrt(np.maximum(0, one_minus_z * (1 + z)))
        return np.stack((r * np.cos(phi), r * np.sin(phi), z)), np.full_like(s, omc)
    return Domain(f"cone(1-cos={omc:g})", ((0.0, 1.0), (0.0, TWO_PI)), to, frm, ("s", "φ"))


def disk_domain() -> Domain:
    """Points (x, y) of the unit disk in coordinates (r², φ): dA = ½ d(r²) dφ."""
    def to(p):
        x, y = np.asarray(p[0], np.float64), np.asarray(p[1], np.float64)
        r2 = x * x + y * y
        return r2, np.mod(np.arctan2(y, x), TWO_PI), r2 <= 1

    def frm(r2, phi):
        r = np.sqrt(r2)
        return (r * np.cos(phi), r * np.sin(phi)), np.full_like(r2, 0.5)
    return Domain("disk", ((0.0, 1.0), (0.0, TWO_PI)), to, frm, ("r²", "φ"))


def triangle_domain() -> Domain:
    """Barycentrics (b1, b2) of the unit triangle, in coordinates (s², b2/s), s = b1 + b2,
    which map the triangle onto the unit square with the constant Jacobian ½
    (b1 = √x (1 − y), b2 = √x y)."""
    def to(b):
        b1, b2 = np.asarray(b[0], np.float64), np.asarray(b[1], np.float64)
        s = b1 + b2
        y = np.where(s > 0, b2 / np.where(s > 0, s, 1), 0.5)
        return s * s, y, (b1 >= 0) & (b2 >= 0) & (s <= 1)

    def frm(x, y):
        s = np.sqrt(x)
        return (s * (1 - y), s * y), np.full_like(x, 0.5)
    return Domain("triangle", ((0.0, 1.0), (0.0, 1.0)), to, frm, ("(b1+b2)²", "b2/(b1+b2)"))


def ggx_domain(alpha: float) -> Domain:
    """Microfacet normals in a stretched coordinate x ∈ [0, 1] and φ, for which a sharp GGX
    lobe (α = 0.01) spreads over every bin instead of one. With t = tan²θ / (α² + tan²θ)
    (in which the slope distribution D(m)cosθm is uniform), x = 1 − √(1 − t): this keeps the
    Jacobian bounded at grazing normals. cos²θ = (1 − t)/(1 − t + α² t), and
    dω = |dcosθ/dx| dx dφ = α² / (1 − t + α² t)^{3/2} dx dφ."""
    a = float(alpha)
    a2 = a * a

    def to(m):
        m = np.asarray(m, np.float64)
        s2 = m[0] ** 2 + m[1] ** 2
        c = m[2]
        den = np.sqrt(a2 * c * c + s2)
        x = 1 - a * c / np.where(den > 0, den, 1)
        return x, _spherical(m), m[2] > 0

    def frm(x, phi):
        t = x * (2 - x)
        den = 1 - t + a2 * t
        c = np.sqrt((1 - t) / den)
        return _dir_from(c, phi), a2 / den ** 1.5
    return Domain(f"ggx-stretched(α={alpha:g})", ((0.0, 1.0), (0.0, TWO_PI)), to, frm,
                  ("1−√(1−tan²θ/(α²+tan²θ))", "φ"))


def halfvector_domain(wo, alpha: float) -> Domain:
    """Reflected directions wi = 2(wo·m)m − wo charted by their half vector m in the
    stretched GGX coordinates: dωi = 4 |wo·m| dωm. Resolves the sharpest lobes."""
    wo = np.asarray(wo, np.float64).reshape(3, 1)
    g = ggx_domain(alpha)

    def to(wi):
        wi = np.asarray(wi, np.float64)
        h = wo + wi
        ln = np.sqrt(h[0] ** 2 + h[1] ** 2 + h[2] ** 2)
        m = h / np.where(ln > 0, ln, 1)
        t, phi, inside = g.to_coords(m)
        return t, phi, inside & (ln > 0) & (wi[2] > 0)

    def frm(t, phi):
        m, jac = g.from_coords(t, phi)
        wom = wo[0] * m[0] + wo[1] * m[1] + wo[2] * m[2]
        wi = 2 * wom * m - wo
        return wi, jac * 4 * np.abs(wom)
    return Domain(f"half-vector {g.name}", g.bounds, to, frm, g.labels)


# --------------------------------------------------------------------------------------------
# Integrating a density over the bins of a grid
# --------------------------------------------------------------------------------------------
def integrate_bins(density: Callable, bounds, bins, order: int = 4, rtol: float = 1e-6,
                   max_depth: int = 9, atol: float = 1e-10, edge_depth: int = 6,
                   max_cells: int = 400_000) -> np.ndarray:
    """∫ density(x, y) dx dy over every cell of a bins[0] × bins[1] grid on `bounds`, float64.

    Adaptive Gauss-Legendre: each cell is integrated with an order×order rule and again as
    four quarters; cells where the two disagree by more than max(rtol·|I|, atol·area share)
    are split, up to max_depth times (and while fewer than max_cells cells are pending).
    Cells that straddle the edge of the support (the density is zero at some of their nodes
    or of nine probe points near their corners, edge midpoints and centre, and positive at
    others) are split down to edge_depth whatever the estimates say, so that a thin sliver of
    support along a cell's side is found even when no Gauss node falls inside it.
    The density should be evaluated in float64: noise of a float32 evaluation above rtol
    would keep every cell splitting until the limits."""
    (x0, x1), (y0, y1) = bounds
    nx, ny = bins
    xs, ws = np.polynomial.legendre.leggauss(order)
    xs = 0.5 * (xs + 1)                       # nodes on [0, 1]
    ws = 0.5 * ws
    gx, gy = np.meshgrid(xs, xs, indexing="ij")
    gw = np.outer(ws, ws).ravel()
    probe = np.array([1e-3, 0.5, 1 - 1e-3])
    px_, py_ = np.meshgrid(probe, probe, indexing="ij")
    ux = np.concatenate((gx.ravel(), px_.ravel()))
    uy = np.concatenate((gy.ravel(), py_.ravel()))
    ng = order * order
    total_area = (x1 - x0) * (y1 - y0)

    def rule(cx0, cy0, hx, hy):
        # Gauss rule on cells [cx0, cx0+hx] × [cy0, cy0+hy], vectorised over cells, plus
        # whether the density is zero somewhere and positive elsewhere in the cell
        px = cx0[:, None] + hx[:, None] * ux[None, :]
        py = cy0[:, None] + hy[:, None] * uy[None, :]
        f = np.asarray(density(px.ravel(), py.ravel()), np.float64).reshape(px.shape)
        f = np.where(np.isfinite(f), f, 0.0)
        pos = f > 0
        mixed = pos.any(axis=1) & ~pos.all(axis=1)
        return (f[:, :ng] @ gw) * hx * hy, mixed

    ix, iy = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    ix, iy = ix.ravel(), iy.ravel()
    hx = np.full(ix.shape, (x1 - x0) / nx)
    hy = np.full(ix.shape, (y1 - y0) / ny)
    cx = x0 + ix * hx
    cy = y0 + iy * hy
    owner = ix * ny + iy
    out = np.zeros(nx * ny)
    coarse, mixed = rule(cx, cy, hx, hy)
    for depth in range(max(max_depth, edge_depth) + 1):
        qx, qy = hx / 2, hy / 2
        sub_x = np.concatenate((cx, cx + qx, cx, cx + qx))
        sub_y = np.concatenate((cy, cy, cy + qy, cy + qy))
        sub_hx = np.tile(qx, 4)
        sub_hy = np.tile(qy, 4)
        parts, sub_mixed = rule(sub_x, sub_y, sub_hx, sub_hy)
        parts = parts.reshape(4, -1)
        sub_mixed = sub_mixed.reshape(4, -1)
        fine = parts.sum(axis=0)
        err = np.abs(fine - coarse)
        ok = (err <= np.maximum(rtol * np.abs(fine), atol * hx * hy / total_area)) | (depth >= max_depth)
        # cells on the edge of the support: split exactly down to edge_depth (an error
        # estimate there would ask for splitting along the whole edge to max_depth)
        edge = mixed | sub_mixed.any(axis=0)
        ok = np.where(edge, depth >= edge_depth, ok)
        if 4 * np.count_nonzero(~ok) > max_cells or depth == max(max_depth, edge_depth):
            ok[:] = True
        np.add.at(out, owner[ok], fine[ok])
        bad = np.flatnonzero(~ok)
        if len(bad) == 0:
            break
        # split the cells that did not converge into their quarters
        cx = sub_x.reshape(4, -1)[:, bad].ravel()
        cy = sub_y.reshape(4, -1)[:, bad].ravel()
        hx = sub_hx.reshape(4, -1)[:, bad].ravel()
        hy = sub_hy.reshape(4, -1)[:, bad].ravel()
        owner = np.tile(owner[bad], 4)
        coarse = parts[:, bad].ravel()
        mixed = sub_mixed[:, bad].ravel()
    return out.reshape(nx, ny)


def integrate(density: Callable, bounds, bins=(16, 16), **kw) -> float:
    """∫ density over the whole rectangle (sum of integrate_bins)."""
    return float(integrate_bins(density, bounds, bins, **kw).sum())


def domain_density(domain: Domain, pdf_fn: Callable) -> Callable:
    """The density in the domain's coordinates: pdf(sample(x, y)) · Jacobian."""
    def density(x, y):
        s, jac = domain.from_coords(x, y)
        return np.asarray(pdf_fn(s), np.float64) * jac
    return density


# --------------------------------------------------------------------------------------------
# χ² tests
# --------------------------------------------------------------------------------------------
@dataclass
class Chi2Result:
    name: str
    statistic: float
    dof: int
    p_value: float
    alpha: float
    n_samples: int
    observed: np.ndarray = field(repr=False)
    expected: np.ndarray = field(repr=False)
    pooled_cells: int = 0
    remainder: tuple = (0.0, 0.0)            # (observed, expected) outside the charted bins
    labels: tuple = ("x", "y")
    bounds: tuple | None = None

    @property
    def passed(self) -> bool:
        return self.p_value >= self.alpha

    def summary(self, worst: int = 8) -> str:
        lines = [f"χ² test {self.name}: {'PASS' if self.passed else 'REJECT'}  "
                 f"χ²={self.statistic:.2f}  dof={self.dof}  p={self.p_value:.3g}  "
                 f"α={self.alpha:.3g}  N={self.n_samples}  pooled cells={self.pooled_cells}",
                 f"  outside the bins / invalid: observed {self.remainder[0]:.0f}, "
                 f"expected {self.remainder[1]:.2f}"]
        obs, exp = self.observed.ravel(), self.expected.ravel()
        with np.errstate(divide="ignore", invalid="ignore"):
            contrib = np.where(exp > 0, (obs - exp) ** 2 / exp, np.where(obs > 0, np.inf, 0))
        order = np.argsort(-contrib)[:worst]
        if self.observed.ndim == 2:
            nx, ny = self.observed.shape
            lines.append(f"  largest deviations ({self.labels[0]} bin, {self.labels[1]} bin):")
            for k in order:
                i, j = divmod(int(k), ny)
                where = f"[{i:3d},{j:3d}]"
                if self.bounds is not None:
                    (x0, x1), (y0, y1) = self.bounds
                    xc = x0 + (i + 0.5) * (x1 - x0) / nx
                    yc = y0 + (j + 0.5) * (y1 - y0) / ny
                    where += f" ({self.labels[0]}≈{xc:.4g}, {self.labels[1]}≈{yc:.4g})"
                lines.append(f"    {where}: observed {obs[k]:.0f}, expected {exp[k]:.2f}, "
                             f"(o−e)²/e = {contrib[k]:.2f}")
        else:
            lines.append("  largest deviations (cell):")
            for k in order:
                lines.append(f"    [{int(k)}]: observed {obs[k]:.0f}, expected {exp[k]:.2f}, "
                             f"(o−e)²/e = {contrib[k]:.2f}")
        return "\n".join(lines)


def chi2_counts(observed, expected, *, alpha: float = 0.01, n_tests: int = 1,
                min_expected: float = 5.0, name: str = "", remainder=None,
                labels=("x", "y"), bounds=None) -> Chi2Result:
    """Pearson's χ² of observed counts against expected counts (same shape).

    Cells expecting fewer than `min_expected` are pooled into one cell (and that cell into
    the smallest regular one if it is still too small). `remainder` = (observed, expected)
    adds one more cell for samples outside the binned region. The totals need not match
    exactly (the expectation comes from numerical integration); the statistic is taken on
    the given expectations, as in Nori's warptest."""
    obs = np.asarray(observed, np.float64)
    exp = np.asarray(expected, np.float64)
    o, e = obs.ravel(), exp.ravel()
    if remainder is not None:
        o = np.append(o, remainder[0])
        e = np.append(e, max(remainder[1], 0.0))
    small = e < min_expected
    po, pe = o[small].sum(), e[small].sum()
    o, e = list(o[~small]), list(e[~small])
    pooled = int(small.sum())
    if pooled:
        if pe >= min_expected or not e:
            o.append(po); e.append(pe)
        else:
            k = int(np.argmin(e))
            o[k] += po; e[k] += pe
    o, e = np.array(o), np.array(e)
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = np.where(e > 0, (o - e) ** 2 / e, np.where(o > 0, np.inf, 0.0))
    stat = float(terms.sum())
    dof = max(len(o) - 1, 1)
    p = chi2_sf(stat, dof) if np.isfinite(stat) else 0.0
    return Chi2Result(name, stat, dof, p, alpha / n_tests, int(round(obs.sum() + (remainder[0] if remainder else 0))),
                      obs, exp, pooled, tuple(remainder) if remainder is not None else (0.0, 0.0),
                      labels, bounds)


def uniforms(n: int, dims: int, seed: int):
    """`dims` arrays of n float32 uniforms in [0, 1) (what the renderer's warps receive)."""
    g = np.random.default_rng(seed)
    return [g.random(n, dtype=np.float32) for _ in range(dims)]


def draw(sample_fn: Callable, n: int, dims: int, seed: int):
    """Samples of `sample_fn` from `dims` float32 arrays of n uniforms (fixed seed), and
    which are valid: sample_fn(*uniforms) -> samples, or (samples, valid)."""
    us = uniforms(n, dims, seed)
    out = sample_fn(*us)
    if isinstance(out, tuple) and len(out) == 2 and np.ndim(out[1]) == 1 and \
            np.asarray(out[1]).dtype == bool:
        return out
    return out, np.ones(n, bool)


def chi2_of_samples(samples, valid, pdf_fn: Callable, domain: Domain, *, bins=(10, 20),
                    alpha: float = 0.01, n_tests: int = 1, name: str = "", order: int = 4,
                    rtol: float = 1e-4, max_depth: int = 9,
                    expected_total: float | None = None) -> Chi2Result:
    """The χ² test of drawn samples (and their validity) against the density `pdf_fn`
    (see chi2_test_2d)."""
    n = len(valid)
    x, y, inside = domain.to_coords(samples)
    inside = np.asarray(inside, bool) & np.asarray(valid, bool) & np.isfinite(x) & np.isfinite(y)
    (x0, x1), (y0, y1) = domain.bounds
    inside &= (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
    hist, _, _ = np.histogram2d(x[inside], y[inside], bins=bins, range=domain.bounds)
    mass = integrate_bins(domain_density(domain, pdf_fn), domain.bounds, bins, order=order,
                          rtol=rtol, max_depth=max_depth)
    expected = n * mass
    total = mass.sum() if expected_total is None else expected_total
    remainder = (float(n - inside.sum()), float(n * (1 - total)))
    return chi2_counts(hist, expected, alpha=alpha, n_tests=n_tests, name=name or domain.name,
                       remainder=remainder, labels=domain.labels, bounds=domain.bounds)


def chi2_test_2d(sample_fn: Callable, pdf_fn: Callable, domain: Domain, *, n: int = 200_000,
                 bins=(10, 20), seed: int = 1, dims: int = 2, alpha: float = 0.01,
                 n_tests: int = 1, name: str = "", order: int = 4, rtol: float = 1e-4,
                 max_depth: int = 9, expected_total: float | None = None) -> Chi2Result:
    """Nori-style χ² test that `sample_fn` draws from the density `pdf_fn`.

    sample_fn(*uniforms) -> samples, or (samples, valid): takes `dims` float32 arrays of n
      uniforms; invalid samples (valid False) count as outside the domain.
    pdf_fn(samples) -> the density in the measure the domain's Jacobian refers to (solid
      angle for directions, area for points), evaluated on float64 samples.
    The pdf is integrated over every bin of the domain; the remainder cell expects
    N·(1 − ∫p) samples (or N − expected_total·N if the pdf's mass is given explicitly)."""
    samples, valid = draw(sample_fn, n, dims, seed)
    return chi2_of_samples(samples, valid, pdf_fn, domain, bins=bins, alpha=alpha,
                           n_tests=n_tests, name=name, order=order, rtol=rtol,
                           max_depth=max_depth, expected_total=expected_total)


def chi2_discrete(picks, pmf, *, alpha: float = 0.01, n_tests: int = 1, name: str = "",
                  labels=("value", "")) -> Chi2Result:
    """χ² test that the integers `picks` were drawn with probabilities `pmf` (e.g. the light
    chosen by an alias table): counts per value against N·pmf."""
    pmf = np.asarray(pmf, np.float64)
    counts = np.bincount(np.asarray(picks, np.int64), minlength=len(pmf))[:len(pmf)]
    return chi2_counts(counts, len(picks) * pmf, alpha=alpha, n_tests=n_tests, name=name,
                       remainder=(float(len(picks) - counts.sum()), len(picks) * (1 - pmf.sum())),
                       labels=labels)


# --------------------------------------------------------------------------------------------
# The χ² survival function
# --------------------------------------------------------------------------------------------
def chi2_sf(x: float, dof: int) -> float:
    """P(X ≥ x) for X ~ χ²(dof): the regularized upper incomplete gamma Q(dof/2, x/2)."""
    if x <= 0:
        return 1.0
    if not math.isfinite(x):
        return 0.0
    return gamma_q(0.5 * dof, 0.5 * x)


def gamma_q(a: float, x: float, eps: float = 1e-15, max_iter: int = 100_000) -> float:
    """Q(a, x) = Γ(a, x) / Γ(a). Below x = a + 1 the series
        P(a, x) = e^{−x} x^a / Γ(a + 1) · Σ_k x^k / ((a + 1)···(a + k)),   Q = 1 − P
    converges fast; above it, the continued fraction of Γ(a, x) (modified Lentz)
        Q(a, x) = e^{−x} x^a / Γ(a) · 1 / (x + 1 − a − 1·(1 − a) / (x + 3 − a − ...))."""
    log_front = -x + a * math.log(x) - math.lgamma(a)
    if x < a + 1:
        term = total = 1.0 / a
        ap = a
        for _ in range(max_iter):
            ap += 1
            term *= x / ap
            total += term
            if abs(term) < abs(total) * eps:
                break
        return max(0.0, 1.0 - total * math.exp(log_front))
    tiny = 1e-300
    b = x + 1 - a
    c = 1 / tiny
    d = 1 / b
    h = d
    for i in range(1, max_iter):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1 / d
        delta = d * c
        h *= delta
        if abs(delta - 1) < eps:
            break
    return min(1.0, math.exp(log_front) * h)
