"""What an instructor saves and compares, in a real Chromium at 1280 × 800: a pane's image as
PNG (with the exposure), its linear image and standard error as OpenEXR (from the server's
render), its error curve as CSV; panes compared as A − B and A / B in a diverging colour map;
the MIS weight views with their colour scale, the two weights adding to one; the views and
statistics that need a word of explanation say it."""
from __future__ import annotations

import csv
import io
import re

import numpy as np
from PIL import Image

from renderer import imageio
from server.scheduler import THREAD_PREFIX  # noqa: F401  (the hub's threads end with each test)

from .test_mistakes import SHOTS, screenshot
from .test_page import canvas_pixels, keys_to_page, open_viewer, wait_pane
from .test_screens import screen, shot_path  # noqa: F401  (a fixture)

SMALL = "?scale=4"
BACKGROUND = [18, 20, 23]     # display.js: the colour of no image
LAYER = """([i, name]) => { const l = window.pathlab.rt.get(i).display.layers[name];
    return l && { w: l.width, h: l.height, spp: l.spp, v: Array.from(window.pathlab_float(l)) }; }"""
FLOATS = """() => { window.pathlab_float = (l) => { if (!l.half) return l.pixels;
    const out = new Float32Array(l.pixels.length);
    for (let i = 0; i < out.length; i++) { const h = l.pixels[i], s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 31, f = h & 1023;
      out[i] = e === 0 ? s * f * 2 ** -24 : e === 31 ? NaN : s * (1 + f / 1024) * 2 ** (e - 15); }
    return out; }; }"""


def layer(page, i, name):
    page.evaluate(FLOATS)
    got = page.evaluate(LAYER, [i, name])
    return None if got is None else np.array(got["v"], np.float64).reshape(got["h"], got["w"], 3), got


def set_target(page, i, spp):
    page.locator(".pane-head").nth(i).click()
    page.fill("#target-spp", str(spp))
    page.dispatch_event("#target-spp", "change")


def test_save_the_image_the_linear_image_and_the_error_curve(screen, live_server, tmp_path):
    page = screen(1280, 800)
    open_viewer(page, live_server, SMALL)
    set_target(page, 0, 8)
    wait_pane(page, 0, "r.state === 'done' && r.spp === 8", timeout=60_000)
    mean, info = layer(page, 0, "mean")

    def saved(button, prefix=""):
        with page.expect_download() as dl:
            page.locator(button).click()
        path = tmp_path / (prefix + dl.value.suggested_filename)
        dl.value.save_as(path)
        return path

    png0 = saved("#save-png")
    assert png0.name == "cbox-A-mis-8spp.png"
    keys_to_page(page)
    page.keyboard.press("e")
    page.keyboard.press("e")                  # exposure +1: every value twice as bright
    png1 = saved("#save-png", "brighter-")
    a = np.asarray(Image.open(png0).convert("RGB"), np.float64)
    b = np.asarray(Image.open(png1).convert("RGB"), np.float64)
    assert a.shape == b.shape == (info["h"], info["w"], 3)       # the image's own resolution
    expect = imageio.tonemap(mean.astype(np.float32)).astype(np.float64)
    assert np.abs(a - expect).mean() < 1.0                        # the page's tonemap, as the engine's
    brighter = imageio.tonemap(mean.astype(np.float32), exposure=1.0).astype(np.float64)
    assert np.abs(b - brighter).mean() < 1.0 and b.mean() > a.mean() + 10
    # the linear image and its standard error, float32 from the render
    exr = saved("#save-exr")
    assert exr.name == "cbox-A-mis-8spp.exr"
    layers = imageio.read_exr(exr)
    assert set(layers) == {"RGB", "stderr"}
    assert layers["RGB"].shape == (info["h"], info["w"], 3)
    np.testing.assert_allclose(layers["RGB"], mean, rtol=2e-3, atol=1e-4)   # float16 on the wire
    assert (layers["stderr"] >= 0).all() and layers["stderr"].mean() > 0
    # the error curve, a row per point of the plot
    rows = list(csv.reader(io.StringIO(saved("#save-csv").read_text())))
    history = page.evaluate("() => window.pathlab.rt.get(0).history")
    assert rows[0] == ["spp", "seconds", "rel_stderr", "relmse_estimate", "relmse_vs_reference"]
    assert [int(r[0]) for r in rows[1:]] == [h[0] for h in history] and int(rows[-1][0]) == 8
    assert float(rows[-1][4]) == history[-1][4]
    assert not page.errors


