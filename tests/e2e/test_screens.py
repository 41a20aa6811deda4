"""The page on every screen of a lecture, in a real Chromium: the projector (presentation mode
at 1920 x 1080, type readable from the back of the room, the lecture stepped with the arrow
keys), a laptop (1280 x 800: the Veach plates, with the scene's parameters, the camera and
Compare on the first screen), a phone (390 x 844 with touch: the image first at full width, no
sideways scrolling, pinch, drag and tap, the sections folded below), and a class that follows
the instructor's page.

PATHLAB_SCREENSHOT=1 refreshes docs/screens-*.png."""
from __future__ import annotations

import io
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from PIL import Image

from .conftest import watched_page

from tests.e2e.test_page import keys_to_page, open_viewer, pane, wait_pane

ROOT = Path(__file__).resolve().parents[2]
LECTURE_STEP = "() => window.pathlab.screens.step()"


def shot_path(tmp_path, name):
    return ROOT / "docs" / f"screens-{name}.png" if os.environ.get("PATHLAB_SCREENSHOT") else tmp_path / f"{name}.png"


@pytest.fixture
def screen(browser, live_server):
    """A page of a given screen: screen(width, height, touch=False)."""
    contexts = []

    def make(width, height, touch=False):
        options = {"viewport": {"width": width, "height": height}}
        if touch:
            options.update(has_touch=True, is_mobile=True, device_scale_factor=2)
        ctx = browser.new_context(**options)
        contexts.append(ctx)
        return watched_page(ctx)

    yield make
    for ctx in contexts:
        ctx.close()
    deadline = time.monotonic() + 15
    while live_server.hub.active() and time.monotonic() < deadline:
        time.sleep(0.05)


def side_by_side(path, *pngs, height=720):
    """The screenshots of several pages in a row, each scaled to the same height."""
    images = [Image.open(io.BytesIO(png)).convert("RGB") for png in pngs]
    images = [im.resize((round(im.width * height / im.height), height), Image.LANCZOS) for im in images]
    out = Image.new("RGB", (sum(im.width for im in images) + 16 * (len(images) - 1), height), (60, 64, 72))
    x = 0
    for im in images:
        out.paste(im, (x, 0))
        x += im.width + 16
    out.save(path)


def font_px(page, selector):
    """The smallest computed font size of the visible elements that match."""
    return page.evaluate("""(sel) => Math.min(...[...document.querySelectorAll(sel)]
        .filter((e) => e.offsetParent !== null)
        .map((e) => parseFloat(getComputedStyle(e).fontSize)))""", selector)


def no_sideways_scrolling(page):
    return page.evaluate("() => document.scrollingElement.scrollWidth <= window.innerWidth")


def test_presentation_mode_is_readable_and_steps_through_the_lecture(screen, live_server, tmp_path):
    page = screen(1920, 1080)
    open_viewer(page, live_server, "?scale=2")
    keys_to_page(page)
    page.keyboard.press("p")
    assert page.evaluate("document.body.classList.contains('presenting')")
    assert page.locator(".controls").is_hidden() and page.locator(".topbar").is_hidden()
    assert "→ starts" in page.locator("#lecture-step").inner_text()
    # → starts the lecture: direct illumination off and on at 1, 4 and 16 spp
    page.keyboard.press("ArrowRight")
    page.wait_for_function(f"{LECTURE_STEP} === 0")
    assert page.locator("#lecture-step").inner_text().startswith("1 / ")
    assert page.locator(".pane").count() == 6
    for i, spp in enumerate([1, 4, 16, 1, 4, 16]):
        st = wait_pane(page, i, f"r.state === 'done' && r.spp === {spp}", timeout=90_000)     # a hang guard
        assert st["estimator"] == ("bsdf" if i < 3 else "nee")
    page.wait_for_function("() => document.querySelector('#stats tbody td.relmse').textContent !== '–'")
    # the panes fill the screen; titles, spp and the key statistics are large
    panes = page.locator("#panes").bounding_box()
    assert panes["width"] > 0.6 * 1920 and panes["height"] > 0.85 * 1080
    for sel in (".pane-head .name", ".pane-head .desc", ".pane-head .spp", "#stats td.spp",
                "#stats td.relstderr", "#stats td.relmse", "#stats th", ".plot-legend li", "#lecture-step"):
        assert font_px(page, sel) >= 24, sel
    assert float(page.locator("#plot").get_attribute("data-font")) >= 24
    assert no_sideways_scrolling(page)
    page.screenshot(path=str(shot_path(tmp_path, "presentation")))
    # → and ← step through the lecture; the panes follow the step
    page.keyboard.press("ArrowRight")
    page.wait_for_function(f"{LECTURE_STEP} === 1")
    assert page.locator(".pane").count() == 2
    assert page.evaluate("window.pathlab.state.sync") == "time"
    page.keyboard.press("ArrowRight")
    page.wait_for_function(f"{LECTURE_STEP} === 2")
    assert page.locator("#lecture-step").inner_text().startswith("3 / ")
    assert page.evaluate("window.pathlab.state.scene") == "veach_mis"
    assert [p["settings"]["estimator"] for p in page.evaluate("window.pathlab.state.panes")] == ["nee", "bsdf", "mis"]
    page.keyboard.press("ArrowLeft")
    page.wait_for_function(f"{LECTURE_STEP} === 1")
    assert page.evaluate("window.pathlab.state.scene") == "cbox"
    # P (or Esc) gives the controls back
    page.keyboard.press("p")
    assert page.locator(".controls").is_visible()
    assert font_px(page, ".pane-head .spp") < 24
    assert not page.errors


