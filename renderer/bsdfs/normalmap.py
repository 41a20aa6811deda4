"""Normal and bump maps (Mitsuba's normalmap and bumpmap): the nested BSDF shades in a frame
turned to a perturbed normal n, given per hit by a texture, in the local shading frame
(x = s along dp/du, y = t, z = the shading normal: Mitsuba's frame, vec.tangent_frame).

  normalmap   n = 2 c − 1, c the texture's colour (raw: the image's numbers)
  bumpmap     the height h = scale · the texture's luminance moves the surface along the
              shading normal ns: dp/du' = dp/du + (∂h/∂u − ns·dp/du) ns, likewise dp/dv',
              n ∝ dp/du' × dp/dv' (turned to the geometric normal's side), in the frame

Both then, as Mitsuba 3 (its perturbed BSDF, per hit and per direction):
  - flip_invalid_normals: where wo sees the back of n (cosθo · wo·n ≤ 0), n → (−nx, −ny, nz);
  - the frame (s', t', n): s' = x made orthogonal to n (Gram-Schmidt), t' = n × s';
  - the nested BSDF's f·cosθ' and pdf of (wo', wi') in that frame, zero where wi and wi' lie
    on different sides (cosθi · cosθi' ≤ 0);
  - use_shadowing_function: f·cosθ times the shadowing of a microfacet surface whose slope
    matches n (Estevez et al. 2019, the bump terminator),
        G = 2 / (1 + √(1 + α² tan²θi)),  α² = min(tan²θn / 8, 1).
The pdf is the nested BSDF's in its frame (the rotation keeps solid angles), so a sample's
weight is its own times G.
"""
from __future__ import annotations

import copy

import numpy as np

from .. import vec
from ..scene.description import BSDFDesc
from ..scene.specs import REQUIRED, P, Plugin, Spec
from ..scene.xml import fail
from .base import BSDF, BSDFSample, make_bsdf, register

PERTURBED = {"use_shadowing_function": P("boolean", True),
             "flip_invalid_normals": P("boolean", True)}


