"""The viewer page in a real Chromium: it loads, streams, reacts to its controls and keys,
compares panes side by side, inspects paths, and its renders end when it goes away."""
from __future__ import annotations

import io
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from server.scheduler import THREAD_PREFIX

ROOT = Path(__file__).resolve().parents[2]
SMALL = "?scale=4"          # the scenes at a quarter of their size: 64 x 64 for the Cornell box

PANE_STATE = """(id) => {
  const r = window.pathlab.rt.get(id);
  if (!r || !r.display) return null;
  const l = r.display.layers[r.lastBuffer || "mean"];
  let hash = 0;
  if (l) for (let i = 0; i < l.pixels.length; i += 3) hash = (hash * 31 + l.pixels[i]) >>> 0;
  return { gen: r.gen, spp: l ? l.spp : 0, frames: r.frames, hash, state: r.stats && r.stats.state,
           estimator: r.info && r.info.settings.estimator, heuristic: r.info && r.info.settings.heuristic,
           error: r.error, kind: r.display.kind };
}"""


def pane(page, i=0):
    return page.evaluate(PANE_STATE, i)


def wait_pane(page, i=0, expr="true", timeout=30_000):
    """Wait until pane i has a frame and `expr` (JS, with r = the pane's state) holds."""
    page.wait_for_function(f"""() => {{
        const f = {PANE_STATE}; const r = f({i});
        return r && r.frames > 0 && r.spp > 0 && ({expr});
    }}""", timeout=timeout)
    return pane(page, i)


def canvas_pixels(page, i=0) -> np.ndarray:
    png = page.locator(".pane canvas").nth(i).screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), np.float64)


def keys_to_page(page):
    """Take the focus out of form fields, where the viewer's keys are left to the field."""
    page.evaluate("() => document.activeElement && document.activeElement.blur()")


def open_viewer(page, server, query=SMALL):
    page.goto(server.url + query)
    page.wait_for_function("() => window.pathlab && window.pathlab.state.welcome")
    return wait_pane(page)


def test_page_loads_and_spp_grows(page, live_server):
    first = open_viewer(page, live_server)
    assert page.title().startswith("PathLab")
    assert page.locator("#connection").inner_text() == "connected"
    later = wait_pane(page, 0, f"r.spp > {first['spp']} && r.gen === {first['gen']}")
    assert later["spp"] > first["spp"] and later["hash"] != first["hash"]
    # the statistics beside the image follow
    page.wait_for_function("() => /^[0-9]+\\/64$/.test(document.querySelector('#stats tbody td.spp').textContent)")
    page.wait_for_function("() => document.querySelector('#stats tbody td.relmse').textContent !== '–'")
    page.wait_for_function("() => document.querySelector('#stats tbody td.rate').textContent.endsWith('k')"
                           " || document.querySelector('#stats tbody td.rate').textContent.endsWith('M')")
    # every control is a labelled form control
    for cid in ("scene", "direct", "mis", "heuristic", "light-selection", "hemisphere", "max-depth", "rr",
                "target-spp", "exposure", "heatmap", "component", "sync", "pane-count", "preset"):
        assert page.locator(f"label[for='{cid}']").count() == 1, cid
    assert not page.errors


def test_direct_illumination_and_mis_toggles_change_the_stream(page, live_server):
    start = open_viewer(page, live_server)
    assert start["estimator"] == "mis"
    page.locator("#direct").uncheck()
    off = wait_pane(page, 0, f"r.gen > {start['gen']} && r.estimator === 'bsdf'")
    assert page.locator("#mis").is_disabled()
    assert "DI off" in page.locator(".pane .desc").first.inner_text()
    page.locator("#direct").check()
    page.locator("#mis").uncheck()
    nee = wait_pane(page, 0, f"r.gen > {off['gen']} && r.estimator === 'nee'")
    assert page.locator("#heuristic").is_disabled()
    page.locator("#mis").check()
    page.select_option("#heuristic", "power")
    # (the balance heuristic's render may come first: its frames at low spp are the start's)
    mis = wait_pane(page, 0, f"r.gen > {nee['gen']} && r.estimator === 'mis' && r.heuristic === 'power'")
    assert len({start["hash"], off["hash"], nee["hash"], mis["hash"]}) == 4
    assert not page.errors


