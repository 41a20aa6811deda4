"""Isotropic microfacet distributions with separable Smith masking, G(wo, wi) = G1(wo) G1(wi).

GGX (Trowbridge-Reitz):
D(m) = α² / (π (sin²θm + α² cos²θm)²)            — written with sin² = mx² + my², exact
                                                     near the normal even for α = 0.01
G1(v) = 2 / (1 + √(1 + α² tan²θv))                — zero where v·m and v·n disagree
Visible normals (Heitz 2018): m ~ D_v(m) = G1(v) max(0, v·m) D(m) / cosθv.

Beckmann:
D(m) = exp(−tan²θm / α²) / (π α² cos⁴θm)
G1(v) ≈ (3.535a + 2.181a²) / (1 + 2.276a + 2.577a²), a = 1 / (α tanθv), 1 for a ≥ 1.6
                                                   — the rational fit Mitsuba 3 evaluates
Sampled by its slopes (Walter et al. 2007): tan²θm = −α² ln(1 − u1), φ = 2π u2, which draws
m ~ D(m) cosθm (all normals, not only the visible ones).

Anisotropic roughness (Mitsuba's alpha_u, alpha_v): α_u along the tangent s (local x, from
dp/du), α_v along t (local y). The distributions are the isotropic ones of unit roughness
stretched by (α_u, α_v) in the slope plane:
GGX       D(m) = 1 / (π α_u α_v (mx²/α_u² + my²/α_v² + mz²)²),
          G1(v) = 2 / (1 + √(1 + (α_u² vx² + α_v² vy²) / vz²)),
          visible normals: v stretched to (α_u vx, α_v vy, vz), sampled as for α = 1,
          the normal unstretched (Heitz 2018);
Beckmann  D(m) = exp(−(mx²/α_u² + my²/α_v²) / mz²) / (π α_u α_v mz⁴), G1 with
          a = vz / √(α_u² vx² + α_v² vy²), m ~ D cosθm from the slopes (α_u r cos φ,
          α_v r sin φ), r² = −ln(1 − u1).
With α_u = α_v these are the formulas above; `make_distribution(name, α_u, α_v)` gives the
isotropic classes then, so isotropic materials keep their exact arithmetic.

As in Mitsuba 3, α is at least ALPHA_MIN: α = 0 is a near-perfect mirror, not a Dirac delta.
All classes offer, for v above the surface:
  sample(v, u1, u2) -> m         pdf(v, m): the density of m in solid angle
  D(m)                           G1(v, m, vm): vm = v·m when the caller has it
  weight(v, w, m)   -> D G1(v) G1(w) |v·m| / (pdf(v, m) cosθv), the factor both microfacet
                       lobes (reflection, refraction) keep in f·cosθ / p
"""
from __future__ import annotations

import copy

import numpy as np

from .. import vec
from ..scene.specs import P, Plugin, in_range
from ..scene.xml import fail
from ..vec import dot
from .arrays import keep, normalized

PI = np.float32(np.pi)
TWO_PI = np.float32(2 * np.pi)
#: the smallest roughness (Mitsuba 3 clamps α to it)
ALPHA_MIN = 1e-4


def on_its_side(g, v, m, vm, c2):
    """G1 as (n,) float32: g where v·m (vm, when the caller has it) and cosθv share their
    sign and cosθv ≠ 0 (c2 = cos²θv), else 0: a microfacet is seen from its front only."""
    ok = (dot(v, m) if vm is None else vm) * v[2] > 0
    ok &= c2 > 0
    return keep(g, ok).astype(np.float32, copy=False)


