"""Closed-form checks of the Fresnel terms (renderer/bsdfs/fresnel.py): the dielectric's
against Snell's law and the textbook formula, total internal reflection, the conductor's
against its reference and its k = 0 limit."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.bsdfs.fresnel import fresnel_conductor, fresnel_dielectric


def fresnel_dielectric_ref(cos_i, eta):
    """Unpolarised Fresnel reflectance in float64 from Snell's law (cos_i signed)."""
    cos_i = np.asarray(cos_i, np.float64)
    e = np.where(cos_i >= 0, eta, 1 / eta)
    ci = np.abs(cos_i)
    sin_t2 = (1 - ci * ci) / (e * e)
    ct = np.sqrt(np.maximum(0, 1 - sin_t2))
    rs = (ci - e * ct) / (ci + e * ct)
    rp = (e * ci - ct) / (e * ci + ct)
    return np.where(sin_t2 >= 1, 1.0, 0.5 * (rs * rs + rp * rp))


def fresnel_conductor_ref(cos_i, eta, k):
    """Unpolarised reflectance of a conductor with complex IOR η + ik (complex arithmetic)."""
    n = eta + 1j * k
    c = np.asarray(cos_i, np.complex128)
    ct = np.sqrt(n * n - (1 - c * c))                      # n cosθt
    rs = (c - ct) / (c + ct)
    rp = (n * n * c - ct) / (n * n * c + ct)
    return 0.5 * (np.abs(rs) ** 2 + np.abs(rp) ** 2)


@pytest.mark.parametrize("eta", [1.33, 1.5, 2.4])
def test_fresnel_dielectric_normal_incidence(eta):
    F, cos_t, eta_it, eta_ti = fresnel_dielectric(np.float32([1.0, -1.0]), np.float32(eta))
    np.testing.assert_allclose(F, ((eta - 1) / (eta + 1)) ** 2, rtol=1e-5)
    np.testing.assert_allclose(cos_t, [-1, 1], atol=1e-6)
    np.testing.assert_allclose(eta_it, [eta, 1 / eta], rtol=1e-6)
    np.testing.assert_allclose(eta_ti, [1 / eta, eta], rtol=1e-6)


@pytest.mark.parametrize("eta", [1.33, 1.5, 2.4])
def test_fresnel_dielectric_total_internal_reflection(eta):
    crit = np.sqrt(1 - 1 / eta ** 2)                      # cosθ at the critical angle (inside)
    cos_beyond = np.linspace(0.0, crit * 0.999, 50).astype(np.float32)
    F, cos_t, _, _ = fresnel_dielectric(-cos_beyond, np.float32(eta))
    assert np.all(F == 1)
    cos_within = np.linspace(crit * 1.01, 1.0, 50).astype(np.float32)
    F2, _, _, _ = fresnel_dielectric(-cos_within, np.float32(eta))
    assert np.all(F2 < 1)
    # from outside there is no total reflection (except at exact grazing)
    F3, _, _, _ = fresnel_dielectric(np.linspace(0.01, 1, 50).astype(np.float32), np.float32(eta))
    assert np.all(F3 < 1)


@pytest.mark.parametrize("eta", [1.33, 1.5, 2.4])
def test_fresnel_dielectric_against_reference(eta):
    c = np.linspace(-1, 1, 2001).astype(np.float32)
    F, cos_t, eta_it, _ = fresnel_dielectric(c, np.float32(eta))
    # float32 rounding: near the critical angle F' ∝ 1/cosθt, so the tolerance grows there
    ct_ref = np.sqrt(np.maximum(0, 1 - (1 - c.astype(np.float64) ** 2) / np.where(c >= 0, eta, 1 / eta) ** 2))
    tol = 2e-6 + 5e-7 / np.maximum(ct_ref, 1e-3)
    err = np.abs(F - fresnel_dielectric_ref(c, eta))
    assert np.all(err <= tol), (c[np.argmax(err - tol)], err.max())
    # Snell: sinθt = sinθi / η_it, and cosθt lies on the other side of the interface
    ok = F < 1
    sin_t = np.sqrt(np.maximum(0, 1 - cos_t.astype(np.float64) ** 2))
    sin_i = np.sqrt(1 - c.astype(np.float64) ** 2)
    np.testing.assert_allclose(sin_t[ok], sin_i[ok] / eta_it[ok], atol=2e-6)
    assert np.all(np.sign(cos_t[ok & (c != 0)]) == -np.sign(c[ok & (c != 0)]))
    # reciprocity: the reflectance is the same seen from either side of the same pair
    # (away from grazing, where the rounding of cosθt is amplified near the critical angle)
    pair = ok & (c > 0.1)
    inside = fresnel_dielectric(cos_t[pair], np.float32(eta))[0]
    np.testing.assert_allclose(inside, F[pair], atol=1e-5)


@pytest.mark.parametrize("eta", [1.2, 1.5, 3.0])
def test_fresnel_conductor_k0_is_dielectric(eta):
    c = np.linspace(0, 1, 1001).astype(np.float32)
    e = np.full((3, 1), eta, np.float32)
    Fc = fresnel_conductor(c, e, np.zeros((3, 1), np.float32))
    Fd = fresnel_dielectric(c, np.float32(eta))[0]
    np.testing.assert_allclose(Fc, np.broadcast_to(Fd, Fc.shape), atol=2e-6)


def test_fresnel_conductor_against_reference():
    c = np.linspace(0, 1, 1001)
    eta = np.array([0.2, 0.27, 1.1])          # gold-like, copper-like, a poor metal
    k = np.array([3.9, 2.8, 0.9])
    F = fresnel_conductor(c.astype(np.float32), eta.reshape(3, 1).astype(np.float32),
                          k.reshape(3, 1).astype(np.float32))
    for ch in range(3):
        np.testing.assert_allclose(F[ch], fresnel_conductor_ref(c, eta[ch], k[ch]), atol=2e-5)
    np.testing.assert_allclose(F[:, 0], 1.0, atol=1e-5)            # grazing: total reflection
    np.testing.assert_allclose(F[:, -1], ((eta - 1) ** 2 + k ** 2) / ((eta + 1) ** 2 + k ** 2), rtol=1e-5)