def test_the_settings_form_is_built_from_the_welcome_messages_schema(page, live_server, monkeypatch):
    """The form's choices, ranges, defaults, mistakes and what each needs are those of the
    server's schema (server.protocol.settings_schema): a server that says otherwise gets
    another form (the heuristic by default power, max depth up to 8, no-offset only with MIS,
    another rule for no-cosine)."""
    import copy

    from server import protocol as P
    real = P.settings_schema()
    told = copy.deepcopy(real)
    told["options"]["heuristic"]["default"] = "power"
    told["options"]["max_depth"]["maximum"] = 8
    told["mistakes"]["no-offset"]["needs"] = {"estimator": ["mis"]}
    told["mistakes"]["no-cosine"]["rule"] = "The rule as this server tells it."
    monkeypatch.setattr(P, "settings_schema", lambda: copy.deepcopy(told))
    first = open_viewer(page, live_server)
    assert first["heuristic"] == "power" and page.locator("#heuristic").input_value() == "power"
    values = "(sel) => [...document.querySelectorAll(sel + ' option')].map((o) => o.value)"
    for name, sel in [("heuristic", "#heuristic"), ("light_selection", "#light-selection"),
                      ("hemisphere", "#hemisphere")]:
        assert page.evaluate(values, sel) == real["options"][name]["choices"]
    assert page.evaluate(values, "#mistake") == ["", *real["mistakes"]]
    assert page.locator("#mistake option[value='no-cosine']").get_attribute("title") == "The rule as this server tells it."
    field = {a: page.get_attribute("#max-depth", a) for a in ("min", "max", "title")}
    assert field["min"] == "-1" and field["max"] == "8" and "-1: unlimited" in field["title"]
    assert page.get_attribute("#seed", "max") == str(real["options"]["seed"]["maximum"])
    assert page.get_attribute("#bounce", "max") == str(real["max_bounces"] - 1)
    depth = "window.pathlab.rt.get(0).info.settings.max_depth"
    page.fill("#max-depth", "50")                         # held to the schema's range
    page.locator("#max-depth").dispatch_event("change")
    page.wait_for_function(f"() => {depth} === 8")
    page.fill("#max-depth", "0")                          # neither -1 (unlimited) nor ≥ 1
    page.locator("#max-depth").dispatch_event("change")
    page.wait_for_function(f"() => {depth} === 1")
    page.locator("#mis").uncheck()                        # the needs the server said
    disabled = "() => [...document.querySelectorAll('#mistake option')].filter((o) => o.disabled).map((o) => o.value)"
    page.wait_for_function(f"() => ({disabled})().includes('no-offset')")
    assert set(page.evaluate(disabled)) == {"no-mis-weights", "no-offset"}
    assert not page.errors


def test_exposure_changes_the_canvas(page, live_server):
    open_viewer(page, live_server)
    page.fill("#target-spp", "2")
    page.locator("#target-spp").dispatch_event("change")
    wait_pane(page, 0, "r.state === 'done'")
    base = canvas_pixels(page)
    assert base.std() > 5                       # an image, not a blank canvas
    keys_to_page(page)
    page.keyboard.press("e")
    page.keyboard.press("e")
    page.keyboard.press("e")
    assert page.locator("#exposure-value").inner_text() == "1.5"
    brighter = canvas_pixels(page)
    assert brighter.mean() > base.mean() + 10
    for _ in range(6):
        page.keyboard.press("Shift+E")
    assert page.locator("#exposure-value").inner_text() == "-1.5"
    darker = canvas_pixels(page)
    assert darker.mean() < base.mean() - 5
    # the slider does the same
    page.locator("#exposure").evaluate("(el) => { el.value = '0'; el.dispatchEvent(new Event('input')); }")
    assert abs(canvas_pixels(page).mean() - base.mean()) < 2


