"""A lecture: an ordered list of comparisons the page steps through with ← and → in
presentation mode. The built-in one (web/lecture.json) follows the chapter's demos; another
is passed as ``pathlab serve --lecture FILE``.

    {"title": "Chapter 16",
     "steps": [{"title": "DI off vs on", "scene": "cbox", "sync": "spp",
                "panes": [{"settings": {"estimator": "bsdf"}, "target_spp": 16},
                          {"settings": {"estimator": "nee"}, "target_spp": 16}]}]}

A step's ``sync`` is how its panes advance (none, spp, time; ``seconds`` is the budget of
"time"), a pane's ``settings`` are those a page may send (server.protocol.RenderSettings,
mistakes included) and must make a valid renderer.Settings. A step may set the scene's
``parameters`` (its <default>s, as the page's sliders do: a number, a colour's three, text;
each checked against the ranges the scene declares) and move its ``camera`` from the
scene's own, as the page's camera does (web/camera.js): ``orbit`` [yaw, pitch] in degrees
about the point looked at, ``pan`` [right, up] in distances to it, ``dolly`` a factor of
that distance, in that order; both apply to every pane and a class follows them. The page
is sent the camera as ``look_at`` (origin, target, up; camera_look_at). A file is checked
whole when the server starts: a bad one is one LectureError naming the file and the field.
"""
from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from pathlab import resources
from renderer import SceneError, Settings, SettingsError

from . import protocol as P

MAX_STEPS = 100
log = logging.getLogger("pathlab.server")


class LectureError(ValueError):
    """A lecture file that cannot be shown, with the reason in one line."""


