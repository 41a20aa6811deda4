"""Fresnel reflectance of conductors (complex IOR η + ik) and dielectrics (real η), and
the XML parameters that give a conductor's η and k."""
from __future__ import annotations

import numpy as np

from ..scene.specs import NONNEG, UNIT, P, Plugin, gray
from ..scene.xml import fail
from .conductors import CONDUCTORS


def fresnel_conductor(cos_i, eta, k):
    """Unpolarised reflectance of a conductor for cosθi ≥ 0; eta, k are (3, 1) columns.
    The classic closed form with a² + b² = |η̂² − sin²θ| (η̂ = η + ik):
        t0 = η² − k² − sin²θ,  a² + b² = √(t0² + 4η²k²),  a = √((a² + b² + t0) / 2)
        Rs = (a² + b² + cos²θ − 2a cosθ) / (a² + b² + cos²θ + 2a cosθ)
        Rp = Rs (cos²θ (a² + b²) + sin⁴θ − 2a cosθ sin²θ) / (... + 2a cosθ sin²θ)
        F = (Rp + Rs) / 2.
    The (3, n) steps are computed in place in four arrays (the same operations in the same
    order as these formulas)."""
    c2 = np.minimum(cos_i * cos_i, 1)
    s2 = 1 - c2
    eta2, k2 = eta * eta, k * k
    t0 = eta2 - k2 - s2
    a2pb2 = t0 * t0
    a2pb2 += 4 * eta2 * k2
    np.sqrt(np.maximum(a2pb2, 0, out=a2pb2), out=a2pb2)
    a = np.add(a2pb2, t0, out=t0)                        # t0 is not needed any more
    a *= 0.5
    np.sqrt(np.maximum(a, 0, out=a), out=a)
    t2 = 2 * cos_i * a
    t1 = np.add(a2pb2, c2, out=a)                        # nor is a
    rs = t1 - t2
    rs /= np.maximum(np.add(t1, t2, out=t1), 1e-30, out=t1)
    t3 = np.multiply(a2pb2, c2, out=a2pb2)
    t3 += s2 * s2
    t4 = np.multiply(t2, s2, out=t2)
    rp = np.subtract(t3, t4, out=t1)
    rp *= rs
    rp /= np.maximum(np.add(t3, t4, out=t3), 1e-30, out=t3)
    rp += rs
    rp *= 0.5
    # rounding can take it a hair below 0 (η = 1, k = 0 at normal incidence)
    return np.clip(rp, 0, 1, out=rp).astype(np.float32, copy=False)


def fresnel_dielectric(cos_i, eta):
    """Reflectance F of a dielectric interface with relative IOR eta = η_int / η_ext, for
    signed cosθi (an array; negative: arriving from inside). Returns (F, cosθt signed like the
    transmitted direction, η_it = η_t/η_i, η_ti = 1/η_it). Total internal reflection: F = 1.
        cos²θt = 1 − η_ti² (1 − cos²θi)
        a_s = (|cosθi| − η_it cosθt) / (|cosθi| + η_it cosθt)
        a_p = (η_it |cosθi| − cosθt) / (η_it |cosθi| + cosθt),   F = (a_s² + a_p²) / 2"""
    outside = cos_i >= 0
    eta_it = np.where(outside, eta, 1 / eta).astype(np.float32, copy=False)
    eta_ti = (1 / eta_it).astype(np.float32, copy=False)
    cos_t2 = 1 - cos_i * cos_i
    cos_t2 *= eta_ti * eta_ti
    np.subtract(1, cos_t2, out=cos_t2)
    ci = np.abs(cos_i)
    ct = np.sqrt(np.maximum(cos_t2, 0))
    t = eta_it * ct
    a_s = ci - t
    a_s /= np.maximum(np.add(ci, t, out=t), 1e-30, out=t)
    t = eta_it * ci
    a_p = t - ct
    a_p /= np.maximum(np.add(t, ct, out=t), 1e-30, out=t)
    F = np.multiply(a_s, a_s, out=a_s)
    F += np.multiply(a_p, a_p, out=a_p)
    F *= 0.5
    np.copyto(F, 1, where=cos_t2 <= 0)
    cos_t = np.where(outside, -ct, ct).astype(np.float32, copy=False)
    return F.astype(np.float32, copy=False), cos_t, eta_it, eta_ti


def fresnel_diffuse_reflectance(eta: float) -> float:
    """The Fresnel reflectance averaged over the cosine-weighted hemisphere, 2∫F(μ)μ dμ, of
    an interface with relative IOR eta, by the fits Mitsuba 3 uses: Egan & Hilgeman (1973)
    for eta < 1, d'Eon & Irving (2011) otherwise."""
    if eta < 1:
        return -1.4399 * eta * eta + 0.7099 * eta + 0.6681 + 0.0636 / eta
    x = 1 / eta
    return 0.919317 + x * (-3.4793 + x * (6.75335 + x * (-7.80989 + x * (4.98554 - x * 1.36881))))


#: the Fresnel parameters of both conductors
FRESNEL_PARAMS = {"material": P("string"), "eta": P("color", None, NONNEG),
                  "k": P("color", None, NONNEG),
                  "specular_reflectance": P("color", gray(1), UNIT)}


def fresnel_params(p: Plugin) -> dict:
    """Mitsuba's conductor Fresnel parameters: with neither `eta`/`k` nor a material the
    material is "none" (eta 0, k 1: F = 1); given eta/k default to 0 / 1; a named
    material (Au, Ag, Al, Cu, Cr, ...) takes its RGB η and k from CONDUCTORS."""
    v, given = p.values, p.given
    material = v["material"]
    has_ior = "eta" in given or "k" in given
    if material is not None and material.strip().lower() != "none":
        if has_ior:
            fail(given["material"], "give either material or eta and k, not both (Mitsuba "
                                    "rejects this too)")
        name = material.strip()
        if name not in CONDUCTORS:
            fail(given["material"], f"unknown conductor material '{material}' (known: "
                                    f"{', '.join(CONDUCTORS)}, none)")
        eta, k = CONDUCTORS[name]
        return {"eta": np.array(eta, np.float64), "k": np.array(k, np.float64),
                "specular_reflectance": v["specular_reflectance"], "fresnel_none": False}
    eta = v["eta"] if v["eta"] is not None else gray(0)
    k = v["k"] if v["k"] is not None else gray(1)
    return {"eta": eta, "k": k, "specular_reflectance": v["specular_reflectance"],
            "fresnel_none": not has_ior}