def test_keys_zoom_fit_reference_and_help(page, live_server):
    open_viewer(page, live_server)
    wait_pane(page, 0, "r.spp >= 2")
    zoom = page.evaluate("window.pathlab.state.view.zoom")
    keys_to_page(page)
    page.keyboard.press("+")
    assert page.evaluate("window.pathlab.state.view.zoom") > zoom * 1.2
    page.keyboard.press("-")
    page.keyboard.press("-")
    assert page.evaluate("window.pathlab.state.view.zoom") < zoom
    page.keyboard.press("f")
    assert abs(page.evaluate("window.pathlab.state.view.zoom") - zoom) < 1e-6
    # drag pans every pane together
    box = page.locator(".pane .canvas-wrap").first.bounding_box()
    cx = page.evaluate("window.pathlab.state.view.cx")
    page.mouse.move(box["x"] + 100, box["y"] + 100)
    page.mouse.down()
    page.mouse.move(box["x"] + 160, box["y"] + 120, steps=4)
    page.mouse.up()
    assert page.evaluate("window.pathlab.state.view.cx") < cx - 1
    page.keyboard.press("f")
    # holding Shift shows the reference (the Cornell box has one)
    page.wait_for_function("() => window.pathlab.rt.get(0).display.layers.reference")
    render = canvas_pixels(page)
    page.keyboard.down("Shift")
    page.wait_for_function("() => window.pathlab.state.display.showReference")
    assert page.locator(".pane-badge").first.inner_text() == "reference"
    reference = canvas_pixels(page)
    page.keyboard.up("Shift")
    assert np.abs(reference - render).mean() > 2
    # "?" lists the keys
    assert page.locator("#help").is_hidden()
    page.keyboard.press("?")
    assert page.locator("#help").is_visible()
    assert "exposure" in page.locator("#help").inner_text()
    page.keyboard.press("Escape")
    assert page.locator("#help").is_hidden()


def test_heatmap_and_step_through_buffers(page, live_server):
    open_viewer(page, live_server)
    wait_pane(page, 0, "r.spp >= 2")
    colour = canvas_pixels(page)
    page.select_option("#heatmap", "relerr")
    assert page.locator("#legend").is_visible()
    page.wait_for_function("() => window.pathlab.rt.get(0).shown.mode === 'relerr'")
    heat = canvas_pixels(page)
    assert np.abs(heat - colour).mean() > 5
    page.select_option("#heatmap", "stderr")
    page.wait_for_function("() => window.pathlab.rt.get(0).display.layers.stderr")
    page.select_option("#heatmap", "none")
    assert page.locator("#legend").is_hidden()
    # the direct-light part of the image, then one bounce at a time
    g = pane(page)["gen"]
    page.select_option("#component", "direct")
    page.wait_for_function(f"() => window.pathlab.rt.get(0).gen === {g} && window.pathlab.rt.get(0).display.layers.direct")
    assert page.locator(".pane-badge").first.inner_text().startswith("Ld")
    page.select_option("#component", "bounce")
    assert page.locator("#bounce").is_visible()
    page.wait_for_function("() => window.pathlab.rt.get(0).display.layers.bounce1")
    assert "direct light" in page.locator("#bounce-hint").inner_text()
    assert not page.errors


