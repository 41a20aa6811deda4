"""A scene opened from the page, in a real Chromium at 1280 × 800: a zip of a scene file with
its mesh renders on the page that opened it and on the phones of its class, no other page
lists it, and a broken file is refused with the loader's message.

PATHLAB_SCREENSHOT=1 refreshes docs/screens-open.png."""
from __future__ import annotations

import io
import zipfile

from .test_page import open_viewer, wait_pane
from .test_screens import screen, shot_path, side_by_side  # noqa: F401  (a fixture)
from tests.test_opened_scenes import CORPUS, OBJ_SCENE

# a triangle lit by the sky, its colour a parameter
SCENE = OBJ_SCENE.replace(b'<scene version="3.0.0">', b'<!-- A triangle: one mesh under the sky -->\n'
                          b'<!-- parameter tint: colour: the triangle -->\n<scene version="3.0.0">'
                          b'<default name="tint" value="0.8, 0.3, 0.1"/>').replace(
    b'<bsdf type="diffuse"/>', b'<bsdf type="diffuse"><rgb name="reflectance" value="$tint"/></bsdf>').replace(
    b'value="32"', b'value="192"').replace(b'<emitter type="constant"/>',
    b'<emitter type="constant"><rgb name="radiance" value="0.4, 0.5, 0.7"/></emitter>'
    b'<emitter type="point"><point name="position" value="2, 3, 3"/><rgb name="intensity" value="20"/></emitter>')
TRI = b"v -1.5 -1 0\nv 1.5 -1 0\nv 0 1.4 0\nf 1 2 3\n"


def test_a_scene_opened_from_a_zip_renders_for_its_page_and_class_only(screen, live_server, tmp_path):
    path = tmp_path / "triangle.zip"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("triangle/scene.xml", SCENE)
        z.writestr("triangle/meshes/tri.obj", TRI)
    teacher = screen(1280, 800)
    open_viewer(teacher, live_server)
    assert teacher.locator("#open-scene").is_visible()       # a page on the server's machine may
    teacher.locator("#class-link").click()
    teacher.wait_for_function("() => document.querySelector('#class-url').value.includes('?follow=')")
    link = teacher.locator("#class-url").input_value()
    teacher.set_input_files("#open-file", str(path))
    teacher.wait_for_function("() => window.pathlab.state.scene.startsWith('upload-')")
    name = teacher.evaluate("window.pathlab.state.scene")
    assert "A triangle (opened)" in teacher.locator("#scene option:checked").inner_text()
    assert "opened" in teacher.locator("#open-hint").inner_text()
    wait_pane(teacher, 0, f"window.pathlab.rt.get(0).info.scene === '{name}' && r.spp >= 4", timeout=60_000)
    assert teacher.locator("#parameters label").all_inner_texts() == ["the triangle"]
    # the class sees it and shares the render
    student = screen(390, 844, touch=True)
    student.goto(link)
    wait_pane(student, 0, f"window.pathlab.rt.get(0).info.scene === '{name}'", timeout=60_000)
    assert live_server.hub.watched() == 1
    side_by_side(shot_path(tmp_path, "open"), teacher.screenshot(), student.screenshot())
    # another page does not list it
    other = screen(1280, 800)
    open_viewer(other, live_server)
    assert name not in other.evaluate("window.pathlab.state.welcome.scenes.map((s) => s.name)")
    # a broken file: the loader's message, and the page goes on with the scene it had
    teacher.set_input_files("#open-file", str(CORPUS / "fov180.xml"))
    teacher.wait_for_function("() => document.getElementById('open-hint').classList.contains('bad')")
    assert "fov180.xml:" in teacher.locator("#open-hint").inner_text()
    assert teacher.evaluate("window.pathlab.state.scene") == name
    # (the browser logs the refusal's status; nothing else went wrong)
    assert [e for e in teacher.errors if "status of 400" not in e] == [] and not student.errors and not other.errors
