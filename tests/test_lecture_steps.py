"""A lecture step that sets the scene's parameters and moves the camera (server/lecture.py):
checked when the server starts (a bad name, value or camera is one LectureError naming the
file, the step and what is wrong), sent to the page with the camera as a look_at moved from
the scene's own as the page's camera moves it (web/camera.js)."""
from __future__ import annotations

import json

import numpy as np
import pytest
from fastapi.testclient import TestClient

from server.app import create_app
from server.lecture import LectureError, StepCamera, camera_look_at

VIEW = {"origin": [0.0, 2.0, 10.0], "target": [0.0, 2.0, 0.0], "up": [0.0, 1.0, 0.0]}


def look(**camera):
    la = np.array(camera_look_at(VIEW, StepCamera(**camera)))
    return la[:3], la[3:6], la[6:]


def test_the_camera_of_a_step_orbits_pans_and_dollies_from_the_scene_s_own():
    o, t, u = look()
    assert np.allclose(o, VIEW["origin"]) and np.allclose(t, VIEW["target"]) and np.allclose(u, VIEW["up"])
    o, t, _ = look(dolly=0.5)
    assert np.allclose(o, [0, 2, 5]) and np.allclose(t, VIEW["target"])
    o, t, _ = look(orbit=[90, 0])                   # a quarter turn to the camera's right
    assert np.allclose(o, [10, 2, 0], atol=1e-5) and np.allclose(t, VIEW["target"])
    o, _, _ = look(orbit=[0, 30])                   # from above, at the same distance
    assert np.isclose(o[1] - 2, 10 * np.sin(np.radians(30)), atol=1e-5) and np.isclose(np.linalg.norm(o - [0, 2, 0]), 10)
    o, _, _ = look(orbit=[0, 120])                  # not over the top: kept short of straight up
    assert 0 < o[2] and o[1] - 2 < 10
    o, t, _ = look(pan=[0.1, -0.2])                 # camera and target move together
    assert np.allclose(o - t, [0, 0, 10]) and np.allclose(t, [1, 0, 0])


def write(tmp_path, step):
    path = tmp_path / "lecture.json"
    path.write_text(json.dumps({"title": "t", "steps": [
        {"title": "plates", "scene": "veach_mis", "panes": [{"settings": {"estimator": "mis"}}], **step}]}))
    return path


@pytest.mark.parametrize("step, words", [
    ({"parameters": {"alpha9": 0.3}}, ["step 1 ('plates')", "parameters", "no parameter 'alpha9'", "alpha0"]),
    ({"parameters": {"alpha0": 7}}, ["step 1 ('plates')", "parameters", "alpha0"]),
    ({"parameters": {"alpha0": "rough"}}, ["step 1 ('plates')", "parameters", "alpha0"]),
    ({"camera": {"dolly": 0}}, ["steps.1.camera.dolly"]),
    ({"camera": {"orbit": [10]}}, ["steps.1.camera.orbit"]),
    ({"camera": {"zoom": 2}}, ["steps.1.camera.zoom"]),
])
def test_a_bad_parameter_or_camera_in_a_lecture_file_is_one_clear_error(tmp_path, step, words):
    path = write(tmp_path, step)
    with pytest.raises(LectureError) as e:
        create_app(lecture=path)
    message = str(e.value)
    assert message.startswith(f"lecture {path}") and "\n" not in message
    for w in words:
        assert w in message, (w, message)


def test_a_step_s_parameters_and_camera_are_sent_to_the_page(tmp_path):
    path = write(tmp_path, {"parameters": {"alpha0": 0.01, "alpha3": 0.5}, "camera": {"dolly": 0.5}})
    with TestClient(create_app(lecture=path)) as client:
        step = client.get("/api/lecture").json()["steps"][0]
        assert step["parameters"] == {"alpha0": 0.01, "alpha3": 0.5} and "camera" not in step
        o, t = np.array(step["look_at"][:3]), np.array(step["look_at"][3:6])
    # the scene's own camera: origin 0, 2.6, 12 towards 0, 1.1, 0 (scenes/veach_mis.xml), half as far
    forward = np.array([0, 1.1, 0]) - np.array([0, 2.6, 12])
    assert np.allclose(np.cross(t - o, forward), 0, atol=1e-4)          # on the same axis
    assert np.allclose(o, np.array([0, 2.6, 12]) + forward / np.linalg.norm(forward)
                       * (np.linalg.norm(t - [0, 2.6, 12]) / 2), atol=1e-4)


def test_the_built_in_lecture_has_a_step_of_rough_plates_seen_from_elsewhere():
    with TestClient(create_app()) as client:
        steps = client.get("/api/lecture").json()["steps"]
    rough = [s for s in steps if s.get("parameters")]
    assert rough and rough[0]["scene"] == "veach_mis" and rough[0]["parameters"]["alpha3"] == 0.3
    assert len(rough[0]["look_at"]) == 9
