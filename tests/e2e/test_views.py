"""Switching what a pane shows in a real Chromium: every view comes from the running render,
so the spp counter keeps rising; a view that does not apply says so; the FLIP heatmap."""
from __future__ import annotations

import numpy as np

from .test_page import canvas_pixels, open_viewer, pane, wait_pane

SPP_TEXT = "() => parseInt(document.querySelector('.pane .spp').textContent)"


def test_switching_show_keeps_the_spp_counter_rising(page, live_server):
    first = open_viewer(page, live_server)
    page.fill("#target-spp", "4096")
    page.dispatch_event("#target-spp", "change")
    gen = first["gen"]
    last = wait_pane(page, 0, f"r.gen === {gen} && r.spp > {first['spp']}")["spp"]
    for component in ("direct", "indirect", "emitted", "bounce", "strategy_light", "weight_bsdf", "total"):
        page.select_option("#component", component)
        buffer = {"bounce": "bounce1", "total": "mean", "weight_bsdf": "strategy_bsdf"}.get(component, component)
        page.wait_for_function(f"() => window.pathlab.rt.get(0).display.layers['{buffer}']")
        now = wait_pane(page, 0, f"r.spp > {last}")
        assert now["gen"] == gen, component             # the same render, not a new one
        assert page.evaluate(SPP_TEXT) >= last
        last = now["spp"]
    assert page.locator(".pane-note").first.inner_text() == ""
    assert not page.errors


def test_a_view_that_does_not_apply_says_so_in_the_pane(page, live_server):
    start = open_viewer(page, live_server)
    page.locator("#mis").uncheck()
    wait_pane(page, 0, f"r.gen > {start['gen']} && r.estimator === 'nee'")
    page.select_option("#component", "weight_light")
    note = page.locator(".pane-note").first
    note.wait_for(state="visible")
    assert "MIS weights" in note.inner_text() and "nee" in note.inner_text()
    page.select_option("#component", "strategy_light")
    note.wait_for(state="hidden")
    assert not page.errors


def test_flip_heatmap_against_the_reference(page, live_server):
    open_viewer(page, live_server)
    wait_pane(page, 0, "r.spp >= 2")
    colour = canvas_pixels(page)
    page.select_option("#heatmap", "flip")
    page.wait_for_function("() => window.pathlab.rt.get(0).shown && window.pathlab.rt.get(0).shown.mode === 'flip'")
    assert page.locator("#legend").is_visible()
    flip = pane(page)
    heat = canvas_pixels(page)
    assert np.abs(heat - colour).mean() > 5
    layer = page.evaluate("() => { const l = window.pathlab.rt.get(0).display.layers.flip;"
                          " return l && { w: l.width, spp: l.spp }; }")
    assert layer["w"] == 64 and layer["spp"] >= 1 and flip["gen"] == pane(page)["gen"]
    assert not page.errors