def ggx_g1(t, v, m, vm, c2):
    """Smith's G1 of GGX from t = α² tan²θv: 2 / (1 + √(1 + t)), on v's side of m
    (computed in t)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t += 1
        np.sqrt(t, out=t)
        t += 1
        np.divide(2, t, out=t)
    return on_its_side(t, v, m, vm, c2)


class Distribution:
    """A microfacet distribution of roughness α (clamped to ALPHA_MIN, as Mitsuba 3 does)."""
    name = "?"
    visible = False

    def __init__(self, alpha):
        """alpha: a number, or one per path (n,) (rough conductors sharing a kernel)."""
        alpha = np.maximum(np.asarray(alpha, np.float64), ALPHA_MIN)
        self.alpha = alpha.astype(np.float32)[()]
        self.a2 = (alpha * alpha).astype(np.float32)[()]


class GGX(Distribution):
    name = "ggx"
    #: sample() draws visible normals, so that the reflected pdf is G1(wo) D / (4 cosθo)
    visible = True

    def D(self, m):
        # den = sin²θm + α² cos²θm,  D = α² / (π den²)
        den = m[0] * m[0]
        den += m[1] * m[1]
        den += np.multiply(m[2], m[2]) * self.a2
        ok = (m[2] > 0) & (den > 0)
        d = PI * den
        d *= den
        with np.errstate(divide="ignore", invalid="ignore"):
            np.divide(self.a2, d, out=d)
        return keep(d, ok).astype(np.float32, copy=False)

    def G1(self, v, m, vm=None):
        """G1(v) where v·m (vm, when the caller has it) and cosθv agree, else 0."""
        c2 = v[2] * v[2]
        # t = α² tan²θv,  tan²θv = sin²θv / cos²θv
        t = v[0] * v[0]
        t += v[1] * v[1]
        with np.errstate(divide="ignore", invalid="ignore"):
            t /= c2
            t *= self.a2
        return ggx_g1(t, v, m, vm, c2)

    def sample_visible(self, v, u1, u2):
        """A microfacet normal m with density D_v(m) (v must be above the surface)."""
        a = self.alpha
        # stretch the view vector into the hemisphere configuration: vh = |(α vx, α vy, vz)|
        vh = np.empty(v.shape, np.result_type(a, v))
        np.multiply(a, v[0], out=vh[0])
        np.multiply(a, v[1], out=vh[1])
        vh[2] = v[2]
        normalized(vh)
        # an orthonormal frame (t1, t2, vh): t1 = (−vh.y, vh.x, 0) / √lensq (or (1, 0, 0)),
        # t2 = vh × t1
        lensq = vh[0] * vh[0]
        lensq += vh[1] * vh[1]
        has = lensq > 0
        inv = np.sqrt(lensq)
        with np.errstate(divide="ignore"):
            np.divide(1, inv, out=inv)
        keep(inv, has)
        t1 = np.empty_like(vh)
        np.negative(vh[1], out=t1[0])
        t1[0] *= inv
        np.copyto(t1[0], 1, where=~has)
        np.multiply(vh[0], inv, out=t1[1])
        t1[2] = 0
        t2 = vec.cross(vh, t1)
        # a uniform disk point, squeezed onto the visible half of the projected hemisphere:
        # r = √u1, φ = 2π u2, p1 = r cos φ, p2 = r sin φ, s = (1 + vh.z) / 2,
        # p2 ← (1 − s) √max(0, 1 − p1²) + s p2,  p3 = √max(0, 1 − p1² − p2²)
        r = np.sqrt(u1)
        phi = TWO_PI * u2
        p1 = np.cos(phi)
        p1 *= r
        p2 = np.sin(phi, out=phi)
        p2 *= r
        s = 1 + vh[2]
        s *= 0.5
        rest = p1 * p1
        np.subtract(1, rest, out=rest)             # 1 − p1²
        q = np.maximum(0, rest)
        np.sqrt(q, out=q)
        q *= 1 - s
        p2 *= s
        p2 += q
        rest -= np.multiply(p2, p2, out=q)         # 1 − p1² − p2²
        p3 = np.maximum(0, rest, out=rest)
        np.sqrt(p3, out=p3)
        # nh = p1 t1 + p2 t2 + p3 vh
        nh = t1
        nh *= p1
        t2 *= p2
        nh += t2
        vh *= p3
        nh += vh
        # unstretch: m = |(α nh.x, α nh.y, max(nh.z, 0))|
        nh[0] *= a
        nh[1] *= a
        np.maximum(nh[2], 0, out=nh[2])
        return normalized(nh).astype(np.float32, copy=False)

    def pdf_visible(self, v, m):
        """D_v(m) = G1(v, m) max(0, v·m) D(m) / cosθv."""
        with np.errstate(divide="ignore", invalid="ignore"):
            p = self.G1(v, m) * np.maximum(vec.dot(v, m), 0) * self.D(m) / v[2]
        return np.where(v[2] > 0, p, 0).astype(np.float32, copy=False)

    def sample(self, v, u1, u2):
        return self.sample_visible(v, u1, u2)

    def pdf(self, v, m):
        return self.pdf_visible(v, m)

    def weight(self, v, w, m):
        """D G1(v) G1(w) |v·m| / (D_v(m) cosθv) = G1(w)."""
        return self.G1(w, m)


def beckmann_g1(s2, v, m, vm, c2):
    """Smith's G1 of Beckmann from s2 = α² sin²θv (1 at normal incidence, s2 = 0), on v's
    side of m (computed in s2)."""
    normal = s2 == 0                                     # normal incidence: no masking
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.sqrt(np.divide(c2, s2, out=s2), out=s2)   # 1 / (α tanθv)
        g = smith_beckmann(a)
    np.copyto(g, 1, where=normal)
    return on_its_side(g, v, m, vm, c2)


def smith_beckmann(a):
    """The rational fit of the Beckmann G1 at a = 1 / (α tanθv), in a's array:
    (3.535a + 2.181a²) / (1 + 2.276a + 2.577a²), 1 for a ≥ 1.6."""
    full = a >= 1.6
    # the fit at min(a, 1.6) is finite, so the choice is the exact blend fit·(a < 1.6) + (a ≥ 1.6)
    # (a NaN stays NaN, as np.where leaves it): no branch per element
    below = np.less(a, 1.6)
    np.minimum(a, 1.6, out=a)
    num = 3.535 * a
    num += np.multiply(2.181, a) * a
    den = np.multiply(a, 2.276)
    den += 1
    den += np.multiply(2.577, a) * a
    num /= den
    num *= below
    num += full
    return num


class Beckmann(Distribution):
    name = "beckmann"
    visible = False

    def D(self, m):
        c2 = m[2] * m[2]
        # D = exp(−tan²θm / α²) / (π α² cos⁴θm),  tan²θm = (mx² + my²) / cos²θm
        d = m[0] * m[0]
        d += m[1] * m[1]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            d /= c2
            np.negative(d, out=d)
            d /= self.a2
            np.exp(d, out=d)
            den = c2 * (PI * self.a2)
            den *= c2
            d /= den
        return keep(d, (m[2] > 0) & np.isfinite(d)).astype(np.float32, copy=False)

    def G1(self, v, m, vm=None):
        s2 = v[0] * v[0]
        s2 += v[1] * v[1]
        return beckmann_g1(np.multiply(self.a2, s2, out=s2), v, m, vm, v[2] * v[2])

    def sample(self, v, u1, u2):
        """m ~ D(m) cosθm: the slope (tanθ cos φ, tanθ sin φ) with tan²θ = −α² ln(1 − u1)."""
        tan_t = np.negative(u1)
        np.negative(np.log1p(tan_t, out=tan_t), out=tan_t)
        np.sqrt(tan_t, out=tan_t)
        tan_t *= self.alpha
        return slopes_normal(tan_t, tan_t, u2)

    def pdf(self, v, m):
        p = self.D(m)
        p *= np.maximum(m[2], 0)
        return p.astype(np.float32, copy=False)

    def weight(self, v, w, m):
        """D G1(v) G1(w) |v·m| / (D cosθm cosθv)."""
        vm = dot(v, m)
        g = self.G1(v, m, vm)
        g *= self.G1(w, m)
        g *= np.abs(vm, out=vm)
        with np.errstate(divide="ignore", invalid="ignore"):
            g /= m[2] * v[2]
        return keep(g, (m[2] > 0) & (v[2] > 0)).astype(np.float32, copy=False)


def slopes_normal(rx, ry, u2):
    """The normal |(rx cos φ, ry sin φ, 1)| of the slopes at φ = 2π u2."""
    phi = TWO_PI * u2
    m = np.empty((3,) + rx.shape, np.result_type(rx, phi))
    np.multiply(rx, np.cos(phi), out=m[0])
    np.multiply(ry, np.sin(phi, out=phi), out=m[1])
    m[2] = 1
    return normalized(m).astype(np.float32, copy=False)


class Anisotropic:
    """The roughness of an anisotropic distribution, α_u along local x and α_v along local y
    (each clamped to ALPHA_MIN), and the two sums its formulas share."""

    def __init__(self, alpha_u, alpha_v):
        """alpha_u, alpha_v: numbers, or one per path (n,) (textured roughness)."""
        self.au = np.maximum(np.asarray(alpha_u, np.float64), ALPHA_MIN).astype(np.float32)[()]
        self.av = np.maximum(np.asarray(alpha_v, np.float64), ALPHA_MIN).astype(np.float32)[()]

    def slopes2(self, m):
        """mx²/α_u² + my²/α_v²: m's slope in units of the roughness, squared, times cos²θm."""
        q = np.square(m[0] / self.au)
        q += np.square(m[1] / self.av)
        return q

    def projected2(self, v):
        """α_u² vx² + α_v² vy² = α(φv)² sin²θv."""
        t = np.square(self.au * v[0])
        t += np.square(self.av * v[1])
        return t


