"""MIS's split in the page (Chromium): the "light : BSDF samples" select offers the scene's
counts and the splits 1:0, 0:1, 1:1, 1:3, 3:1, 4:4, renders the split chosen and names it in
the pane's title, says what it does, and is MIS's alone (off without MIS, whose estimator then
takes one strategy at the scene's counts); the MIS weight readout names the split; the preset
puts 1:3, 1:1 and 3:1 side by side on the Veach plates with their error curves; the path
inspector lists every light and BSDF sample of a split with the weights of its point.

PATHLAB_SCREENSHOT=1 refreshes the lecture's screenshot, docs/screens-lecture-split.png."""
from __future__ import annotations

import os

import pytest

from .conftest import serve
from .test_mistakes import SHOTS, SETTINGS, history, screenshot
from .test_page import open_viewer, pane, wait_pane
from .test_screens import shot_path

#: the docs' screenshot at the preset's 256 spp, the test at 32
SHOT_SPP = 256 if os.environ.get("PATHLAB_SCREENSHOT") else 32


@pytest.fixture(scope="module")
def live_server():
    """The suite's test server, holding a preset's three renders and the one before."""
    yield from serve(max_renders=6)


def counts(page, i=0):
    s = page.evaluate(SETTINGS, i)
    return s["light_samples"], s["bsdf_samples"]


def test_the_split_select_renders_the_split_chosen(page, live_server):
    open_viewer(page, live_server, "?scale=4&scene=veach_mis")
    values = page.evaluate("() => [...document.querySelectorAll('#split option')].map((o) => o.value)")
    assert values == ["", "1:0", "0:1", "1:1", "1:3", "3:1", "4:4"]
    assert counts(page) == (None, None)                 # the scene's
    hints = set()
    for split, hint in (("1:3", "c_light = 1/4"), ("3:1", "c_light = 3/4"),
                        ("1:0", "light samples alone"), ("0:1", "BSDF samples alone")):
        before = pane(page, 0)
        page.select_option("#split", split)
        wait_pane(page, 0, f"r.gen > {before['gen']} && r.spp >= 1")
        assert counts(page) == tuple(map(int, split.split(":")))
        assert f"{split} light : BSDF samples" in page.locator(".pane .desc").first.inner_text()
        assert hint in page.locator("#split-hint").inner_text()
        hints.add(page.locator("#split-hint").inner_text())
    assert len(hints) == 4
    # the MIS weight view's readout names the split
    page.select_option("#split", "1:3")
    wait_pane(page, 0, "r.spp >= 2")
    page.select_option("#component", "weight_light")
    page.wait_for_function("() => window.pathlab.rt.get(0).shown && window.pathlab.rt.get(0).shown.mode === 'share'")
    box = page.locator(".pane canvas").first.bounding_box()
    page.mouse.move(box["x"] + box["width"] * 0.85, box["y"] + box["height"] * 0.6)
    page.wait_for_function("() => document.querySelector('#hover-info').textContent.includes('w_light')")
    assert "(split 1:3)" in page.locator("#hover-info").inner_text()
    assert "n_l : n_b" in page.locator("#legend-title").inner_text()
    page.select_option("#component", "total")
    # without MIS the select is off and the pane goes back to the scene's counts
    before = pane(page, 0)
    page.uncheck("#mis")
    wait_pane(page, 0, f"r.gen > {before['gen']} && r.spp >= 1")
    assert page.is_disabled("#split")
    assert counts(page) == (None, None)
    assert "needs MIS" in page.locator("#split-hint").inner_text()
    assert not page.errors, page.errors


def test_the_inspector_lists_every_sample_of_the_split(page, live_server):
    open_viewer(page, live_server, "?scale=4&scene=veach_mis")
    before = pane(page, 0)
    page.select_option("#split", "4:4")
    wait_pane(page, 0, f"r.gen > {before['gen']} && r.spp >= 1")
    box = page.locator(".pane .canvas-wrap").first.bounding_box()
    # a plate where it reflects the lights
    page.mouse.click(box["x"] + box["width"] * 0.47, box["y"] + box["height"] * 0.40)
    page.wait_for_selector("#inspector-body details.path")
    first = page.locator("#inspector-body details.path").first.locator("li.vertex").first
    text = first.inner_text()
    for k in range(1, 5):
        assert f"light {k}/4" in text and f"BSDF {k}/4" in text, text
    assert "the path goes on with it" in text
    weights = page.locator("#inspector-body .weights")
    assert weights.count() >= 8
    sums = page.evaluate("() => [...document.querySelectorAll('#inspector-body .weights')]"
                         ".map((e) => e.textContent.split('= ').pop())")
    assert all(abs(float(s) - 1) < 1e-3 for s in sums), sums
    assert "w_light" in text and "w_bsdf" in text
    assert page.locator(".pane svg line.light-line").count() >= 2
    assert not page.errors, page.errors


def test_the_split_preset_and_its_error_curves(page, live_server, tmp_path):
    open_viewer(page, live_server, SHOTS)
    page.select_option("#preset", "split")
    assert page.locator(".pane").count() == 3
    assert page.locator("#sync").input_value() == "spp"
    for i, split in enumerate(((1, 3), (1, 1), (3, 1))):
        page.wait_for_function("([i, l, b]) => { const r = window.pathlab.rt.get(i); return r && r.info"
                               " && r.info.settings.light_samples === l && r.info.settings.bsdf_samples === b; }",
                               arg=[i, *split])
        assert page.evaluate(SETTINGS, i)["estimator"] == "mis"
    titles = page.locator(".pane .desc").all_inner_texts()
    assert [t.split(" · ")[1] for t in titles] == ["1:3 light : BSDF samples", "1:1 light : BSDF samples",
                                                    "3:1 light : BSDF samples"], titles
    for i in range(3):
        wait_pane(page, i, f"r.spp >= {SHOT_SPP}", timeout=900_000)
    # each pane's error curve against the reference falls with the samples
    for i in range(3):
        points = [p for p in history(page, i) if p[4] is not None]
        assert len(points) >= 3 and points[-1][4] < points[0][4], points
    screenshot(page, shot_path(tmp_path, "lecture-split"))
    assert not page.errors, page.errors
