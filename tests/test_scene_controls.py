"""A scene's parameters and a moved camera: the renderer's side (scene_parameters, their
checks, Settings.look_at) and the server's (set_pane's parameters and look_at, checked, shared
between pages that ask for the same, never the file's reference)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from renderer import Render, SceneError, Settings, SettingsError, load_scene, scene_parameters

from tests.test_server import Page, app, client, page, SMALL  # noqa: F401  (fixtures)

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


def small(scene, **kw):
    r = Render(scene, Settings(width=48, height=32, threads=1, **kw), parallel="threads")
    r.step(2)
    return r.mean()


def test_the_built_in_scenes_declare_their_parameters():
    veach = {p.name: p for p in scene_parameters("scenes/veach_mis.xml")}
    assert set(veach) == {f"alpha{i}" for i in range(4)} | {f"radius{i}" for i in range(4)}
    a0 = veach["alpha0"]
    assert (a0.kind, a0.value, a0.minimum, a0.maximum, a0.log) == ("number", "0.3", 0.002, 1.0, True)
    assert a0.label == "plate 1 roughness α (nearest)"
    cbox = {p.name: p for p in scene_parameters("scenes/cbox.xml")}
    assert cbox["left"].kind == "colour" and cbox["left"].value.startswith("0.570068")


def test_a_parameter_checks_its_range_and_kind():
    veach = {p.name: p for p in scene_parameters("scenes/veach_mis.xml")}
    assert veach["alpha0"].check(0.05) == "0.05" and veach["alpha0"].check("0.5") == "0.5"
    for bad in (0.0, 2.0, "nan", "1e999", "0.1\"/><x", True, None, [0.1]):
        with pytest.raises(SettingsError):
            veach["alpha0"].check(bad)
    left = {p.name: p for p in scene_parameters("scenes/cbox.xml")}["left"]
    assert left.check([0.5, 0.25, 1]) == "0.5, 0.25, 1.0"
    for bad in ([0.5, 0.2], [0.5, 2, 0.1], "red", [0.1, float("nan"), 0.2]):
        with pytest.raises(SettingsError):
            left.check(bad)


def test_undeclared_defaults_are_text_and_bad_declarations_are_scene_errors(tmp_path):
    p = tmp_path / "s.xml"
    p.write_text('<!-- parameter r: 1 to 0: empty -->\n<scene version="3.0.0"><default name="r" value="1"/>'
                 '<default name="t" value="diffuse"/></scene>')
    with pytest.raises(SceneError, match="empty"):
        scene_parameters(p)
    p.write_text('<scene version="3.0.0"><default name="t" value="diffuse"/></scene>')
    (t,) = scene_parameters(p)
    assert t.kind == "text" and t.check("roughplastic") == "roughplastic"
    with pytest.raises(SettingsError):
        t.check('x" y="')


def test_parameters_change_the_image_and_the_file_s_values_do_not():
    scene = load_scene("scenes/veach_mis.xml")
    base = small(scene)
    np.testing.assert_array_equal(small(load_scene("scenes/veach_mis.xml", {"alpha0": "0.3"})), base)
    rough = small(load_scene("scenes/veach_mis.xml", {"alpha3": "0.5"}))
    assert np.abs(rough - base).mean() > 1e-3


def test_look_at_moves_the_camera_and_is_checked():
    scene = load_scene("scenes/cbox.xml")
    v = scene.view()
    assert v["origin"] == [0, 0, 3.9] and abs(v["fov_y"] - 39.3077) < 1e-3
    same = tuple(v["origin"]) + tuple(v["target"]) + tuple(v["up"])
    base = small(scene)
    np.testing.assert_array_equal(small(scene, look_at=same), base)         # the file's camera
    moved = small(scene, look_at=(1.5, 0.5, 3.5, 0, 0, 0, 0, 1, 0))
    assert np.abs(moved - base).mean() > 1e-2
    for bad in ((0, 0, 1, 0, 0, 1, 0, 1, 0), (0, 0, 3, 0, 0, 0, 0, 0, 1), (0,) * 8, (float("inf"),) * 9):
        with pytest.raises(SettingsError):
            Settings(look_at=bad)
    assert "look_at" not in Settings().to_dict()


def frames_of(page, pane=0):
    return page.wait_frame(pane=pane, buffer="mean", timeout=60)


def test_the_server_renders_parameters_and_a_camera_and_checks_them(page):
    veach = next(s for s in page.welcome["scenes"] if s["name"] == "veach_mis")
    assert {p["name"] for p in veach["parameters"]} >= {"alpha0", "radius3"}
    page.send({"type": "set_pane", "pane": 0, "scene": "veach_mis", "target_spp": 2, "settings": SMALL,
               "parameters": {"alpha3": 0.5, "radius0": 0.2}})
    ack = page.wait_json("pane", pane=0)
    assert ack["parameters"] == {"alpha3": "0.5", "radius0": "0.2"} and not ack["has_reference"]
    assert ack["camera"]["origin"] == [0, 2.6, 12]
    frames_of(page)
    # the file's own value is no change: the reference is shown
    page.send({"type": "set_pane", "pane": 0, "scene": "veach_mis", "target_spp": 2, "settings": SMALL,
               "parameters": {"alpha0": 0.3}})
    assert page.wait_json("pane", pane=0)["parameters"] == {}
    for bad, code in (({"alpha0": 5.0}, "invalid_parameter"), ({"nope": 1.0}, "invalid_parameter"),
                      ({"alpha0": "0.1\"/>"}, "invalid_parameter"), ({"a" * 40: 1.0}, "invalid_message")):
        page.send(json.dumps({"type": "set_pane", "pane": 1, "scene": "veach_mis", "settings": SMALL,
                              "parameters": bad}))
        err = page.wait_json("error")
        assert err["code"] == code, err
    page.send({"type": "set_pane", "pane": 1, "scene": "cbox", "target_spp": 2, "settings": SMALL,
               "look_at": [1, 0.5, 3.5, 0, 0, 0, 0, 1, 0]})
    ack = page.wait_json("pane", pane=1)
    assert ack["look_at"] == [1, 0.5, 3.5, 0, 0, 0, 0, 1, 0] and not ack["has_reference"]
    frames_of(page, 1)
    for bad in ([0, 0, 1, 0, 0, 1, 0, 1, 0], [0] * 8, [1e9] * 9):
        page.send({"type": "set_pane", "pane": 1, "scene": "cbox", "settings": SMALL, "look_at": bad})
        assert page.wait_json("error")["code"] in ("invalid_settings", "invalid_message")
    page.send({"type": "ping"})
    page.wait_json("pong")            # the connection lives on


def test_pages_with_the_same_parameters_and_camera_share_a_render(client, app):  # noqa: F811
    msg = {"type": "set_pane", "pane": 0, "scene": "veach_mis", "target_spp": 4, "settings": SMALL,
           "parameters": {"alpha1": 0.6}, "look_at": [0, 3, 11, 0, 1, 0, 0, 1, 0]}
    with client.websocket_connect("/ws") as a, client.websocket_connect("/ws") as b:
        pa, pb = Page(a), Page(b)
        pa.send(msg)
        pa.wait_json("pane")
        pb.send(msg)
        pb.wait_json("pane")
        assert pb.wait_json("stats", timeout=60)["viewers"] == 2
        pb.send({**msg, "parameters": {"alpha1": 0.7}})
        pb.wait_json("pane")
        assert len({j.ident for j in app.state.hub.jobs if j.viewers()}) == 2
