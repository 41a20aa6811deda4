"""The scene's parameters as sliders and the camera moved in the image, in a real Chromium: at
1280 × 800 the Veach plates' roughness dragged (a preview while it moves, the render after),
a follower seeing the instructor's values; the camera orbited, panned and dollied with a low
resolution preview, reset, and followed; on a 390 × 844 phone, camera mode by touch.

PATHLAB_SCREENSHOT=1 refreshes docs/screens-parameters.png and docs/screens-camera.png."""
from __future__ import annotations

import time

from .test_page import canvas_pixels, open_viewer, wait_pane
from .test_screens import screen, shot_path, side_by_side  # noqa: F401  (a fixture)

INFO = "(i) => { const r = window.pathlab.rt.get(i); return r && r.info && { w: r.info.width, h: r.info.height, parameters: r.info.parameters, look_at: r.info.look_at, ref: r.info.has_reference }; }"


def info(page, i=0):
    return page.evaluate(INFO, i)


def drag_slider(page, name, positions):
    """Move the slider of parameter `name` through `positions` (0 … 1000) as a drag does:
    an input event at each, a change event at the end."""
    for v in positions:
        page.evaluate("([id, v]) => { const el = document.getElementById(id); el.value = v; el.dispatchEvent(new Event('input', { bubbles: true })); }",
                      [f"param-{name}", v])
        time.sleep(0.05)
    page.evaluate("(id) => document.getElementById(id).dispatchEvent(new Event('change', { bubbles: true }))", f"param-{name}")


def test_scene_parameters_are_sliders_that_render_live_and_a_class_follows_them(screen, live_server, tmp_path):
    teacher = screen(1280, 800)
    open_viewer(teacher, live_server, "?scene=veach_mis&scale=2")
    assert teacher.locator("#parameters-settings").is_visible()
    labels = teacher.locator("#parameters label").all_inner_texts()
    assert len(labels) == 8 and any("plate 4 roughness α (farthest)" in t for t in labels)
    before = info(teacher)
    assert before["parameters"] == {} and before["ref"] and (before["w"], before["h"]) == (192, 128)
    teacher.locator("#class-link").click()
    teacher.wait_for_function("() => document.querySelector('#class-url').value.includes('?follow=')")
    link = teacher.locator("#class-url").input_value()
    first = canvas_pixels(teacher)
    # dragging: a preview at a quarter of the page's resolution, then the render at its own
    drag_slider(teacher, "alpha3", [400, 600, 800])
    teacher.wait_for_function("() => window.pathlab.state.parameters.alpha3 > 0.2")
    shown = teacher.locator("#parameters output").nth(3).inner_text()
    alpha3 = teacher.evaluate("window.pathlab.state.parameters.alpha3")
    assert abs(float(shown) - alpha3) / alpha3 < 0.01 and 0.2 < alpha3 < 0.4
    wait_pane(teacher, 0, f"window.pathlab.rt.get(0).info.parameters.alpha3 == {alpha3} && window.pathlab.rt.get(0).info.width === 192",
              timeout=60_000)
    after = info(teacher)
    assert not after["ref"]           # the reference is of the file's values
    wait_pane(teacher, 0, "r.spp >= 16", timeout=60_000)
    assert abs(canvas_pixels(teacher) - first).mean() > 1.0
    # a follower sees the instructor's values and shares the render
    student = screen(1280, 800)
    student.goto(link)
    student.wait_for_function(f"() => window.pathlab && window.pathlab.state.parameters.alpha3 === {alpha3}")
    assert student.locator("#parameters output").nth(3).inner_text() == shown
    wait_pane(student, 0, f"window.pathlab.rt.get(0).info.parameters.alpha3 == {alpha3}", timeout=60_000)
    assert live_server.hub.watched() == 1
    # a light's radius, and back to the file's values
    drag_slider(teacher, "radius0", [700])
    student.wait_for_function("() => window.pathlab.state.parameters.radius0 > 0.1")
    wait_pane(teacher, 0, "window.pathlab.rt.get(0).info.parameters.radius0 !== undefined && r.spp >= 4", timeout=60_000)
    side_by_side(shot_path(tmp_path, "parameters"), teacher.screenshot(), student.screenshot())
    teacher.locator("#parameters-reset").click()
    wait_pane(teacher, 0, "Object.keys(window.pathlab.rt.get(0).info.parameters).length === 0 && window.pathlab.rt.get(0).info.has_reference")
    student.wait_for_function("() => Object.keys(window.pathlab.state.parameters).length === 0")
    # a scene without parameters shows none
    teacher.select_option("#scene", "many_lights")
    teacher.wait_for_function("() => document.getElementById('parameters-settings').hidden")
    assert not teacher.errors and not student.errors


def drag(page, locator, dx, dy, steps=8, button="left", modifiers=()):
    box = locator.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    for m in modifiers:
        page.keyboard.down(m)
    page.mouse.move(x, y)
    page.mouse.down(button=button)
    for k in range(1, steps + 1):
        page.mouse.move(x + dx * k / steps, y + dy * k / steps)
        time.sleep(0.04)
    page.mouse.up(button=button)
    for m in modifiers:
        page.keyboard.up(m)