class AnisotropicGGX(Anisotropic, GGX):
    """GGX of roughness α_u along local x and α_v along local y."""

    def D(self, m):
        # q = mx²/α_u² + my²/α_v² + mz²,  D = 1 / (π α_u α_v q²)
        q = self.slopes2(m)
        q += m[2] * m[2]
        ok = (m[2] > 0) & (q > 0)
        d = q * (PI * self.au * self.av)
        d *= q
        with np.errstate(divide="ignore", invalid="ignore"):
            np.divide(1, d, out=d)
        return keep(d, ok).astype(np.float32, copy=False)

    def G1(self, v, m, vm=None):
        c2 = v[2] * v[2]
        # t = α(φ)² tan²θv = (α_u² vx² + α_v² vy²) / vz²
        t = self.projected2(v)
        with np.errstate(divide="ignore", invalid="ignore"):
            t /= c2
        return ggx_g1(t, v, m, vm, c2)

    def sample_visible(self, v, u1, u2):
        """Stretch v by (α_u, α_v), draw a visible normal of GGX with α = 1, unstretch."""
        vh = np.empty(v.shape, np.result_type(self.au, v))
        np.multiply(self.au, v[0], out=vh[0])
        np.multiply(self.av, v[1], out=vh[1])
        vh[2] = v[2]
        nh = GGX.sample_visible(UNIT_GGX, normalized(vh), u1, u2)
        nh[0] *= self.au
        nh[1] *= self.av
        np.maximum(nh[2], 0, out=nh[2])
        return normalized(nh).astype(np.float32, copy=False)


