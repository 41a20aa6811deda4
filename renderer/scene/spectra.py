"""<spectrum> values in RGB, as Mitsuba 3's RGB variants read them.

Every spectrum becomes one linear-sRGB triple when the scene is loaded:

  a constant  <spectrum value="v">: the gray v, except in an emitter, where it is a flat
              (equal-energy) spectrum: the sRGB of XYZ = (v, v, v), v·(1.2048, 0.9483, 0.9089)
  a list      <spectrum value="λ1:v1, λ2:v2, ...">, or a file of "λ v" lines (.spd): the
              piecewise-linear spectrum v(λ), zero outside [λ1, λn], integrated against the
              CIE 1931 2° colour matching functions over 360–830 nm at 1,000 wavelengths,
                  XYZ = Σ_i cmf(λ_i) v(λ_i) [D65(λ_i)] Δλ / Σ_i ȳ(λ_i) Δλ,
              then XYZ → linear sRGB. A reflectance (anything outside an emitter) is seen
              under D65, so that a flat reflectance stays gray, and is clamped to [0, 1] when
              its parameter is bounded; an emitter's spectrum is integrated as it is, clamped
              at 0 only (Mitsuba's spectrum_list_to_srgb, bounded or not, with D65 or not)
  d65         <spectrum type="d65">, an optional `scale`: the sRGB white (1, 1, 1)·scale
  uniform     <spectrum type="uniform"> with `value`: the gray value
  blackbody   <spectrum type="blackbody"> with `temperature` (K): Planck's spectral radiance
              in W m⁻² sr⁻¹ nm⁻¹, integrated as an emitter's list (Mitsuba's RGB variants
              refuse it at render time; this is what its spectral variants converge to)

The tables are the published CIE data at 5 nm, 360–830 nm: the CIE 1931 2° standard
observer (CIE 018:2019, ISO/CIE 11664-1) and the relative spectral power of illuminant D65
(ISO/CIE 11664-2), both linearly interpolated between their entries, as Mitsuba does.
"""
from __future__ import annotations

import math

import numpy as np

CIE_MIN, CIE_MAX, CIE_STEP = 360.0, 830.0, 5.0
#: how many wavelengths spectrum lists are integrated at (Mitsuba's spectrum_list_to_srgb)
STEPS = 1000