class StrictModel(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class LecturePane(StrictModel):
    settings: P.RenderSettings = P.RenderSettings()
    target_spp: Annotated[int, Field(ge=1, le=2**31 - 1)] = 64


Degrees = Annotated[float, Field(ge=-360, le=360)]
Distances = Annotated[float, Field(ge=-100, le=100)]
#: the pitch kept from straight up or down (radians), as the page's orbit keeps it
MIN_PITCH = 0.03


class StepCamera(StrictModel):
    """The camera of a step, moved from the scene's own: orbit, then pan, then dolly."""
    orbit: Annotated[list[Degrees], Field(min_length=2, max_length=2)] = [0.0, 0.0]
    pan: Annotated[list[Distances], Field(min_length=2, max_length=2)] = [0.0, 0.0]
    dolly: Annotated[float, Field(ge=0.01, le=100)] = 1.0


class Step(StrictModel):
    title: Annotated[str, Field(min_length=1, max_length=200)]
    scene: P.SceneName
    sync: Literal[P.SYNC_MODES] = "none"
    seconds: Annotated[float, Field(gt=0, le=86400)] | None = None
    panes: Annotated[list[LecturePane], Field(min_length=1, max_length=P.MAX_PANES)]
    parameters: Annotated[dict[P.ParameterName, P.ParameterValue], Field(max_length=P.MAX_PARAMETERS)] = {}
    camera: StepCamera | None = None


def _rotate(v, k, a):
    """v turned by angle a about the unit axis k (Rodrigues' formula)."""
    return v * np.cos(a) + np.cross(k, v) * np.sin(a) + k * np.dot(k, v) * (1 - np.cos(a))


def camera_look_at(view: dict, camera: StepCamera) -> list[float]:
    """The look_at (origin, target, up) of a step's camera, from the scene's view
    (renderer's Scene.view: origin, target, up): the page's orbit, pan and dolly
    (web/camera.js) by the step's angles and distances."""
    origin, target, up = (np.asarray(view[k], np.float64) for k in ("origin", "target", "up"))
    up = up / np.linalg.norm(up)
    v = origin - target
    yaw, pitch = np.radians(camera.orbit)
    v = _rotate(v, up, yaw)
    right = np.cross(up, v)
    right /= np.linalg.norm(right) or 1.0
    now = np.arccos(np.clip(np.dot(v / np.linalg.norm(v), up), -1, 1))       # from straight up
    turn = np.clip(-pitch, MIN_PITCH - now, np.pi - MIN_PITCH - now)      # pitch > 0: from above
    v = _rotate(v, right, turn)
    d = np.linalg.norm(v)
    right = np.cross(up, v)
    right /= np.linalg.norm(right) or 1.0
    upward = np.cross(v, right) / d
    step = right * camera.pan[0] * d + upward * camera.pan[1] * d
    origin, target = target + v + step, target + step
    origin = target + (origin - target) * camera.dolly
    return [float(f"{x:.7g}") for x in (*origin, *target, *up)]


class Lecture(StrictModel):
    title: Annotated[str, Field(min_length=1, max_length=200)]
    steps: Annotated[list[Step], Field(min_length=1, max_length=MAX_STEPS)]


def builtin_lecture() -> Path:
    """The chapter's demos, shipped with the page."""
    return resources.web_dir() / "lecture.json"


def load_lecture(path: Path | str | None, scene_names, *, max_spp: int | None = None,
                 check_parameters=None) -> dict:
    """The lecture at path (None: the built-in one) as the page reads it. Every step's scene
    must be in scene_names; the built-in lecture instead leaves out the steps of scenes this
    server does not offer (all of them for a server of other scenes). check_parameters(scene,
    values) checks a step's parameters (ValueError saying which is wrong, as
    server.scenes.SceneEntry.check_parameters). A step's camera stays as the file gives it:
    with_cameras turns it into the look_at the page is sent."""
    builtin = path is None
    path = Path(builtin_lecture() if builtin else path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise LectureError(f"lecture {path}: cannot read it ({e})") from None
    try:
        lecture = Lecture.model_validate(json.loads(text))
    except json.JSONDecodeError as e:
        raise LectureError(f"lecture {path}: not JSON (line {e.lineno}: {e.msg})") from None
    except ValidationError as e:
        # counted from 1, as the steps are in the other messages
        errors = [{**err, "loc": tuple(k + 1 if isinstance(k, int) else k for k in err["loc"])}
                  for err in e.errors(include_url=False, include_input=False)]
        raise LectureError(f"lecture {path}: {P.describe(errors)}") from None
    names = set(scene_names)
    steps = []
    for i, step in enumerate(lecture.steps, 1):
        where = f"lecture {path}: step {i} ({step.title!r})"
        if step.scene not in names:
            if builtin:
                continue
            raise LectureError(f"{where}: no scene named {step.scene!r}; the server offers "
                               f"{', '.join(sorted(names)) or 'none'}")
        if step.parameters and check_parameters is not None:
            try:
                check_parameters(step.scene, dict(step.parameters))
            except ValueError as e:
                raise LectureError(f"{where}, parameters: {e}") from None
        for k, pane in enumerate(step.panes):
            try:
                Settings(**P.renderer_values(pane.settings))
            except SettingsError as e:
                raise LectureError(f"{where}, pane {'ABCDEF'[k]}: {e}") from None
            if max_spp is not None and pane.target_spp > max_spp and not builtin:
                raise LectureError(f"{where}, pane {'ABCDEF'[k]}: target_spp {pane.target_spp} "
                                   f"is over the server's max_spp {max_spp}")
        shown = step.model_dump(exclude_unset=True)
        if max_spp is not None:        # the built-in lecture within this server's cap
            for p in shown["panes"]:
                p["target_spp"] = min(p.get("target_spp", 64), max_spp)
        steps.append(shown)
    if not steps and not builtin:
        raise LectureError(f"lecture {path}: none of its scenes is offered by this server")
    return {"title": lecture.title, "steps": steps}


def with_cameras(lecture: dict, view_of) -> dict:
    """The lecture as the page is sent it: each step's camera as its look_at, from
    view_of(scene, parameters), the scene's view (renderer's Scene.view) with the step's
    parameters; a step whose scene cannot be loaded keeps the scene's own camera (its panes
    say why)."""
    steps = []
    for step in lecture["steps"]:
        step = dict(step)
        camera = step.pop("camera", None)
        if camera is not None:
            try:
                step["look_at"] = camera_look_at(view_of(step["scene"], step.get("parameters", {})),
                                                 StepCamera.model_validate(camera))
            except (SceneError, ValueError, OSError) as e:
                log.warning("lecture step %r: the scene's own camera (%s)", step["title"], e)
        steps.append(step)
    return {**lecture, "steps": steps}