def test_the_camera_orbits_pans_and_dollies_with_a_preview_and_a_class_follows(screen, live_server, tmp_path):
    teacher = screen(1280, 800)
    open_viewer(teacher, live_server, "?scale=2")
    teacher.locator("#class-link").click()
    teacher.wait_for_function("() => document.querySelector('#class-url').value.includes('?follow=')")
    link = teacher.locator("#class-url").input_value()
    wait_pane(teacher, 0, "r.spp >= 8")
    first = canvas_pixels(teacher)
    assert info(teacher)["look_at"] is None and teacher.locator("#camera-reset").is_disabled()
    teacher.locator("#camera-mode").click()
    assert teacher.locator("#camera-mode").get_attribute("aria-pressed") == "true"
    wrap = teacher.locator(".canvas-wrap").first
    # while the mouse moves, the pane renders a preview at a quarter of the page's resolution
    box = wrap.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    teacher.mouse.move(x, y)
    teacher.mouse.down()
    previewed = False
    for k in range(1, 200):              # moving on until a preview frame is seen (or 10 s)
        teacher.mouse.move(x + 60 * abs((k % 20) / 10 - 1), y + 3 * (k % 5))
        previewed = previewed or teacher.evaluate("() => { const r = window.pathlab.rt.get(0); return Boolean(r.info.look_at && r.info.width === 32 && r.frames && r.spp); }")
        if previewed and k > 6:
            break
        time.sleep(0.05)
    teacher.mouse.up()
    assert previewed
    # still again: the page's own resolution, progressive
    wait_pane(teacher, 0, "window.pathlab.rt.get(0).info.width === 128 && window.pathlab.rt.get(0).info.look_at && r.spp >= 8",
              timeout=60_000)
    orbited = info(teacher)["look_at"]
    assert abs(orbited[0]) > 0.3 and not info(teacher)["ref"]           # turned about the box's middle
    assert abs(canvas_pixels(teacher) - first).mean() > 2.0
    # pan (Ctrl-drag) moves the target with the camera; the wheel dollies towards it
    drag(teacher, wrap, 0, 40, modifiers=("Control",))
    teacher.wait_for_function(f"() => window.pathlab.state.lookAt[4] !== {orbited[4]}")
    panned = teacher.evaluate("window.pathlab.state.lookAt")
    teacher.mouse.move(x, y)
    teacher.mouse.wheel(0, -300)
    teacher.wait_for_function("""(p) => { const l = window.pathlab.state.lookAt;
        return Math.hypot(l[0] - l[3], l[1] - l[4], l[2] - l[5]) < Math.hypot(p[0] - p[3], p[1] - p[4], p[2] - p[5]) * 0.95; }""",
                              arg=panned)
    # a follower renders the instructor's camera, sharing the render
    student = screen(390, 844, touch=True)
    student.goto(link)
    wait_pane(student, 0, "window.pathlab.rt.get(0).info.look_at !== null && window.pathlab.rt.get(0).info.width === 128", timeout=60_000)
    wait_pane(teacher, 0, "window.pathlab.rt.get(0).info.width === 128", timeout=60_000)
    assert student.evaluate("window.pathlab.state.lookAt") == teacher.evaluate("window.pathlab.state.lookAt")
    assert live_server.hub.watched() == 1
    side_by_side(shot_path(tmp_path, "camera"), teacher.screenshot(), student.screenshot())
    # reset: the scene's own camera, its reference back
    teacher.locator("#camera-reset").click()
    wait_pane(teacher, 0, "window.pathlab.rt.get(0).info.look_at === null && window.pathlab.rt.get(0).info.has_reference")
    student.wait_for_function("() => window.pathlab.state.lookAt === null")
    assert not teacher.errors and not student.errors


def phone_in_camera_mode(screen, live_server):
    """A 390 x 844 touch phone on the viewer, its camera mode turned on by taps."""
    phone = screen(390, 844, touch=True)
    open_viewer(phone, live_server, "?scale=4")
    phone.locator("#camera-settings > legend").tap()
    phone.locator("#camera-mode").tap()
    assert phone.evaluate("window.pathlab.state.cameraMode")
    return phone


def test_camera_mode_on_a_phone(screen, live_server):
    phone = phone_in_camera_mode(screen, live_server)
    wrap = phone.locator(".canvas-wrap").first
    box = wrap.bounding_box()
    assert box["width"] >= 350                  # the image at full width
    # one finger drags the camera round (pointer events of a touch)
    phone.evaluate("""([x, y]) => { const el = document.querySelector('.canvas-wrap');
        const ev = (type, dx) => el.dispatchEvent(new PointerEvent(type, { pointerId: 7, pointerType: 'touch', isPrimary: true,
          clientX: x + dx, clientY: y, button: 0, buttons: 1, bubbles: true }));
        ev('pointerdown', 0); for (let k = 1; k <= 6; k++) ev('pointermove', 10 * k); ev('pointerup', 60); }""",
                  [box["x"] + box["width"] / 2, box["y"] + box["height"] / 2])
    wait_pane(phone, 0, "window.pathlab.rt.get(0).info.look_at !== null && window.pathlab.rt.get(0).info.width === 64", timeout=60_000)
    assert not phone.errors