#: the CIE 1931 2° colour matching functions x̄, ȳ, z̄ at 360, 365, ..., 830 nm
CMF = np.array([
    [
        0.0001299, 0.0002321, 0.0004149, 0.0007416, 0.001368, 0.002236,
        0.004243, 0.00765, 0.01431, 0.02319, 0.04351, 0.07763,
        0.13438, 0.21477, 0.2839, 0.3285, 0.34828, 0.34806,
        0.3362, 0.3187, 0.2908, 0.2511, 0.19536, 0.1421,
        0.09564, 0.05795001, 0.03201, 0.0147, 0.0049, 0.0024,
        0.0093, 0.0291, 0.06327, 0.1096, 0.1655, 0.2257499,
        0.2904, 0.3597, 0.4334499, 0.5120501, 0.5945, 0.6784,
        0.7621, 0.8425, 0.9163, 0.9786, 1.0263, 1.0567,
        1.0622, 1.0456, 1.0026, 0.9384, 0.8544499, 0.7514,
        0.6424, 0.5419, 0.4479, 0.3608, 0.2835, 0.2187,
        0.1649, 0.1212, 0.0874, 0.0636, 0.04677, 0.0329,
        0.0227, 0.01584, 0.01135916, 0.008110916, 0.005790346, 0.004109457,
        0.002899327, 0.00204919, 0.001439971, 0.0009999493, 0.0006900786, 0.0004760213,
        0.0003323011, 0.0002348261, 0.0001661505, 0.000117413, 8.307527e-05, 5.870652e-05,
        4.150994e-05, 2.935326e-05, 2.067383e-05, 1.455977e-05, 1.025398e-05, 7.221456e-06,
        5.085868e-06, 3.581652e-06, 2.522525e-06, 1.776509e-06, 1.251141e-06,
    ], [
        3.917e-06, 6.965e-06, 1.239e-05, 2.202e-05, 3.9e-05, 6.4e-05,
        0.00012, 0.000217, 0.000396, 0.00064, 0.00121, 0.00218,
        0.004, 0.0073, 0.0116, 0.01684, 0.023, 0.0298,
        0.038, 0.048, 0.06, 0.0739, 0.09098, 0.1126,
        0.13902, 0.1693, 0.20802, 0.2586, 0.323, 0.4073,
        0.503, 0.6082, 0.71, 0.7932, 0.862, 0.9148501,
        0.954, 0.9803, 0.9949501, 1, 0.995, 0.9786,
        0.952, 0.9154, 0.87, 0.8163, 0.757, 0.6949,
        0.631, 0.5668, 0.503, 0.4412, 0.381, 0.321,
        0.265, 0.217, 0.175, 0.1382, 0.107, 0.0816,
        0.061, 0.04458, 0.032, 0.0232, 0.017, 0.01192,
        0.00821, 0.005723, 0.004102, 0.002929, 0.002091, 0.001484,
        0.001047, 0.00074, 0.00052, 0.0003611, 0.0002492, 0.0001719,
        0.00012, 8.48e-05, 6e-05, 4.24e-05, 3e-05, 2.12e-05,
        1.499e-05, 1.06e-05, 7.4657e-06, 5.2578e-06, 3.7029e-06, 2.6078e-06,
        1.8366e-06, 1.2934e-06, 9.1093e-07, 6.4153e-07, 4.5181e-07,
    ], [
        0.0006061, 0.001086, 0.001946, 0.003486, 0.006450001, 0.01054999,
        0.02005001, 0.03621, 0.06785001, 0.1102, 0.2074, 0.3713,
        0.6456, 1.03905, 1.3856, 1.62296, 1.74706, 1.7826,
        1.77211, 1.7441, 1.6692, 1.5281, 1.28764, 1.0419,
        0.8129501, 0.6162, 0.46518, 0.3533, 0.272, 0.2123,
        0.1582, 0.1117, 0.07824999, 0.05725001, 0.04216, 0.02984,
        0.0203, 0.0134, 0.008749999, 0.005749999, 0.0039, 0.002749999,
        0.0021, 0.0018, 0.001650001, 0.0014, 0.0011, 0.001,
        0.0008, 0.0006, 0.00034, 0.00024, 0.00019, 0.0001,
        4.999999e-05, 3e-05, 2e-05, 1e-05, -1.905824e-21, 0,
        0, 0, 0, 0, 0, 0,
        0, 0, 0, 0, 0, 0,
        0, 0, 0, 0, 0, 0,
        0, 0, 0, 0, 0, 0,
        0, 0, 0, 0, 0, 0,
        0, 0, 0, 0, 0,
    ]])

#: CIE illuminant D65, relative spectral power at 360, 365, ..., 830 nm
D65 = np.array([
    46.6383, 49.3637, 52.0891, 51.0323, 49.9755, 52.3118,
    54.6482, 68.7015, 82.7549, 87.1204, 91.486, 92.4589,
    93.4318, 90.057, 86.6823, 95.7736, 104.865, 110.936,
    117.008, 117.41, 117.812, 116.336, 114.861, 115.392,
    115.923, 112.367, 108.811, 109.082, 109.354, 108.578,
    107.802, 106.296, 104.79, 106.239, 107.689, 106.047,
    104.405, 104.225, 104.046, 102.023, 100, 98.1671,
    96.3342, 96.0611, 95.788, 92.2368, 88.6856, 89.3459,
    90.0062, 89.8026, 89.5991, 88.6489, 87.6987, 85.4936,
    83.2886, 83.4939, 83.6992, 81.863, 80.0268, 80.1207,
    80.2146, 81.2462, 82.2778, 80.281, 78.2842, 74.0027,
    69.7213, 70.6652, 71.6091, 72.979, 74.349, 67.9765,
    61.604, 65.7448, 69.8856, 72.4863, 75.087, 69.3398,
    63.5927, 55.0054, 46.4182, 56.6118, 66.8054, 65.0941,
    63.3828, 63.8434, 64.304, 61.8779, 59.4519, 55.7054,
    51.959, 54.6998, 57.4406, 58.8765, 60.3125,
])
#: the factor Mitsuba scales D65 by (MI_CIE_D65_NORMALIZATION = 1 / 98.9974...): a unit
#: reflectance under it has Y = 0.99889 in the 1,000-wavelength sum, not exactly 1
D65_NORMALIZATION = 0.010101273599490354