def tan2(w):
    """tan²θ of directions (3, n) (of unit length or not)."""
    z2 = w[2] * w[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.maximum(w[0] * w[0] + w[1] * w[1], 0) / z2


def shadowing(n, wi):
    """The bump terminator's G = 2 / (1 + √(1 + α² tan²θi)), α² = min(tan²θn / 8, 1)."""
    a2 = np.minimum(0.125 * tan2(n), 1)
    with np.errstate(invalid="ignore", over="ignore"):
        g = 2 / (1 + np.sqrt(1 + a2 * tan2(wi)))
    return np.nan_to_num(g, nan=0.0).astype(np.float32, copy=False)


class Perturbed(BSDF):
    """The nested BSDF in a frame turned to per-hit normals (see the module's docstring);
    `normal` (3, n) float32, unnormalized, in the shading frame, set by at()."""
    perturbs_frame = True

    @classmethod
    def describe(cls, plugin: Plugin) -> BSDFDesc:
        bsdf = plugin.one("bsdf")
        if bsdf is None:
            fail(plugin.node, f"{cls.name} needs a nested <bsdf> (or <ref>) to shade with the "
                              f"perturbed normals")
        return BSDFDesc(type=cls.name, params=cls.from_params(plugin), source=plugin.source,
                        id=plugin.node.attrs.get("id"), nested=[bsdf])

    @classmethod
    def build(cls, params, nested, hemisphere):
        return cls(make_bsdf(nested[0], hemisphere), **params)

    def __init__(self, nested: BSDF, use_shadowing_function=True, flip_invalid_normals=True,
                 **params):
        self.nested = nested
        self.shadowing, self.flip = use_shadowing_function, flip_invalid_normals
        self.params = params
        self.is_delta = nested.is_delta
        self.needs_third_random = nested.needs_third_random
        self.normal = np.float32([[0], [0], [1]])

    textured = True

    def at(self, where):
        new = copy.copy(self)
        new.nested = self.nested.at(where)
        new.normal = self.perturbation(where).astype(np.float32, copy=False)
        return new

    def perturbation(self, where) -> np.ndarray:
        """(3, n) the unnormalized perturbed normal in the shading frame (s, t, ns)."""
        raise NotImplementedError

    def frame(self, wo):
        """The perturbed frame (s', t', n), each (3, n) in the shading frame, for the paths
        seen from wo."""
        n = np.broadcast_to(self.normal, wo.shape).astype(np.float64)
        if self.flip:                    # keep n on wo's side (Schüssler et al. 2017)
            back = wo[2] * vec.dot(wo, n) <= 0
            n = np.where(back, n * np.array([[-1.0], [-1.0], [1.0]]), n)
        ln = np.sqrt(vec.dot(n, n))
        good = (ln > 0) & np.isfinite(ln)
        n = np.where(good, n / np.where(good, ln, 1), np.array([[0.0], [0], [1]]))
        s = np.array([[1.0], [0], [0]]) - n * n[0]           # x − (x·n) n
        ls = np.sqrt(vec.dot(s, s))
        s = np.where(ls > 0, s / np.where(ls > 0, ls, 1), np.array([[0.0], [1], [0]]))
        return s, vec.cross(n, s), n

    def eval_pdf(self, wo, wi):
        s, t, n = self.frame(wo)
        wo_p = vec.to_local(wo.astype(np.float64), s, t, n).astype(np.float32)
        wi_p = vec.to_local(wi.astype(np.float64), s, t, n).astype(np.float32)
        f, p = self.nested.eval_pdf(wo_p, wi_p)
        ok = wi[2] * wi_p[2] > 0
        if self.shadowing:
            f = f * shadowing(n, wi)
        return (np.where(ok, f, 0).astype(np.float32, copy=False),
                np.where(ok, p, 0).astype(np.float32, copy=False))

    def sample(self, wo, u1, u2, u3):
        s, t, n = self.frame(wo)
        wo_p = vec.to_local(wo.astype(np.float64), s, t, n).astype(np.float32)
        bs = self.nested.sample(wo_p, u1, u2, u3)
        wi = vec.to_world(bs.wi.astype(np.float64), s, t, n).astype(np.float32)
        ok = (bs.wi[2] * wi[2] > 0) & (bs.weight.max(axis=0) > 0)
        weight = bs.weight * shadowing(n, wi) if self.shadowing else bs.weight
        return BSDFSample(wi, np.where(ok, weight, 0).astype(np.float32, copy=False),
                          np.where(ok, bs.pdf, 0).astype(np.float32, copy=False),
                          bs.delta, bs.eta)


@register("normalmap")
class NormalMap(Perturbed):
    params = Spec({"normalmap": P("color", REQUIRED), **PERTURBED}, nested={"bsdf": 1})
    texturable = ("normalmap",)

    def perturbation(self, where):
        texture = self.textures.get("normalmap")
        c = texture.at(where) if texture is not None else np.broadcast_to(
            np.asarray(self.params["normalmap"], np.float32).reshape(3, 1), (3,) + where.uv.shape[1:])
        return 2 * c - 1


@register("bumpmap")
class BumpMap(Perturbed):
    params = Spec({"scale": P("float", 1.0), **PERTURBED}, nested={"bsdf": 1, "texture": 1})
    needs_dpdv = True

    @classmethod
    def describe(cls, plugin: Plugin) -> BSDFDesc:
        height = plugin.one("texture")
        if height is None or height.kind != "bitmap":
            fail(plugin.node, "bumpmap needs one nested bitmap <texture> (any name): the height "
                              "field whose gradient turns the normals" +
                              (f", not a {height.kind} texture (it has no gradient)"
                               if height is not None else ""))
        desc = super().describe(plugin)
        desc.textures["height"] = height
        return desc

    def perturbation(self, where):
        grad = self.params["scale"] * self.textures["height"].grad_1(where)
        ns, dpdu, dpdv = where.ns, where.dpdu, where.dpdv
        du = dpdu + ns * (grad[0] - vec.dot(ns, dpdu))
        dv = dpdv + ns * (grad[1] - vec.dot(ns, dpdv))
        cr = vec.cross(du, dv)
        cr = np.where(vec.dot(where.ng, cr) < 0, -cr, cr)     # to the geometric normal's side
        return vec.to_local(cr, where.s, where.t, ns)
