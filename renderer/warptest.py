"""The sampling lab (after Nori's warptest): routines whose samples the page shows, binned
and tested against their pdf by the χ² test of chi2.py.

`build_routines()` lists the lab's routines, each with its pdf and a wrong pdf (a "mistake")
that the test rejects; `run_routine` draws, bins and tests one of them, `run_light_selection`
tests a scene's choice of light. The server's endpoints (server/warptest.py) hold the page's
limits and its JSON.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .chi2 import Chi2Result, Domain, chi2_discrete, chi2_of_samples, draw, ggx_domain, uniforms
from .chi2 import cone_domain, hemisphere_domain, sphere_domain, triangle_domain
from . import rng
from .samplers import SAMPLERS, make_sampler
from .samplers.discrepancy import star_discrepancy

__all__ = ["Routine", "LabResult", "build_routines", "routine", "run_routine", "run_light_selection",
           "ROUTINE_NAMES", "LIGHT_SELECTION", "DEFAULT_N", "LAB_ALPHA", "PARAMETERS", "Parameter",
           "SAMPLERS", "SAMPLER_DIMS", "PointSet", "sampler_point_sets"]


# --------------------------------------------------------------------------------------------
# The lab's routines: sampler, pdf, a wrong pdf, the chart to bin on, a 2-D view of samples
# --------------------------------------------------------------------------------------------
@dataclass
class Routine:
    """One sampling routine of the lab.

    sample(*uniforms) -> samples; pdf / wrong_pdf(samples) -> density in the domain's
    measure; view(samples) -> (x, y) in [−1, 1]² for the scatter plot (directions: their
    projection onto the disk, (x, y) of ω; points of the triangle: their barycentrics)."""
    name: str
    title: str
    dims: int
    sample: Callable
    pdf: Callable
    wrong_pdf: Callable
    mistake: str
    domain: Domain
    bins: tuple
    view: Callable


def direction_view(w):
    w = np.asarray(w, np.float64)
    return w[0], w[1]


def triangle_view(b):
    return 2 * np.asarray(b[0], np.float64) - 1, 2 * np.asarray(b[1], np.float64) - 1


def constant(value):
    """A constant density, shaped like the samples' first coordinate."""
    return lambda s: np.full(np.shape(s[0]), value, np.float64)


#: the cone of the lab: θmax = arccos 0.7 (1 − cosθmax = 0.3)
CONE_OMC = 0.3
#: the GGX lobe of the lab: roughness α and the view direction's polar angle
GGX_ALPHA, GGX_THETA = 0.3, 60.0


@dataclass(frozen=True)
class Parameter:
    """A slider of the lab: a routine's parameter, its range and its default."""
    name: str
    label: str
    minimum: float
    maximum: float
    default: float

    def check(self, value: float) -> float:
        value = float(value)
        if not (np.isfinite(value) and self.minimum <= value <= self.maximum):
            raise ValueError(f"{self.name} must be between {self.minimum:g} and {self.maximum:g}, "
                             f"not {value:g}")
        return value


ALPHA = Parameter("alpha", "roughness α", 0.02, 1.0, GGX_ALPHA)
THETA_O = Parameter("theta_o", "view angle θo (°)", 0.0, 89.0, GGX_THETA)
#: the routines' parameters (the page's sliders): a BSDF's α a little above the GGX lobe's
#: least, where its bins still resolve the lobe
PARAMETERS = {
    "uniform_cone": (Parameter("cone", "cone angle θmax (°)", 1.0, 179.0,
                               float(np.degrees(np.arccos(1 - CONE_OMC)))),),
    "ggx_visible": (ALPHA, THETA_O),
    "roughplastic": (Parameter("alpha", "roughness α", 0.05, 1.0, GGX_ALPHA),
                     Parameter("theta_o", "view angle θo (°)", 0.0, 85.0, 45.0)),
    "roughdielectric": (Parameter("alpha", "roughness α", 0.05, 1.0, GGX_ALPHA),
                        Parameter("theta_o", "view angle θo (°)", 0.0, 85.0, 45.0)),
}


def view_direction(theta_deg: float) -> np.ndarray:
    """ωo at θo from the normal, in the x–z plane: (3, 1) float64."""
    t = np.radians(theta_deg)
    return np.array([[np.sin(t)], [0.0], [np.cos(t)]])