def in_view(page, selector, height):
    """Is the element shown, wholly within the first `height` px of the page?"""
    box = page.locator(selector).bounding_box()
    return box is not None and page.locator(selector).is_visible() and box["y"] >= -1 and box["y"] + box["height"] <= height + 1


def test_laptop_layout_and_the_r_and_n_keys(screen, live_server, tmp_path):
    page = screen(1280, 800)
    open_viewer(page, live_server, "?scale=2&scene=veach_mis")
    assert no_sideways_scrolling(page)
    for sel in (".controls", ".sidebar", "#present", "#class-link"):
        assert page.locator(sel).is_visible(), sel
    wait_pane(page, 0, "r.spp >= 4")
    keys_to_page(page)
    page.keyboard.press("n")         # normalise: the exposure that brings the image to white
    exposure = float(page.locator("#exposure-value").inner_text())
    assert exposure != 0
    page.keyboard.press("+")
    page.keyboard.press("r")         # reset: fitted, exposure 0
    assert page.locator("#exposure-value").inner_text() == "0.0"
    assert page.evaluate("window.pathlab.state.view.fitted")
    # the sections where they live: opening a scene under Scene and the plates' roughness
    # under Scene parameters on the first screen; below them the camera, and Compare under
    # Display, on the column's next screen (the picture shows that one)
    for sel in ("#open-scene", "#param-alpha0"):
        assert in_view(page, sel, 800), sel
    page.locator("#compare").evaluate("(e) => e.scrollIntoView({ block: 'end' })")
    for sel in ("#param-radius3", "#camera-mode", "#camera-reset", "#compare"):
        assert in_view(page, sel, 800), (sel, page.locator(sel).bounding_box(), page.locator(sel).is_visible())
    page.evaluate("""() => { const el = document.getElementById('param-alpha3'); el.value = 700;
        el.dispatchEvent(new Event('input', { bubbles: true })); el.dispatchEvent(new Event('change', { bubbles: true })); }""")
    page.evaluate("() => window.pathlab.camera.orbit(-60, 20, false)")
    wait_pane(page, 0, """(() => { const i = window.pathlab.rt.get(0).info;
        return i && i.look_at && i.parameters.alpha3 && i.width === 192; })() && r.spp >= 16""", timeout=90_000)
    assert not page.locator("#camera-reset").is_disabled()
    page.screenshot(path=str(shot_path(tmp_path, "laptop")))
    assert not page.errors