#: CIE XYZ → linear sRGB (IEC 61966-2-1 primaries, D65 white), as Mitsuba's xyz_to_srgb
XYZ_TO_SRGB = np.array([[3.240479, -1.537150, -0.498535],
                        [-0.969256, 1.875991, 0.041556],
                        [0.055648, -0.204043, 1.057311]])

#: the wavelengths of the sums, and Δλ
WAVELENGTHS = CIE_MIN + np.arange(STEPS) / (STEPS - 1) * (CIE_MAX - CIE_MIN)
DELTA = (CIE_MAX - CIE_MIN) / STEPS

_TABLE_W = CIE_MIN + CIE_STEP * np.arange(CMF.shape[1])


def cmf(wavelengths) -> np.ndarray:
    """(3, n) x̄, ȳ, z̄ at the wavelengths (nm), linear between the 5 nm entries, 0 outside."""
    w = np.asarray(wavelengths, np.float64)
    return np.stack([np.interp(w, _TABLE_W, row, left=0.0, right=0.0) for row in CMF])


def d65(wavelengths) -> np.ndarray:
    """D65 at the wavelengths, normalised as Mitsuba's cie_d65."""
    w = np.asarray(wavelengths, np.float64)
    return np.interp(w, _TABLE_W, D65, left=0.0, right=0.0) * D65_NORMALIZATION


#: Σ ȳ Δλ over the sums' wavelengths (106.75; Mitsuba's MI_CIE_Y_NORMALIZATION is its inverse)
Y_INTEGRAL = float(cmf(WAVELENGTHS)[1].sum() * DELTA)


def xyz_to_srgb(xyz) -> np.ndarray:
    return XYZ_TO_SRGB @ np.asarray(xyz, np.float64)


def list_to_srgb(wavelengths, values, reflectance: bool, bounded: bool) -> np.ndarray:
    """The linear sRGB of the piecewise-linear spectrum through (wavelengths, values), which
    must increase: a reflectance is weighted by D65 (and clamped to [0, 1] if `bounded`),
    an emitter's spectrum is not; negative results are clamped to 0."""
    w0 = np.asarray(wavelengths, np.float64)
    v0 = np.asarray(values, np.float64)
    w = WAVELENGTHS[(WAVELENGTHS >= w0[0]) & (WAVELENGTHS <= w0[-1])]
    v = np.interp(w, w0, v0)
    if reflectance:
        v = v * d65(w)
    rgb = xyz_to_srgb(cmf(w) @ v * DELTA / Y_INTEGRAL)
    return np.clip(rgb, 0.0, 1.0) if bounded else np.maximum(rgb, 0.0)


def flat_emitter(value: float) -> np.ndarray:
    """An emitter's constant spectrum v: equal energy, XYZ = (v, v, v)."""
    return xyz_to_srgb(np.full(3, float(value)))


# Planck's law, with Mitsuba's constants (src/spectra/blackbody.cpp)
_C, _H, _K = 2.99792458e8, 6.62607004e-34, 1.38064852e-23


def planck(wavelengths, temperature: float) -> np.ndarray:
    """Black body spectral radiance at the wavelengths (nm), W m⁻² sr⁻¹ nm⁻¹."""
    lam = np.asarray(wavelengths, np.float64) * 1e-9
    with np.errstate(over="ignore"):
        return 1e-9 * 2 * _H * _C * _C / (lam ** 5 * np.expm1(_H * _C / (_K * lam * temperature)))


def blackbody(temperature: float) -> np.ndarray:
    """The linear sRGB of a black body's radiance (an emitter's spectrum)."""
    if not (math.isfinite(temperature) and temperature > 0):
        raise ValueError("temperature must be positive")
    return list_to_srgb(WAVELENGTHS, planck(WAVELENGTHS, temperature), False, False)