def ggx_routine(alpha: float = GGX_ALPHA, theta_o: float = GGX_THETA) -> Routine:
    from .bsdfs.microfacet import GGX
    g = GGX(alpha)
    v = view_direction(theta_o)

    def sample(u1, u2):
        return g.sample_visible(np.repeat(v.astype(np.float32), len(u1), axis=1), u1, u2)
    return Routine(
        "ggx_visible", f"GGX visible normals (α = {alpha:g}, θo = {theta_o:g}°)", 2, sample,
        lambda m: g.pdf_visible(v, m), lambda m: g.D(m) * np.maximum(m[2], 0),
        "all normals D(m) cosθm instead of the visible ones G1 (v·m) D / cosθv",
        ggx_domain(alpha), (16, 24), direction_view)


def bsdf_sampler(bsdf, v):
    """sample(u1, u2, u3) of a BSDF at ωo = v: the directions ωi and which are valid."""
    def sample(u1, u2, u3):
        s = bsdf.sample(np.repeat(v.astype(np.float32), len(u1), axis=1), u1, u2, u3)
        return s.wi, s.pdf > 0
    return sample


def bsdf_pdf(bsdf, v):
    return lambda wi: bsdf.pdf(np.repeat(v.astype(np.float32), wi.shape[1], axis=1),
                               np.asarray(wi, np.float32)).astype(np.float64)


def roughplastic_routine(alpha: float = GGX_ALPHA, theta_o: float = 45.0) -> Routine:
    """Mitsuba's roughplastic (GGX, IOR 1.49): a specular lobe chosen with the probability
    of its share of the light, else the cosine-weighted diffuse base; its pdf is the mix."""
    from .bsdfs.roughplastic import RoughPlastic
    b = RoughPlastic(alpha, np.full(3, 0.5, np.float32), np.ones(3, np.float32), 1.49, 1.000277,
                     False, "ggx")
    v = view_direction(theta_o)
    return Routine(
        "roughplastic", f"Rough plastic BSDF (GGX α = {alpha:g}, θo = {theta_o:g}°)", 3,
        bsdf_sampler(b, v), bsdf_pdf(b, v), lambda wi: np.maximum(np.asarray(wi[2], np.float64), 0) / np.pi,
        "cosθi/π, the diffuse base's pdf alone (the specular lobe forgotten)",
        hemisphere_domain(), (20, 40), direction_view)


def roughdielectric_routine(alpha: float = GGX_ALPHA, theta_o: float = 45.0) -> Routine:
    """Mitsuba's roughdielectric (glass, IOR 1.5, GGX): a visible normal, then reflection or
    refraction through it chosen by Fresnel; ωi over the whole sphere."""
    from .bsdfs.roughdielectric import RoughDielectric
    b = RoughDielectric(alpha, 1.5, 1.0, np.ones(3, np.float32), np.ones(3, np.float32), "ggx")
    v = view_direction(theta_o)
    return Routine(
        "roughdielectric", f"Rough glass BSDF (GGX α = {alpha:g}, θo = {theta_o:g}°, IOR 1.5)", 3,
        bsdf_sampler(b, v), bsdf_pdf(b, v), constant(1 / (4 * np.pi)),
        "the uniform sphere's 1/(4π) (the lobes ignored)",
        sphere_domain(), (20, 40), direction_view)


def latlong_domain(env) -> Domain:
    """Directions in the coordinates of an environment map's distribution (lights/envmap.py):
    (x, y) = (u − ½ texel, v) ∈ [0, 1)², so that bins of the map's cells hold a constant pdf.
    dω = 2π² sinθ dx dy, θ = πy."""
    def to(w):
        w = np.asarray(w, np.float64)
        ln = np.sqrt(w[0] ** 2 + w[1] ** 2 + w[2] ** 2)
        u, v, _ = env.to_uv(w / np.where(ln > 0, ln, 1))
        x, y = env.cell_uv(u, v)
        return x, y, np.isfinite(ln) & (ln > 0)

    def frm(x, y):
        u = x + 0.5 / env.width
        d, sin_t = env.from_uv(u - np.floor(u), y)
        return d, 2 * np.pi * np.pi * sin_t
    return Domain("lat-long map", ((0.0, 1.0), (0.0, 1.0)), to, frm, ("u", "v"))