class AnisotropicBeckmann(Anisotropic, Beckmann):
    """Beckmann of roughness α_u along local x and α_v along local y."""

    def D(self, m):
        c2 = m[2] * m[2]
        # D = exp(−tan²) / (π α_u α_v cos⁴θm),  tan² = (mx²/α_u² + my²/α_v²) / cos²θm
        d = self.slopes2(m)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            d /= c2
            np.exp(np.negative(d, out=d), out=d)
            den = c2 * (PI * self.au * self.av)
            den *= c2
            d /= den
        return keep(d, (m[2] > 0) & np.isfinite(d)).astype(np.float32, copy=False)

    def G1(self, v, m, vm=None):
        return beckmann_g1(self.projected2(v), v, m, vm, v[2] * v[2])   # α(φ)² sin²θv

    def sample(self, v, u1, u2):
        """m ~ D(m) cosθm: the slopes (α_u r cos φ, α_v r sin φ), r² = −ln(1 − u1)."""
        r = np.negative(u1)
        np.negative(np.log1p(r, out=r), out=r)
        np.sqrt(r, out=r)
        return slopes_normal(self.au * r, self.av * r, u2)


#: GGX of unit roughness: the stretched configuration of the anisotropic visible normals
UNIT_GGX = GGX(1.0)

