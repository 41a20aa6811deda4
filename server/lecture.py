"""A lecture: an ordered list of comparisons the page steps through with ← and → in
presentation mode. The built-in one (web/lecture.json) follows the chapter's demos; another
is passed as ``pathlab serve --lecture FILE``.

    {"title": "Chapter 16",
     "steps": [{"title": "DI off vs on", "scene": "cbox", "sync": "spp",
                "panes": [{"settings": {"estimator": "bsdf"}, "target_spp": 16},
                          {"settings": {"estimator": "nee"}, "target_spp": 16}]}]}

A step's ``sync`` is how its panes advance (none, spp, time; ``seconds`` is the budget of
"time"), a pane's ``settings`` are those a page may send (server.protocol.RenderSettings,
mistakes included) and must make a valid renderer.Settings. A file is checked whole when
the server starts: a bad one is one LectureError naming the file and the field.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from pathlab import resources
from renderer import Settings, SettingsError

from . import protocol as P

MAX_STEPS = 100


class LectureError(ValueError):
    """A lecture file that cannot be shown, with the reason in one line."""


class StrictModel(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class LecturePane(StrictModel):
    settings: P.RenderSettings = P.RenderSettings()
    target_spp: Annotated[int, Field(ge=1, le=2**31 - 1)] = 64


class Step(StrictModel):
    title: Annotated[str, Field(min_length=1, max_length=200)]
    scene: P.SceneName
    sync: Literal[P.SYNC_MODES] = "none"
    seconds: Annotated[float, Field(gt=0, le=86400)] | None = None
    panes: Annotated[list[LecturePane], Field(min_length=1, max_length=P.MAX_PANES)]


class Lecture(StrictModel):
    title: Annotated[str, Field(min_length=1, max_length=200)]
    steps: Annotated[list[Step], Field(min_length=1, max_length=MAX_STEPS)]


def builtin_lecture() -> Path:
    """The chapter's demos, shipped with the page."""
    return resources.web_dir() / "lecture.json"


def load_lecture(path: Path | str | None, scene_names, *, max_spp: int | None = None) -> dict:
    """The lecture at path (None: the built-in one) as the page reads it. Every step's scene
    must be in scene_names; the built-in lecture instead leaves out the steps of scenes this
    server does not offer (all of them for a server of other scenes)."""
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