def envmap_routine() -> Routine:
    """The environment map's 2-D distribution (lights/envmap.py) on a small procedural sky,
    32x16 texels: a gradient from the horizon to the zenith and a sun."""
    from .lights.envmap import EnvMapLight
    h, w = 16, 32
    theta = np.pi * np.arange(h)[:, None] / (h - 1)
    phi = 2 * np.pi * (np.arange(w)[None, :] + 0.5) / w
    sun = np.exp(-((theta - 0.9) ** 2 + (phi - 2.0) ** 2) / 0.05)
    sky = np.where(theta < np.pi / 2, 1.0 - 0.5 * np.cos(theta), 0.2) + 20 * sun
    env = EnvMapLight.from_image(np.repeat(sky[..., None], 3, axis=2), 1.0, np.eye(4), 1.0)
    return Routine(
        "envmap", "Environment map (a 32×16 sky with a sun)", 2,
        lambda u1, u2: env.sample_direction(u1, u2)[0], env.pdf_direction,
        constant(1 / (4 * np.pi)), "the uniform sphere's pdf 1/(4π) (the map's light ignored)",
        latlong_domain(env), (w, h - 1), direction_view)


def film_domain(radius: float) -> Domain:
    """Film offsets (x, y) from a pixel's centre, in pixels, within a filter's radius."""
    def to(p):
        x, y = np.asarray(p[0], np.float64), np.asarray(p[1], np.float64)
        return x, y, np.ones(x.shape, bool)

    def frm(x, y):
        return (x, y), np.ones_like(x)
    return Domain("film offsets", ((-radius, radius), (-radius, radius)), to, frm, ("x", "y"))


def filter_routine() -> Routine:
    """Mitsuba's default pixel filter (filters.py) as a film with sample_border draws its
    samples' offsets from a pixel's centre: the gaussian of stddev ½, tabulated as Mitsuba
    does, w(x) w(y) normalised over [−r, r]². (Without sample_border the film places samples
    uniformly in their pixel and splats them, which needs no sampling routine.)"""
    from .filters import GaussianFilter
    f = GaussianFilter(0.5)
    r = f.radius
    return Routine(
        "gaussian_filter", "Gaussian pixel filter (σ = 0.5), sampled over its whole support", 2,
        lambda u1, u2: (f.sample(u1), f.sample(u2)),
        lambda p: f.eval(p[0]) * f.eval(p[1]),
        constant(1 / (2 * r) ** 2), "a uniform pdf over the filter's square [−r, r]²",
        film_domain(r), (31, 31), lambda p: (np.asarray(p[0]) / r, np.asarray(p[1]) / r))


def build_routines(**values) -> dict:
    """The lab's routines, with the parameters `values` (name=value, of PARAMETERS; a
    routine's own defaults for those not given)."""
    from . import sampling as S
    cone = values.get("cone")
    omc = CONE_OMC if cone is None else float(1 - np.cos(np.radians(cone)))
    cos_max = 1 - omc
    rough = {k: values[k] for k in ("alpha", "theta_o") if values.get(k) is not None}
    routines = [
        Routine("uniform_hemisphere", "Uniform hemisphere", 2, S.square_to_uniform_hemisphere,
                S.pdf_uniform_hemisphere, S.pdf_cosine_hemisphere, "the cosine pdf cosθ/π",
                hemisphere_domain(), (10, 20), direction_view),
        Routine("cosine_hemisphere", "Cosine-weighted hemisphere", 2,
                S.square_to_cosine_hemisphere, S.pdf_cosine_hemisphere,
                S.pdf_uniform_hemisphere, "the uniform pdf 1/(2π)", hemisphere_domain(),
                (10, 20), direction_view),
        Routine("uniform_sphere", "Uniform sphere", 2, S.square_to_uniform_sphere,
                S.pdf_uniform_sphere, S.pdf_uniform_hemisphere,
                "the hemisphere's pdf 1/(2π) (the lower half forgotten)", sphere_domain(),
                (20, 20), direction_view),
        Routine("uniform_cone", f"Uniform cone (θmax = {np.degrees(np.arccos(cos_max)):.4g}°, cosθmax = {cos_max:.4g})", 2,
                lambda u1, u2: S.square_to_uniform_cone(u1, u2, omc),
                constant(S.pdf_uniform_cone(omc)),
                constant(1 / (np.pi * (1 - cos_max ** 2))),
                "1/(π sin²θmax): the flat disk's area instead of the cap's solid angle",
                cone_domain(omc), (10, 20), direction_view),
        Routine("uniform_triangle", "Uniform triangle (barycentrics)", 2,
                S.square_to_uniform_triangle, constant(2.0), constant(1.0),
                "1, the unit square's pdf (the fold forgotten)", triangle_domain(), (20, 20),
                triangle_view),
        ggx_routine(**rough),
        envmap_routine(),
        filter_routine(),
        roughplastic_routine(**rough),
        roughdielectric_routine(**rough),
    ]
    return {r.name: r for r in routines}


