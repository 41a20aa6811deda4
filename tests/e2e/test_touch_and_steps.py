"""Touch and the lecture's own camera, in a real Chromium: on a 390 × 844 phone with touch, a
pinch of two fingers (touch events through the browser's input, as a screen sends them)
dollies the camera in camera mode and the pane renders again from there; a lecture step that
sets the Veach plates' roughness and moves the camera shows them on the instructor's page and
a following phone's, both rendering the same renders."""
from __future__ import annotations

import math
import time

from .test_lecture_page import a_class, lecture_steps
from .test_page import pane, wait_pane
from .test_scene_controls import phone_in_camera_mode
from .test_screens import screen  # noqa: F401  (a fixture)

DISTANCE = """() => { const l = window.pathlab.state.lookAt; return l && Math.hypot(l[0] - l[3], l[1] - l[4], l[2] - l[5]); }"""


def pinch(page, cx, cy, start, end, steps=8):
    """Two fingers down `start` px apart about (cx, cy), moved to `end` px apart, lifted:
    touch events through the browser's input pipeline (CDP Input.dispatchTouchEvent)."""
    cdp = page.context.new_cdp_session(page)

    def points(d):
        return [{"x": cx - d / 2, "y": cy, "id": 0}, {"x": cx + d / 2, "y": cy, "id": 1}]

    cdp.send("Input.dispatchTouchEvent", {"type": "touchStart", "touchPoints": points(start)})
    for k in range(1, steps + 1):
        cdp.send("Input.dispatchTouchEvent", {"type": "touchMove", "touchPoints": points(start + (end - start) * k / steps)})
        time.sleep(0.03)
    cdp.send("Input.dispatchTouchEvent", {"type": "touchEnd", "touchPoints": []})
    cdp.detach()


def test_a_pinch_dollies_the_camera_and_the_image_renders_again(screen, live_server):
    phone = phone_in_camera_mode(screen, live_server)
    before = wait_pane(phone, 0, "r.spp >= 2")
    assert phone.evaluate("window.pathlab.state.lookAt") is None
    scene = phone.evaluate("() => { const c = window.pathlab.camera.now(); return Math.hypot(...c.origin.map((x, i) => x - c.target[i])); }")
    wrap = phone.locator(".canvas-wrap").first
    box = wrap.bounding_box()
    phone.evaluate("window.__pointers = []; document.querySelector('.canvas-wrap').addEventListener('pointerdown', (e) => window.__pointers.push(e.pointerType))")
    # fingers apart: closer (the distance to the target divided by the spread's growth)
    pinch(phone, box["x"] + box["width"] / 2, box["y"] + box["height"] / 2, 60, 180)
    assert phone.evaluate("window.__pointers") == ["touch", "touch"]
    phone.wait_for_function(f"() => ({DISTANCE})() < {scene} * 0.6", timeout=30_000)
    closer = phone.evaluate(DISTANCE)
    assert closer > scene / 3 * 0.9                    # 60 → 180 px: a third of the distance
    # the pane renders again from the new camera, at the page's resolution once the fingers are up
    after = wait_pane(phone, 0, f"window.pathlab.rt.get(0).info.look_at !== null && r.gen !== {before['gen']}"
                      " && window.pathlab.rt.get(0).info.width === 64 && r.spp >= 2", timeout=60_000)
    assert after["hash"] != before["hash"]
    look = phone.evaluate("window.pathlab.rt.get(0).info.look_at")
    assert abs(math.dist(look[:3], look[3:6]) - closer) < 1e-3 * closer
    assert not phone.errors


def test_a_lecture_step_sets_the_plates_roughness_and_the_camera_for_the_class(screen, live_server):
    teacher, student = a_class(screen, live_server, "?scale=4", (1280, 800))
    steps = lecture_steps(teacher)
    i = next(k for k, s in enumerate(steps) if s.get("parameters") and s.get("look_at"))
    step = steps[i]
    live_server.hub.max_renders = 16
    teacher.evaluate("(i) => window.pathlab.screens.go(i)", i)
    n = len(step["panes"])
    for pg in (teacher, student):
        pg.wait_for_function(f"() => window.pathlab.screens.step() === {i} && window.pathlab.state.panes.length === {n}")
        for k in range(n):
            # every pane renders the step's parameters and camera (the server's pane message says so)
            wait_pane(pg, k, f"""(() => {{ const info = window.pathlab.rt.get({k}).info;
                return info && info.look_at && JSON.stringify(info.look_at) === JSON.stringify({step['look_at']})
                  && info.parameters.alpha1 === '0.3' && info.parameters.alpha3 === '0.3'; }})()""", timeout=90_000)
        assert pg.evaluate("window.pathlab.state.parameters") == step["parameters"]
        # the sliders show the step's values
        assert pg.locator("#param-alpha3 + output").inner_text() == "0.3"
    assert [pane(teacher, k)["gen"] for k in range(n)] and live_server.hub.watched() == n
    # the next step has neither: the file's values and the scene's own camera again
    teacher.evaluate("(i) => window.pathlab.screens.go(i)", i + 1)
    for pg in (teacher, student):
        pg.wait_for_function(f"() => window.pathlab.screens.step() === {i + 1}")
        pg.wait_for_function("() => window.pathlab.state.lookAt === null && Object.keys(window.pathlab.state.parameters).length === 0")
        wait_pane(pg, 0, "window.pathlab.rt.get(0).info.look_at === null", timeout=90_000)
    live_server.hub.max_renders = 4
    assert not teacher.errors and not student.errors