def test_phone_image_first_full_width_and_touch(screen, live_server, tmp_path):
    page = screen(390, 844, touch=True)
    first = open_viewer(page, live_server)
    assert page.evaluate("window.innerWidth") == 390
    assert no_sideways_scrolling(page)
    canvas = page.locator(".pane canvas").first.bounding_box()
    controls = page.locator(".controls").bounding_box()
    assert canvas["width"] >= 0.94 * 390
    assert canvas["y"] + canvas["height"] <= 844          # on the first screen
    assert controls["y"] >= canvas["y"] + canvas["height"]  # the controls after it
    # the sections fold: controls folded at first, statistics open; a tap opens one
    assert page.locator("#pane-settings").evaluate("(e) => e.classList.contains('folded')")
    assert page.locator("#direct").is_hidden()
    assert page.locator("#stats").is_visible()
    page.locator("#pane-settings > legend").tap()
    assert page.locator("#direct").is_visible()
    assert no_sideways_scrolling(page)
    # six panes still fit the width
    page.locator(".controls > fieldset > legend").first.tap()
    page.select_option("#pane-count", "6")
    page.wait_for_function("() => document.querySelectorAll('.pane').length === 6")
    assert no_sideways_scrolling(page)
    page.select_option("#pane-count", "1")
    page.wait_for_function("() => document.querySelectorAll('.pane').length === 1")
    wait_pane(page, 0, f"r.spp >= 2 && r.gen >= {first['gen']}")
    # pinch zooms (two fingers apart), a drag pans, a tap inspects a pixel
    zoom = page.evaluate("window.pathlab.state.view.zoom")
    box = page.locator(".pane .canvas-wrap").first.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.evaluate("""([x, y]) => {
        const wrap = document.querySelector('.pane .canvas-wrap');
        const ev = (type, id, px) => wrap.dispatchEvent(new PointerEvent(type, { pointerId: id, pointerType: 'touch',
            clientX: px, clientY: y, bubbles: true, button: type === 'pointermove' ? -1 : 0, isPrimary: id === 11 }));
        ev('pointerdown', 11, x - 20); ev('pointerdown', 12, x + 20);
        for (let d = 20; d <= 80; d += 10) { ev('pointermove', 11, x - d); ev('pointermove', 12, x + d); }
        ev('pointerup', 11, x - 80); ev('pointerup', 12, x + 80);
    }""", [x, y])
    assert page.evaluate("window.pathlab.state.view.zoom") > 3 * zoom
    page.keyboard.press("f")
    cx = page.evaluate("window.pathlab.state.view.cx")
    page.evaluate("""([x, y]) => {
        const wrap = document.querySelector('.pane .canvas-wrap');
        const ev = (type, px) => wrap.dispatchEvent(new PointerEvent(type, { pointerId: 21, pointerType: 'touch',
            clientX: px, clientY: y, bubbles: true, button: type === 'pointermove' ? -1 : 0, isPrimary: true }));
        ev('pointerdown', x); for (let d = 10; d <= 60; d += 10) ev('pointermove', x + d); ev('pointerup', x + 60);
    }""", [x, y])
    assert page.evaluate("window.pathlab.state.view.cx") < cx - 10
    page.keyboard.press("f")
    page.locator(".pane .canvas-wrap").first.tap()
    page.wait_for_function("() => window.pathlab.state.inspect && window.pathlab.state.inspect.result")
    assert no_sideways_scrolling(page)
    page.evaluate("window.scrollTo(0, 0)")
    top = page.screenshot()
    # below the image: the sections, folded, each a tap away (the scene's parameters, the
    # camera and saving among them)
    for sel in ("#parameters-settings > legend", "#camera-settings > legend", "#save-settings > legend"):
        assert page.locator(sel).is_visible(), sel
    page.locator("#camera-settings > legend").tap()
    assert page.locator("#camera-mode").is_visible()
    page.locator("#pane-settings > legend").tap()          # folded again, as at first
    assert page.locator("#direct").is_hidden()
    page.locator("#parameters-settings").scroll_into_view_if_needed()
    page.evaluate("window.scrollBy(0, -120)")
    side_by_side(shot_path(tmp_path, "phone"), top, page.screenshot(), height=1688)
    assert not page.errors


def test_a_class_follows_the_instructor(screen, live_server, tmp_path):
    teacher = screen(1280, 800)
    open_viewer(teacher, live_server)
    teacher.locator("#class-link").click()
    teacher.wait_for_function("() => document.querySelector('#class-url').value.includes('?follow=')")
    link = teacher.locator("#class-url").input_value()
    student = screen(390, 844, touch=True)
    student.goto(link)
    student.wait_for_function("() => window.pathlab && window.pathlab.state.welcome && window.pathlab.screens.following()")
    assert student.locator("#follow-bar").is_visible()

    def mirrors(expr, timeout=30_000):
        """Wait (event-driven; the timeout is a hang guard) until the student's page shows expr."""
        t0 = time.monotonic()
        student.wait_for_function(expr, timeout=timeout)
        return time.monotonic() - t0

    # the instructor's change is pushed to the student's page as it happens (about a second on
    # a quiet machine; the bound leaves room for a loaded one and still fails a page that only
    # picks changes up on a reload or a slow timer)
    teacher.locator("#direct").uncheck()
    took = mirrors("() => window.pathlab.state.panes[0].settings.estimator === 'bsdf'")
    assert took < 10
    wait_pane(student, 0, "r.estimator === 'bsdf'")
    teacher.select_option("#pane-count", "2")
    teacher.locator(".pane-head").nth(1).click()
    teacher.fill("#seed", "7")
    teacher.locator("#seed").dispatch_event("change")
    took = mirrors("() => window.pathlab.state.panes.length === 2 && window.pathlab.state.panes[1].settings.seed === 7")
    assert took < 10
    wait_pane(student, 1, "true")
    wait_pane(teacher, 1, "true")
    # the class shares the instructor's renders: two renders, however many follow
    assert live_server.hub.watched() == 2
    # exposure and zoom stay the student's own, both ways
    keys_to_page(student)
    student.keyboard.press("e")
    keys_to_page(teacher)
    teacher.keyboard.press("+")
    assert student.locator("#exposure-value").inner_text() == "0.5"
    assert teacher.locator("#exposure-value").inner_text() == "0.0"
    assert student.evaluate("window.pathlab.state.view.fitted")
    # pausing pauses the class
    teacher.keyboard.press(" ")
    mirrors("() => window.pathlab.state.paused")
    teacher.keyboard.press(" ")
    mirrors("() => !window.pathlab.state.paused")
    side_by_side(shot_path(tmp_path, "follow"), teacher.screenshot(), student.screenshot())
    # a student who changes a setting goes on alone; "Follow again" rejoins
    student.locator("#pane-settings > legend").tap()
    student.locator(".pane-head").nth(0).tap()
    student.locator("#direct").check()
    student.wait_for_function("() => !window.pathlab.screens.following()")
    assert "on your own" in student.locator("#follow-status").inner_text()
    teacher.locator(".pane-head").nth(0).click()
    teacher.fill("#target-spp", "32")
    teacher.locator("#target-spp").dispatch_event("change")
    teacher.wait_for_function("() => window.pathlab.state.panes[0].target_spp === 32")
    student.locator("#follow-toggle").tap()
    mirrors("() => window.pathlab.screens.following() && window.pathlab.state.panes[0].target_spp === 32"
            " && window.pathlab.state.panes[0].settings.estimator === 'bsdf'")
    assert not teacher.errors and not student.errors