#: the routine names of the lab, plus the light selection of a scene (run_light_selection)
LIGHT_SELECTION = "light_selection"
ROUTINE_NAMES = ("uniform_hemisphere", "cosine_hemisphere", "uniform_sphere", "uniform_cone",
                 "uniform_triangle", "ggx_visible", "envmap", "gaussian_filter",
                 "roughplastic", "roughdielectric", LIGHT_SELECTION)
#: samples a lab run draws unless told otherwise
DEFAULT_N = 100_000
#: the lab's level: the right pdf should pass it, the mistake fail it
LAB_ALPHA = 1e-3


def routine(name: str, **values) -> Routine:
    """The lab's routine called `name` with its parameters `values` (a KeyError for an
    unknown one, a ValueError for a value outside its range; the light selection needs a
    scene: run_light_selection)."""
    own = {p.name: p for p in PARAMETERS.get(name, ())}
    for key, value in values.items():
        if key not in own:
            raise ValueError(f"the routine {name} has no parameter {key!r}"
                             + (f"; it has {', '.join(own)}" if own else ""))
        own[key].check(value)
    return build_routines(**values)[name]


@dataclass
class LabResult:
    """What the lab shows: the sample points, observed and expected counts on the bins, the
    test's verdict."""
    routine: str
    title: str
    n: int
    seed: int
    mistake: bool
    pdf_label: str
    result: Chi2Result
    points: np.ndarray = field(repr=False)              # (2, ≤ n) in [−1, 1]²
    notes: list = field(default_factory=list)
    #: the same samples as unit directions (3, ≤ n), for routines of directions (else None)
    directions: np.ndarray | None = field(default=None, repr=False)
    parameters: dict = field(default_factory=dict)


def run_routine(name: str, n: int = DEFAULT_N, seed: int = 1, mistake: bool = False,
                points: int | None = None, **values) -> LabResult:
    """Draw n samples of a routine (fixed seed; `values`: its parameters), bin them on its
    chart and test them against its pdf, or against its wrong pdf if `mistake`; the first
    `points` samples (None: all) are kept in the scatter plot's coordinates (and as
    directions on the sphere, for a routine of directions)."""
    r = routine(name, **values)
    samples, valid = draw(r.sample, n, r.dims, seed)
    pdf = r.wrong_pdf if mistake else r.pdf
    res = chi2_of_samples(samples, valid, lambda s: np.asarray(pdf(s), np.float64), r.domain,
                          bins=r.bins, alpha=LAB_ALPHA, name=r.title)
    x, y = r.view(samples)
    directions = None
    if r.view is direction_view:
        w = np.asarray(samples, np.float64)[:, np.asarray(valid, bool)][:, :points]    # the valid ones
        directions = w / np.maximum(np.linalg.norm(w, axis=0), 1e-30)
    chosen = {p.name: float(values.get(p.name, p.default)) for p in PARAMETERS.get(name, ())}
    notes = []
    if mistake and res.passed:
        notes.append("at these parameters the wrong pdf is too close to the right one for "
                     f"{n} samples to tell them apart")
    return LabResult(name, r.title, n, seed, mistake, r.mistake if mistake else "the routine's pdf",
                     res, np.stack((x[:points], y[:points])), notes, directions, chosen)


