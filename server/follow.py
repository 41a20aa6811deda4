"""A class that follows along: the instructor's page publishes what it shows, students' pages
mirror it.

    POST /api/class                 -> {"id", "key"}     a new class; the key lets its page publish
    PUT  /api/class/{id}            {"key", "state"}     the instructor's page after each change
    WS   /ws/follow/{id}                                 each follower: the latest state, then every new one

A state is the part of a page a class shares (ClassState): the scene, the resolution, how
the panes advance, each pane's estimator settings and target spp, the lecture step,
whether the renders are paused (a paused class costs no rendering), the scene's parameters
and the camera as the instructor moved them (and whether they are moving: the preview),
and whether a mistake
shown is still hidden (the followers reveal it with the instructor). Zoom,
exposure, what a pane shows and the inspector stay each student's own. A follower sends the
same set_pane messages as the instructor's page, so the server's render sharing serves the
whole class from the instructor's renders.
"""
from __future__ import annotations

import asyncio
import json
import secrets
from collections import OrderedDict
from typing import Annotated, Literal

from pydantic import Field, ValidationError
from starlette.websockets import WebSocketDisconnect

from . import protocol as P
from .lecture import LecturePane, StrictModel

MAX_CLASSES = 16            # the oldest class goes when a 17th is opened
MAX_FOLLOWERS = 1024        # followers of one class
CLASS_GONE = 4004           # close code: no such class (or it was replaced)


class ClassState(StrictModel):
    scene: P.SceneName
    scale: Literal[1, 2, 4] = 1
    sync: Literal[P.SYNC_MODES] = "none"
    seconds: Annotated[float, Field(gt=0, le=86400)] | None = None
    panes: Annotated[list[LecturePane], Field(min_length=1, max_length=P.MAX_PANES)]
    step: Annotated[int, Field(ge=0, lt=1000)] | None = None
    paused: bool = False
    mistake_hidden: bool = False     # "spot the mistake" before the instructor reveals it
    parameters: Annotated[dict[P.ParameterName, P.ParameterValue], Field(max_length=P.MAX_PARAMETERS)] = {}
    look_at: Annotated[list[P.Coordinate], Field(min_length=9, max_length=9)] | None = None
    moving: bool = False             # the instructor drags the camera or a parameter: previews


class FollowError(Exception):
    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status = status
        self.message = message


class Class:
    def __init__(self, ident: str, key: str):
        self.ident = ident
        self.key = key
        self.state: str | None = None       # the latest ClassState as JSON text
        self.version = 0
        self.closed = False
        self.waiters: set[asyncio.Event] = set()     # one per follower

    def publish(self, text: str):
        self.state = text
        self.version += 1
        for wake in self.waiters:
            wake.set()

    def close(self):
        self.closed = True
        for wake in self.waiters:
            wake.set()


class Classroom:
    """The classes of one server, by id."""

    def __init__(self):
        self.classes: OrderedDict[str, Class] = OrderedDict()

    def create(self) -> Class:
        while len(self.classes) >= MAX_CLASSES:
            _, oldest = self.classes.popitem(last=False)
            oldest.close()
        c = Class(secrets.token_urlsafe(6), secrets.token_urlsafe(18))
        self.classes[c.ident] = c
        return c

    def publish(self, ident: str, body: bytes):
        """An instructor's update: {"key": ..., "state": ClassState}."""
        if len(body) > P.MAX_MESSAGE_BYTES:
            raise FollowError(413, f"a class state is at most {P.MAX_MESSAGE_BYTES} bytes")
        c = self.classes.get(ident)
        if c is None:
            raise FollowError(404, "no such class: open a new class link")
        try:
            msg = json.loads(body)
        except (json.JSONDecodeError, UnicodeDecodeError):
            raise FollowError(400, "the body is not JSON") from None
        if not isinstance(msg, dict) or not isinstance(msg.get("key"), str) \
                or not secrets.compare_digest(msg["key"], c.key):
            raise FollowError(403, "wrong key for this class")
        try:
            state = ClassState.model_validate(msg.get("state"))
        except ValidationError as e:
            raise FollowError(422, P.describe(e.errors(include_url=False, include_input=False))) from None
        c.publish(json.dumps({"type": "class_state", "class": ident,
                                    **state.model_dump(exclude_unset=True)}))

    async def follow(self, ws, ident: str):
        """Send a follower the class's state whenever it changes, until either side goes."""
        c = self.classes.get(ident)
        if c is None or len(c.waiters) >= MAX_FOLLOWERS:
            reason = "no such class" if c is None else "this class is full"
            await ws.send_text(json.dumps({"type": "error", "code": "no_class", "message": reason}))
            await ws.close(code=CLASS_GONE)
            return
        wake = asyncio.Event()
        c.waiters.add(wake)
        reader = asyncio.create_task(drain(ws))
        try:
            seen = 0
            while not c.closed:
                if c.version == seen:
                    waiter = asyncio.create_task(wake.wait())
                    done, _ = await asyncio.wait({waiter, reader}, return_when=asyncio.FIRST_COMPLETED)
                    if reader in done:
                        waiter.cancel()
                        return
                    wake.clear()
                    continue
                seen = c.version
                await ws.send_text(c.state)
            await ws.send_text(json.dumps({"type": "error", "code": "no_class",
                                           "message": "this class has ended: ask for a new class link"}))
            await ws.close(code=CLASS_GONE)
        except (WebSocketDisconnect, RuntimeError):     # the follower went while a state was sent
            return
        finally:
            c.waiters.discard(wake)
            reader.cancel()


async def drain(ws):
    """Read (and ignore) what a follower sends, until it disconnects."""
    while True:
        msg = await ws.receive()
        if msg["type"] == "websocket.disconnect":
            return