def test_a_bad_lecture_is_a_clear_error_at_startup(tmp_path):
    bad = tmp_path / "lecture.json"
    bad.write_text(json.dumps({"title": "t", "steps": [{"title": "s", "scene": "cbox",
                                                        "panes": [{"settings": {"estimator": "nope"}}]}]}))
    run = subprocess.run([sys.executable, "-m", "pathlab.cli", "serve", "--lecture", str(bad), "--port", "1"],
                         capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert run.returncode != 0
    assert f"lecture {bad}" in run.stderr and "estimator" in run.stderr and "Traceback" not in run.stderr
    missing = subprocess.run([sys.executable, "-m", "server", "--lecture", str(tmp_path / "none.json"), "--port", "1"],
                             capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert missing.returncode != 0 and "cannot read it" in missing.stderr and "Traceback" not in missing.stderr


def test_a_lecture_file_is_served(tmp_path):
    from fastapi.testclient import TestClient
    from server.app import create_app
    good = tmp_path / "lecture.json"
    good.write_text(json.dumps({"title": "Two steps", "steps": [
        {"title": "one", "scene": "cbox", "panes": [{"settings": {"estimator": "nee"}, "target_spp": 8}]},
        {"title": "two", "scene": "veach_mis", "sync": "spp",
         "panes": [{"settings": {"estimator": "mis", "mistake": "no-mis-weights"}}, {}]}]}))
    with TestClient(create_app(lecture=good)) as client:
        lecture = client.get("/api/lecture").json()
    assert lecture["title"] == "Two steps" and [s["title"] for s in lecture["steps"]] == ["one", "two"]
    assert lecture["steps"][1]["panes"][0]["settings"]["mistake"] == "no-mis-weights"
    with TestClient(create_app()) as client:         # the built-in lecture: the chapter's demos
        builtin = client.get("/api/lecture").json()
    assert len(builtin["steps"]) >= 6 and builtin["steps"][0]["scene"] == "cbox"


def test_a_class_state_is_checked_and_only_its_key_publishes():
    from fastapi.testclient import TestClient
    from server.app import create_app
    state = {"scene": "cbox", "scale": 4, "sync": "spp", "step": 2,
             "panes": [{"settings": {"estimator": "nee", "seed": 3}, "target_spp": 16}]}
    with TestClient(create_app()) as client:
        cls = client.post("/api/class").json()
        url = f"/api/class/{cls['id']}"
        assert client.put(url, content=json.dumps({"key": "guess", "state": state})).status_code == 403
        assert client.put("/api/class/nope", content=json.dumps({"key": cls["key"], "state": state})).status_code == 404
        bad = {**state, "panes": [{"settings": {"estimator": "nope"}}]}
        refused = client.put(url, content=json.dumps({"key": cls["key"], "state": bad}))
        assert refused.status_code == 422 and "estimator" in refused.json()["detail"]
        assert client.put(url, content=b"x" * 20000).status_code == 413
        with client.websocket_connect(f"/ws/follow/{cls['id']}") as follower:
            assert client.put(url, content=json.dumps({"key": cls["key"], "state": state})).status_code == 200
            got = follower.receive_json()
            assert got["type"] == "class_state" and got["panes"] == state["panes"] and got["step"] == 2
            state["panes"][0]["target_spp"] = 32
            client.put(url, content=json.dumps({"key": cls["key"], "state": state}))
            assert follower.receive_json()["panes"][0]["target_spp"] == 32
        with client.websocket_connect("/ws/follow/nope") as stranger:
            assert stranger.receive_json()["code"] == "no_class"
