"""The samplers in the page (Chromium): the Sampler select offers the renderer's samplers and
renders the one chosen; the preset puts independent, stratified and Sobol side by side with
direct illumination off and on; the error plot's legend prints each pane's fitted slope.

PATHLAB_SCREENSHOT=1 refreshes the lecture's screenshot, docs/screens-lecture-samplers.png."""
from __future__ import annotations

import os

import pytest

from renderer import Settings
from renderer.samplers import SAMPLERS

from .conftest import serve
from .test_mistakes import SHOTS, SETTINGS, screenshot
from .test_page import open_viewer, pane, wait_pane
from .test_screens import shot_path


#: the docs' screenshot at the preset's 256 spp, the test at 32
SHOT_SPP = 256 if os.environ.get("PATHLAB_SCREENSHOT") else 32


@pytest.fixture(scope="module")
def live_server():
    """The suite's test server, but holding the preset's six renders at once."""
    yield from serve(max_renders=8)


def test_the_sampler_select_renders_the_sampler_chosen(page, live_server):
    open_viewer(page, live_server)
    values = page.evaluate("() => [...document.querySelectorAll('#sampler option')].map((o) => o.value)")
    assert values == ["", *SAMPLERS]
    assert "ldsampler" in page.get_attribute("#sampler option[value='']", "title")
    assert page.evaluate(SETTINGS, 0)["sampler"] == Settings.options()["sampler"].default
    hints = set()
    # the title names a sampler other than the default (one pane: what differs from the defaults)
    for sampler, words in (("stratified", "stratified"), ("sobol", "Sobol"), ("independent", None)):
        before = pane(page, 0)
        page.select_option("#sampler", sampler)
        wait_pane(page, 0, f"r.gen > {before['gen']} && r.spp >= 1")
        assert page.evaluate(SETTINGS, 0)["sampler"] == sampler
        title = page.locator(".pane .desc").first.inner_text()
        assert (words in title) if words else not any(w in title for w in ("stratified", "Sobol", "sampler")), title
        hints.add(page.locator("#sampler-hint").inner_text())
    before = pane(page, 0)
    page.select_option("#sampler", index=0)                              # the scene's
    wait_pane(page, 0, f"r.gen > {before['gen']} && r.spp >= 1")
    assert page.evaluate(SETTINGS, 0)["sampler"] is None
    assert "the scene's sampler" in page.locator(".pane .desc").first.inner_text()
    hints.add(page.locator("#sampler-hint").inner_text())
    assert len(hints) == 4, hints                                          # each says what it does
    assert not page.errors, page.errors


def test_fit_slope_in_the_page(page, live_server):
    open_viewer(page, live_server)
    got = page.evaluate("""async () => { const { fitSlope } = await import('/static/plot.js');
        const line = (k) => [1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 64].map((n) => [n, 5 * n ** k]);
        return [fitSlope(line(-1)), fitSlope(line(-1.5)), fitSlope(line(-1).slice(0, 3)),
                fitSlope([[2, 1], [2.5, 0.8], [3, 0.6], [4, 0.5]])]; }""")
    assert got[0] == pytest.approx(-1) and got[1] == pytest.approx(-1.5)
    assert got[2] is None and got[3] is None            # too few points, less than a factor of 4


@pytest.mark.parametrize("scene", ["cbox"])
def test_the_samplers_preset_and_the_slopes(page, live_server, tmp_path, scene):
    open_viewer(page, live_server, SHOTS)
    page.select_option("#preset", f"samplers-{scene}")
    assert page.locator(".pane").count() == 6
    assert page.locator("#sync").input_value() == "spp"
    for i, (estimator, sampler) in enumerate((e, s) for e in ("bsdf", "nee") for s in SAMPLERS):
        page.wait_for_function("([i, s]) => { const r = window.pathlab.rt.get(i);"
                               " return r && r.info && r.info.settings.sampler === s; }", arg=[i, sampler])
        s = page.evaluate(SETTINGS, i)
        assert (s["estimator"], s["sampler"]) == (estimator, sampler)
    for i in range(6):
        wait_pane(page, i, f"r.spp >= {SHOT_SPP}", timeout=900_000)
    page.wait_for_function("() => document.querySelectorAll('.plot-legend .slope').length === 6")
    slopes = [float(t.replace("slope ", "").replace("−", "-"))
              for t in page.locator(".plot-legend .slope").all_inner_texts()]
    assert all(-2.5 < k < -0.5 for k in slopes), slopes
    screenshot(page, shot_path(tmp_path, "lecture-samplers"))
    assert not page.errors, page.errors