def test_side_by_side_presets(page, live_server, tmp_path):
    """Figure 16.1: direct illumination off (top) and on (bottom) at 1, 4 and 16 spp; the
    three panes of each row share one render. Saved as the README's screenshot."""
    open_viewer(page, live_server, "")
    page.select_option("#preset", "fig16.1")
    assert page.locator(".pane").count() == 6
    targets = [1, 4, 16, 1, 4, 16]
    for i, spp in enumerate(targets):
        # a hang guard, not a speed bound: all six are done in about 13 s on 2 cores
        st = wait_pane(page, i, f"r.state === 'done' && r.spp === {spp}", timeout=90_000)
        assert st["estimator"] == ("bsdf" if i < 3 else "nee")
    assert live_server.hub.watched() == 2
    top = [canvas_pixels(page, i) for i in range(6)]
    assert all(t.std() > 5 for t in top)
    # zoom and pan are shared by all panes
    keys_to_page(page)
    page.keyboard.press("+")
    widths = [page.locator(".pane canvas").nth(i).bounding_box()["width"] for i in range(6)]
    assert max(widths) - min(widths) < 0.1, widths          # the grid's columns, to a layout unit
    page.keyboard.press("f")
    page.wait_for_function("() => window.pathlab.state.view.fitted")
    page.mouse.move(0, 0)
    # the README's screenshot is refreshed on request only (PATHLAB_SCREENSHOT=1)
    shot = ROOT / "docs" / "screenshot.png" if os.environ.get("PATHLAB_SCREENSHOT") else tmp_path / "page.png"
    page.screenshot(path=str(shot))
    assert shot.stat().st_size > 10_000
    # figure 16.3: light, BSDF and MIS sampling on the Veach plates, advancing at equal spp
    page.select_option("#preset", "fig16.3")
    assert page.locator(".pane").count() == 3
    assert page.locator("#sync").input_value() == "spp"
    ests = [wait_pane(page, i, "r.spp >= 2", timeout=60_000)["estimator"] for i in range(3)]
    assert ests == ["nee", "bsdf", "mis"]
    assert not page.errors


def test_path_inspector_shows_paths(page, live_server):
    open_viewer(page, live_server)
    box = page.locator(".pane .canvas-wrap").first.bounding_box()
    page.mouse.click(box["x"] + box["width"] / 2, box["y"] + box["height"] * 0.7)
    page.wait_for_selector("#inspector-body details.path")
    assert page.locator("#inspector-body details.path").count() == 4
    text = page.locator("#inspector-body").inner_text()
    assert "path 1" in text and "#0" in text and "p_light" in text
    assert page.locator(".pane svg circle.vertex").count() >= 4
    assert page.locator(".pane svg polyline.path-line").count() >= 1
    assert not page.errors


def test_canvas_2d_fallback(page, live_server):
    st = open_viewer(page, live_server, SMALL + "&gl=0")
    assert st["kind"] == "canvas2d"
    wait_pane(page, 0, "r.spp >= 2")
    img = canvas_pixels(page)
    assert img.std() > 5
    keys_to_page(page)
    page.keyboard.press("e")
    page.keyboard.press("e")
    assert canvas_pixels(page).mean() > img.mean() + 5


def test_closing_the_page_stops_its_render(browser, live_server):
    context = browser.new_context()
    pg = context.new_page()
    pg.goto(live_server.url + SMALL)
    pg.fill("#target-spp", "65536")
    pg.locator("#target-spp").dispatch_event("change")
    wait_pane(pg, 0, "r.spp >= 3")
    assert live_server.hub.active() == 1
    assert any(t.name.startswith(THREAD_PREFIX) for t in threading.enumerate())
    context.close()
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline and (live_server.hub.active()
                                          or any(t.name.startswith(THREAD_PREFIX) for t in threading.enumerate())):
        time.sleep(0.05)
    assert live_server.hub.active() == 0
    assert not [t.name for t in threading.enumerate() if t.name.startswith(THREAD_PREFIX)]


def test_python_m_server_serves_the_page():
    """`python -m server` binds the loopback address and serves the page."""
    import socket
    import urllib.request
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = subprocess.Popen([sys.executable, "-m", "server", "--port", str(port)], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=2) as r:
                    assert r.status == 200 and "PathLab" in r.read().decode()
                break
            except OSError:
                if time.monotonic() > deadline or proc.poll() is not None:
                    raise AssertionError(f"server did not come up: {proc.stdout.read() if proc.poll() is not None else ''}")
                time.sleep(0.2)
    finally:
        proc.terminate()
        proc.wait(10)
