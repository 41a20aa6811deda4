"""<spectrum> in RGB (renderer/scene/spectra.py) against Mitsuba 3's own conversion: the same
scene loaded by both gives the same linear-sRGB triples for reflectances (under D65,
clamped), unbounded colours (a conductor's eta and k), emitters (no D65, a flat spectrum
an equal-energy white), spectrum files, and the d65 and uniform plugins; the CIE tables are
Mitsuba's at every wavelength; a black body is Mitsuba's conversion of Planck's law.
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer.errors import SceneError
from renderer.scene import spectra
from renderer.scene.loader import load_description

from test_include import scene, write

mi = pytest.importorskip("mitsuba")

RED = "400:0.04, 450:0.06, 500:0.058, 550:0.063, 580:0.099, 600:0.287, 650:0.65, 700:0.642"
LAMP = "400:0, 500:8, 600:15.6, 700:18.4"
BRIGHT = "380:0.2, 500:0.4, 600:0.9, 780:1.5"          # over 1 in red: clamped when bounded


@pytest.fixture(scope="module", autouse=True)
def rgb_variant():
    mi.set_variant("scalar_rgb")


def both(tmp_path, body):
    path = write(tmp_path / "s.xml", scene(body))
    write(tmp_path / "bright.spd", "# wavelength value\n380 0.2\n500 0.4\n\n600 0.9\n780 1.5\n")
    return load_description(path), mi.traverse(mi.load_file(str(path)))


def test_the_cie_tables_are_mitsubas():
    w = np.linspace(355, 835, 961)
    theirs = np.array([list(mi.cie1931_xyz(float(x))) for x in w]).T
    inside = (w >= 360) & (w <= 830)
    np.testing.assert_allclose(spectra.cmf(w)[:, inside], theirs[:, inside], rtol=1e-5, atol=1e-9)
    d = np.array([mi.cie_d65(float(x)) for x in w[inside]])
    np.testing.assert_allclose(spectra.d65(w[inside]), d, rtol=1e-6)
    assert spectra.Y_INTEGRAL == pytest.approx(1 / mi.MI_CIE_Y_NORMALIZATION, rel=1e-6)


@pytest.mark.parametrize("wavelengths, values", [
    ([400, 500, 600, 700], [0.04, 0.3, 0.5, 0.642]),
    ([300, 900], [1.0, 1.0]),
    ([362.5, 410.25, 777.7], [0.9, 0.1, 0.7]),
    ([500, 501], [3.0, 2.0]),
])
@pytest.mark.parametrize("reflectance, bounded", [(True, True), (True, False), (False, False)])
def test_list_conversion_is_mitsubas(wavelengths, values, reflectance, bounded):
    ours = spectra.list_to_srgb(wavelengths, values, reflectance=reflectance, bounded=bounded)
    theirs = np.array(mi.spectrum_list_to_srgb(wavelengths, values, bounded, reflectance))
    np.testing.assert_allclose(ours, theirs, rtol=2e-5, atol=1e-6)


def test_scenes_read_as_mitsuba_reads_them(tmp_path):
    ours, theirs = both(tmp_path, f"""
        <shape type="sphere" id="a"><bsdf type="diffuse">
            <spectrum name="reflectance" value="{RED}"/></bsdf>
            <emitter type="area"><spectrum name="radiance" value="{LAMP}"/></emitter></shape>
        <shape type="sphere" id="b"><bsdf type="conductor">
            <spectrum name="eta" value="{BRIGHT}"/><spectrum name="k" filename="bright.spd"/>
            <spectrum name="specular_reflectance" value="{BRIGHT}"/></bsdf>
            <emitter type="area"><spectrum name="radiance" value="2.5"/></emitter></shape>
        <shape type="sphere" id="c"><bsdf type="plastic">
            <spectrum name="diffuse_reflectance" filename="bright.spd"/></bsdf>
            <emitter type="area"><spectrum name="radiance" type="d65">
                <float name="scale" value="3"/></spectrum></emitter></shape>
        <shape type="sphere" id="d"><bsdf type="diffuse"><spectrum name="reflectance" value="0.3"/>
            </bsdf><emitter type="area"><spectrum name="radiance" type="uniform">
                <float name="value" value="4"/></spectrum></emitter></shape>
        <emitter type="point" id="p"><spectrum name="intensity" value="400:1, 700:2"/></emitter>
        <emitter type="constant" id="sky"><spectrum name="radiance" value="0.5"/></emitter>""")
    shapes = {s.id: s for s in ours.shapes}
    pairs = [(shapes["a"].bsdf.params["reflectance"], "a.bsdf.reflectance.value"),
             (shapes["a"].emitter.radiance, "a.emitter.radiance.value"),
             (shapes["b"].bsdf.params["eta"], "b.bsdf.eta.value"),
             (shapes["b"].bsdf.params["k"], "b.bsdf.k.value"),
             (shapes["b"].bsdf.params["specular_reflectance"], "b.bsdf.specular_reflectance.value"),
             (shapes["b"].emitter.radiance, "b.emitter.radiance.value"),
             (shapes["c"].bsdf.params["diffuse_reflectance"], "c.bsdf.diffuse_reflectance.value"),
             (shapes["d"].bsdf.params["reflectance"], "d.bsdf.reflectance.value"),
             (ours.emitters[0].intensity, "p.intensity.value"),
             (ours.emitters[1].radiance, "sky.radiance.value")]
    for value, key in pairs:
        np.testing.assert_allclose(value, np.broadcast_to(np.array(theirs[key]), 3), rtol=2e-5,
                                   err_msg=key)
    # the plugins whose value Mitsuba keeps as a texture of its own: white 3, gray 4
    np.testing.assert_allclose(shapes["c"].emitter.radiance, 3.0)
    np.testing.assert_allclose(shapes["d"].emitter.radiance, 4.0)


def test_a_black_body_is_mitsubas_conversion_of_plancks_law():
    w = spectra.WAVELENGTHS
    for t in (2700.0, 6500.0):
        theirs = np.array(mi.spectrum_list_to_srgb(w.tolist(), spectra.planck(w, t).tolist(),
                                                   False, False))
        np.testing.assert_allclose(spectra.blackbody(t), theirs, rtol=1e-4)
    warm, cool = spectra.blackbody(2700.0), spectra.blackbody(10000.0)
    assert warm[0] > warm[2] and cool[2] > cool[0]           # warm is red, hot is blue


@pytest.mark.parametrize("element, message", [
    ('<spectrum name="reflectance" value="400:0.5, 400:0.6"/>', "must increase"),
    ('<spectrum name="reflectance" value="400:0.5"/>', "at least two"),
    ('<spectrum name="reflectance" value="400-0.5, 500:1"/>', "is not wavelength:value"),
    ('<spectrum name="reflectance" value="400:x, 500:1"/>', "'x' is not a number"),
    ('<spectrum name="reflectance"/>', "either a value or a filename"),
    ('<spectrum name="reflectance" filename="none.spd"/>', "'none.spd' not found"),
    ('<spectrum name="reflectance" filename="bad.spd"/>', "bad.spd', line 2: '500 0.4 7'"),
    ('<spectrum name="reflectance" type="srgb"/>', "unsupported spectrum type 'srgb'"),
    ('<spectrum name="reflectance" type="blackbody"/>', "needs a positive"),
    ('<spectrum name="reflectance" type="d65"><float name="temperature" value="1"/></spectrum>',
     'takes only <float name="scale">'),
])
def test_bad_spectra(tmp_path, element, message):
    write(tmp_path / "bad.spd", "400 0.2\n500 0.4 7\n")
    path = write(tmp_path / "s.xml", scene(f'<shape type="sphere"><bsdf type="diffuse">{element}'
                                           f'</bsdf></shape>'))
    with pytest.raises(SceneError, match=message) as e:
        load_description(path)
    assert "s.xml:2" in str(e.value)