def run_light_selection(lights, n: int = DEFAULT_N, seed: int = 1, mistake: bool = False,
                        policy: str = "power", scene_name: str = "") -> LabResult:
    """The choice of light of LightSampler's policy (its select()) against the policy's own
    pmf(), or against the other policy's pmf if `mistake` (the power-based choice judged as
    if it were uniform, or the reverse): a discrete χ² over the lights. The table policies
    pick alike at every shading point; the context is one at the origin."""
    from .lights import LightContext, LightSampler
    ls = LightSampler(lights, policy)
    if ls.count == 0:
        raise ValueError("the scene has no lights")
    other = "uniform" if policy == "power" else "power"
    every = np.arange(ls.count)

    def pmf_of(sampler):
        return sampler.selection.pmf(every, LightContext(np.zeros((3, ls.count)), None, None, 0))
    own = pmf_of(ls)
    pmf = pmf_of(LightSampler(lights, other)) if mistake else own
    us = uniforms(n, 2, seed)
    picks, _ = ls.selection.select(LightContext(np.zeros((3, n)), None, None, 0), *us)
    res = chi2_discrete(picks, pmf, alpha=LAB_ALPHA,
                        name=f"light selection ({policy}) of {scene_name or 'the scene'}",
                        labels=("light", ""))
    notes = []
    if mistake and np.allclose(pmf, own):
        notes.append(f"in this scene the {other} pmf equals the {policy} one: the mistake "
                     "changes nothing")
    if ls.count == 1:
        notes.append("one light: it is always picked, there is nothing to test")
    return LabResult(LIGHT_SELECTION, f"Light selection ({policy}) of {scene_name or 'the scene'}",
                     n, seed, mistake, f"the {other} pmf" if mistake else f"the {policy} pmf",
                     res, np.zeros((2, 0)), notes)


# --------------------------------------------------------------------------------------------
# The samplers: where the passes of one pixel put the numbers of one dimension pair
# --------------------------------------------------------------------------------------------
#: the pairs of rng's table the lab offers: name -> (title, dimension)
SAMPLER_DIMS = {
    "pixel": ("the jitter inside the pixel", rng.PIXEL),
    "light_select": ("first bounce: which light", rng.bounce_dim(0, rng.LIGHT_SELECT)),
    "light_point": ("first bounce: the point on the light", rng.bounce_dim(0, rng.LIGHT_POINT)),
    "bsdf_dir": ("first bounce: the BSDF direction", rng.bounce_dim(0, rng.BSDF_DIR)),
    "lobe_rr": ("first bounce: the lobe and Russian roulette", rng.bounce_dim(0, rng.BSDF_LOBE_RR)),
    "bsdf_dir_3": ("fourth bounce: the BSDF direction", rng.bounce_dim(3, rng.BSDF_DIR)),
}


@dataclass
class PointSet:
    """The first n passes of one pixel in one pair, by one sampler: points (n, 2) in [0, 1)²,
    their star discrepancy, and the grid of 2^⌊m/2⌋ × 2^⌈m/2⌉ cells (2^m ≤ n) with how
    many of its cells no point falls in."""
    sampler: str
    points: np.ndarray
    discrepancy: float
    grid: tuple
    empty_cells: int


def sampler_point_sets(n: int, seed: int = 0, pixel: int = 0, dim: str = "pixel") -> list[PointSet]:
    """What each sampler gives the first n passes of pixel `pixel` in pair `dim`."""
    if dim not in SAMPLER_DIMS:
        raise ValueError(f"unknown dimension {dim!r}; one of {', '.join(SAMPLER_DIMS)}")
    m = max(0, int(np.log2(n)))
    gx, gy = 1 << (m // 2), 1 << (m - m // 2)
    out = []
    for name in SAMPLERS:
        u = make_sampler(name).samples(seed, np.arange(n), np.full(n, pixel), pixel + 1)
        pts = np.stack(u.uniform2(None, SAMPLER_DIMS[dim][1]), axis=1).astype(np.float64)
        cell = np.minimum((pts[:, 0] * gx).astype(int), gx - 1) * gy + np.minimum((pts[:, 1] * gy).astype(int), gy - 1)
        empty = gx * gy - len(np.unique(cell))
        out.append(PointSet(name, pts, star_discrepancy(pts), (gx, gy), int(empty)))
    return out