DISTRIBUTIONS = {"ggx": GGX, "beckmann": Beckmann}
ANISOTROPIC = {"ggx": AnisotropicGGX, "beckmann": AnisotropicBeckmann}


def make_distribution(name: str, alpha: float, alpha_v: float | None = None) -> Distribution:
    """The distribution `name` of roughness α, or α_u = α and α_v when alpha_v is given."""
    if alpha_v is None:
        return DISTRIBUTIONS[name](alpha)
    return ANISOTROPIC[name](alpha, alpha_v)


class Rough:
    """What rough BSDFs whose roughness a texture may give share (roughconductor,
    roughdielectric, as in Mitsuba 3): the distribution of their constant α (or α_u, α_v),
    and a copy with α per path (with_numbers: the textured ones, looked up at the hits)."""
    texturable_numbers = ("alpha", "alpha_u", "alpha_v")

    def set_roughness(self, distribution, alpha, alpha_v=None):
        self.roughness = (distribution, alpha, alpha_v)
        self.dist = make_distribution(distribution, alpha, alpha_v)

    def with_numbers(self, numbers):
        """A copy whose α (alpha; alpha_v: α_v, then alpha is α_u) is given per path."""
        new = copy.copy(self)
        distribution, alpha, alpha_v = self.roughness
        new.dist = make_distribution(distribution, numbers.get("alpha", alpha),
                                     numbers.get("alpha_v", alpha_v))
        return new


def roughness(p: Plugin) -> dict:
    """The distribution and α of a rough BSDF's element: `distribution` (Mitsuba's default
    beckmann), `alpha` (default 0.1), or `alpha_u` and `alpha_v` (anisotropic unless
    equal: then `alpha_v` joins the arguments, and the BSDF needs the tangent frame). A
    texture may give any of them (then they differ unless it is the same texture)."""
    v, given = p.values, p.given
    if "alpha_u" in given or "alpha_v" in given:
        if "alpha" in given:
            fail(given["alpha"], "give either alpha or alpha_u/alpha_v, not both")
        if "alpha_u" not in given or "alpha_v" not in given:
            fail(p.node, "both alpha_u and alpha_v must be given (as in Mitsuba)")
        rough = {"distribution": v["distribution"] or "beckmann", "alpha": v["alpha_u"]}
        if v["alpha_u"] is not v["alpha_v"] and not _equal_numbers(v["alpha_u"], v["alpha_v"]):
            rough["alpha_v"] = v["alpha_v"]
        return rough
    alpha = 0.1 if v["alpha"] is None else v["alpha"]   # Mitsuba's default alpha
    return {"distribution": v["distribution"] or "beckmann", "alpha": alpha}


def _equal_numbers(a, b) -> bool:
    return isinstance(a, float) and isinstance(b, float) and a == b


def _must_be_true(v: bool) -> str | None:
    return None if v else "only true (Mitsuba's default: sample visible normals) is supported"


#: the roughness parameters of roughconductor and roughdielectric (α = 0: ALPHA_MIN)
ROUGH_PARAMS = {
    "distribution": P("string", None, None, ("ggx", "beckmann")),
    "alpha": P("float", None, in_range(0, 1)),
    "alpha_u": P("float", None, in_range(0, 1)),
    "alpha_v": P("float", None, in_range(0, 1)),
    "sample_visible": P("boolean", True, _must_be_true)}