def test_compare_panes_as_a_difference_and_a_ratio(screen, live_server, tmp_path):
    page = screen(1280, 800)
    open_viewer(page, live_server, SHOTS)
    page.select_option("#pane-count", "2")
    for i in (0, 1):
        set_target(page, i, 4)
    for i in (0, 1):
        wait_pane(page, i, "r.state === 'done'", timeout=60_000)
    middle = page.evaluate("async () => Array.from((await import('/static/colormaps.js')).DIVERGING.slice(381, 384))")
    # equal settings share one render: B − A is zero, B / A one, the map's dark middle everywhere
    for mode in ("diff", "ratio"):
        page.select_option("#compare", mode)
        page.wait_for_function(f"() => window.pathlab.rt.get(1).shown && window.pathlab.rt.get(1).shown.mode === '{mode}'")
        assert page.evaluate("() => window.pathlab.rt.get(0).shown.mode") == "color"    # A, the one compared with
        assert page.locator("#legend").is_visible() and "pane A" in page.locator("#legend-title").inner_text()
        px = canvas_pixels(page, 1)
        h, w = px.shape[:2]
        centre = px[h // 3: 2 * h // 3, w // 3: 2 * w // 3].reshape(-1, 3)
        alike = np.abs(centre - middle).max(-1) <= 2
        # a ratio of two zeros is no light in either: the background's colour there, and the
        # browser's scaling of the canvas blends the two colours where they meet
        lo, hi = np.minimum(middle, BACKGROUND) - 2, np.maximum(middle, BACKGROUND) + 2
        nothing = ((centre >= lo) & (centre <= hi)).all(-1)
        assert (alike | (nothing if mode == "ratio" else False)).all() and alike.mean() > 0.9, \
            (mode, alike.mean(), middle)
        assert page.locator(".pane-badge").nth(1).inner_text() == ("B − A" if mode == "diff" else "B / A")
    # another seed for B: now the ratio has both sides of the map, and the readout says so
    page.locator(".pane-head").nth(1).click()
    page.fill("#seed", "3")
    page.dispatch_event("#seed", "change")
    wait_pane(page, 1, "r.state === 'done'", timeout=60_000)
    page.wait_for_function("() => window.pathlab.rt.get(1).shown && window.pathlab.rt.get(1).shown.mode === 'ratio'")
    px = canvas_pixels(page, 1)
    spread = px[h // 3: 2 * h // 3, w // 3: 2 * w // 3].reshape(-1, 3)
    assert np.abs(spread - middle).max() > 40
    box = page.locator(".pane .canvas-wrap").nth(1).bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    assert re.search(r"B / A = [0-9.e+-]+", page.locator("#hover-info").inner_text())
    screenshot(page, shot_path(tmp_path, "compare"))
    page.select_option("#compare", "none")
    page.wait_for_function("() => window.pathlab.rt.get(1).shown.mode === 'color'")
    assert page.locator("#legend").is_hidden()
    assert not page.errors


def test_the_mis_weights_add_to_one_and_the_views_explain_themselves(screen, live_server, tmp_path):
    page = screen(1280, 800)
    open_viewer(page, live_server, SHOTS + "&scene=veach_mis")
    set_target(page, 0, 16)
    wait_pane(page, 0, "r.state === 'done'", timeout=60_000)
    page.select_option("#component", "weight_light")
    page.wait_for_function("() => window.pathlab.rt.get(0).shown && window.pathlab.rt.get(0).shown.mode === 'share'")
    assert page.locator("#legend").is_visible()
    assert "w_light + w_bsdf = 1" in page.locator("#legend-title").inner_text()
    light, _ = layer(page, 0, "strategy_light")
    bsdf, _ = layer(page, 0, "strategy_bsdf")
    lit = (light + bsdf).mean(-1) > 0
    w = light.mean(-1)[lit] / (light + bsdf).mean(-1)[lit]
    # Veach's insight on the plates: light samples carry some pixels, BSDF samples others
    assert (w > 0.9).mean() > 0.2 and (w < 0.1).mean() > 0.01, ((w > 0.9).mean(), (w < 0.1).mean())
    box = page.locator(".pane .canvas-wrap").first.bounding_box()
    read = []
    for fx, fy in ((0.5, 0.5), (0.75, 0.55), (0.3, 0.7), (0.5, 0.8)):
        page.mouse.move(box["x"] + fx * box["width"], box["y"] + fy * box["height"])
        m = re.search(r"w_light ([0-9.]+) \+ w_bsdf ([0-9.]+) = 1", page.locator("#hover-info").inner_text())
        if m:
            read.append(float(m[1]) + float(m[2]))
    assert read and all(abs(t - 1) < 2e-3 for t in read), read
    screenshot(page, shot_path(tmp_path, "mis-weights"))
    # DI on, MIS off: the BSDF-sample part is black, and the pane says why
    page.select_option("#component", "strategy_bsdf")
    page.locator("#mis").uncheck()
    wait_pane(page, 0, "r.estimator === 'nee'")
    note = page.locator(".pane-note").first
    note.wait_for(state="visible")
    assert "MIS off" in note.inner_text() and "black" in note.inner_text()
    # the relative σ of few samples is marked, and the mark explained beside the table
    page.select_option("#component", "total")
    set_target(page, 0, 4)
    page.wait_for_function("() => { const st = window.pathlab.rt.get(0).stats; return st && st.spp >= 2 && st.spp <= 4"
                           " && /\\*$/.test(document.querySelector('#stats td.relstderr').textContent)"
                           " && !document.querySelector('#stats-note').hidden; }")
    assert page.locator("#stats-note").is_visible() and "32" in page.locator("#stats-note").inner_text()
    set_target(page, 0, 64)
    page.wait_for_function("() => !/\\*$/.test(document.querySelector('#stats td.relstderr').textContent)"
                           " && document.querySelector('#stats-note').hidden", timeout=60_000)
    assert not page.errors
