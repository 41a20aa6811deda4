"""One WebSocket = one page: its panes, their subscriptions, and the single sender task.

Every message from the page is validated first; a bad one gets an ``error`` message back and
changes nothing. A reader task reads and parses up to INBOX messages ahead of the handler, so
that a set_pane which a later set_pane of the same pane replaces (a burst from a dragged
slider) is skipped instead of starting and stopping a render; it gets no ``pane`` ack. The sender is the only coroutine that writes to the socket: it first sends
queued JSON messages (acks, errors, inspector results) in order, then for each pane the newest
snapshot it has not sent yet (or, before a pane's first frame, its place in the scheduler's
queue: a ``queue`` message). Worker threads only set a pane's one-frame slot and wake it.

A connection may send max_messages_per_second messages a second on average (a token bucket
of twice that many; pings are free, and a skipped set_pane costs nothing); a message over
the rate is answered with a ``rate_limit`` error and ignored.
"""
from __future__ import annotations

import asyncio
import itertools
import json
import logging
import math
import time
from collections import deque
from dataclasses import dataclass, field

from starlette.websockets import WebSocket, WebSocketDisconnect

from renderer import SceneError, Settings, SettingsError, inspect_pixel

from . import protocol as P
from .downloads import exr_bytes
from .hub import Recent, RenderLimit, next_milestone
from .job import Subscriber

log = logging.getLogger("pathlab.server")

INBOX = 64                # messages read ahead of the one being handled
TIME_SLACK = 0.1          # seconds a pane may run ahead of the slowest in equal-time sync
HEATMAP_LAYERS = {"stderr": "stderr", "relstderr": "stderr", "flip": "flip"}
SESSION_IDS = itertools.count(1)


@dataclass(eq=False)
class Pane:
    spec: P.SetPane
    key: tuple
    settings: Settings
    gen: int
    sub: Subscriber
    width: int
    height: int
    reference: bytes | None
    sent_seq: int = -1
    reference_sent: bool = False
    error_sent: bool = False
    history_sent: int = 0
    stats_dirty: bool = True
    ahead_sent: tuple | None = None     # (renders ahead, waiting for room) last sent
    info: dict = field(default_factory=dict)
    scene: object = None                # the compiled scene, with the pane's parameters

    @property
    def layers(self) -> frozenset:
        return layers_for(self.spec.view)


def layers_for(view: P.View) -> frozenset:
    names = {"mean" if view.component == "total" else view.component}
    if view.component.startswith("weight_"):
        # the page shows a strategy's MIS weight as its part of the light: both parts, which
        # add to one (web/display.js)
        names = {"strategy_light", "strategy_bsdf"}
    if view.heatmap in HEATMAP_LAYERS:
        names.add(HEATMAP_LAYERS[view.heatmap])
    return frozenset(names)


class Session:
    def __init__(self, ws: WebSocket, ctx, address: str = "?"):
        self.ws = ws
        self.ctx = ctx                      # the app's ServerContext
        self.address = address
        self.ident = next(SESSION_IDS)
        self.connected = time.monotonic()
        self.messages = 0
        self.refused = 0
        rate = ctx.config.max_messages_per_second
        self.tokens = self.burst = max(1.0, 2 * rate)
        self.tokens_at = self.connected
        self.panes: dict[int, Pane] = {}
        self.recent = Recent()               # renders its panes left, to come back to
        self.outbox: deque = deque()
        self.wake = asyncio.Event()
        self.inbox: deque = deque()         # (kind, parsed message) read ahead; None: the end
        self.arrived = asyncio.Event()
        self.room = asyncio.Event()
        self.loop = asyncio.get_running_loop()
        self.sync_mode = "none"
        self.target_seconds: float | None = None
        self.closed = False

    # -- plumbing ----------------------------------------------------------------------------
    def notify_threadsafe(self):
        if self.closed:
            return
        try:
            self.loop.call_soon_threadsafe(self.wake.set)
        except RuntimeError:        # the loop has shut down
            pass

    def send(self, message: dict):
        self.outbox.append(message)
        self.wake.set()

    def error(self, code: str, message: str, request: str | None = None, pane: int | None = None):
        msg = {"type": "error", "code": code, "message": message}
        if request:
            msg["request"] = request
        if pane is not None:
            msg["pane"] = pane
        self.send(msg)

    def describe(self) -> dict:
        """This viewer, for the instructor's view."""
        return {"id": self.ident, "address": self.address,
                "connected_seconds": round(time.monotonic() - self.connected, 1),
                "messages": self.messages, "refused": self.refused,
                "panes": [{"pane": i, "scene": p.key[0], "estimator": p.settings.estimator,
                           "seed": p.settings.seed, "width": p.width, "height": p.height,
                           "target_spp": p.sub.target_spp,
                           "spp": p.sub.latest.spp if p.sub.latest else 0,
                           "render": p.sub.job.ident if p.sub.job else None}
                          for i, p in sorted(self.panes.items())]}

    def allowed(self) -> bool:
        """Take a token from the bucket (refilled at max_messages_per_second)."""
        now = time.monotonic()
        rate = self.ctx.config.max_messages_per_second
        self.tokens = min(self.burst, self.tokens + (now - self.tokens_at) * rate)
        self.tokens_at = now
        if self.tokens < 1:
            return False
        self.tokens -= 1
        return True

    async def run(self):
        self.ctx.sessions.add(self)
        self.send({**self.ctx.welcome(), "can_open": self.ctx.may_open(self.address)})
        sender = asyncio.create_task(self._sender())
        reader = asyncio.create_task(self._reader())
        try:
            while True:
                while not self.inbox:
                    self.arrived.clear()
                    await self.arrived.wait()
                item = self.inbox.popleft()
                self.room.set()
                if item is None or sender.done():
                    break
                kind, value = item
                if kind == "message" and self._superseded(value):
                    continue
                await self.handle(kind, value)
        finally:
            self.closed = True
            self.ctx.sessions.discard(self)
            sender.cancel()
            reader.cancel()
            for pane in self.panes.values():
                self.ctx.hub.leave(pane.sub)
            self.panes.clear()
            self.ctx.hub.forget(self.recent)
            for task in (sender, reader):
                try:
                    await task
                except (asyncio.CancelledError, Exception):
                    pass

    async def _reader(self):
        """Read and parse messages ahead of the handler, at most INBOX of them (then the
        socket is not read, and TCP holds the page back). None marks the end."""
        try:
            while True:
                while len(self.inbox) >= INBOX:
                    self.room.clear()
                    await self.room.wait()
                message = await self.ws.receive()
                if message["type"] == "websocket.disconnect":
                    break
                if message.get("text") is not None:
                    try:
                        self.inbox.append(("message", P.parse_message(message["text"])))
                    except P.ProtocolError as e:
                        self.inbox.append(("invalid", e))
                else:
                    self.inbox.append(("invalid", P.ProtocolError(
                        "binary_not_accepted", "the server accepts only JSON text messages")))
                self.arrived.set()
        except (WebSocketDisconnect, RuntimeError):
            pass
        finally:
            self.inbox.clear()          # the page has gone: nothing read is answered any more
            self.inbox.append(None)
            self.arrived.set()

    def _superseded(self, msg) -> bool:
        """A set_pane whose pane a later set_pane, already read, replaces whole, with only
        set_panes, pings and invalid messages between them: a burst (a dragged slider)
        starts only the render it ends with. Nothing else depends on the skipped state."""
        if not isinstance(msg, P.SetPane):
            return False
        for item in self.inbox:
            if item is None:
                return False
            kind, later = item
            if kind != "message":
                continue
            if isinstance(later, P.SetPane):
                if later.pane == msg.pane:
                    return True
            elif not isinstance(later, P.Ping):
                return False
        return False

    async def handle_text(self, text: str):
        try:
            msg = P.parse_message(text)
        except P.ProtocolError as e:
            await self.handle("invalid", e)
            return
        await self.handle("message", msg)

    async def handle(self, kind: str, value):
        if kind == "invalid":
            self.error(value.code, value.message)
            return
        msg = value
        self.messages += 1
        if not isinstance(msg, P.Ping) and not self.allowed():
            self.refused += 1
            rate = self.ctx.config.max_messages_per_second
            self.error("rate_limit", f"too many messages: this server takes {rate:g} a second from "
                       f"a page; this {msg.type} was ignored, try again in a moment", msg.type,
                       getattr(msg, "pane", None))
            return
        try:
            await getattr(self, "on_" + msg.type)(msg)
        except P.ProtocolError as e:
            self.error(e.code, e.message, msg.type, getattr(msg, "pane", None))
        except Exception as e:       # a bug here must not take the page's connection down
            log.exception("handling %s", msg.type)
            self.error("internal_error", f"{type(e).__name__}: {e}"[:300], msg.type)

    # -- messages ----------------------------------------------------------------------------
    async def on_ping(self, msg: P.Ping):
        self.send({"type": "pong"})

    async def on_set_pane(self, msg: P.SetPane, restart: set | None = None):
        """restart (for reset): a set of jobs started by this reset; the pane starts again from
        0 spp in one of them (panes of the page with equal settings still share) or a new one."""
        cfg = self.ctx.config
        entry = self.ctx.catalog.get(msg.scene)
        if entry is None:
            raise P.ProtocolError("unknown_scene", f"no scene named {msg.scene[:64]!r}; choose one of "
                                  + ", ".join(self.ctx.catalog.names()))
        if msg.target_spp > cfg.max_spp:
            raise P.ProtocolError("limit", f"this server renders at most {cfg.max_spp} samples "
                                  f"per pixel (target_spp must be ≤ {cfg.max_spp})")
        try:
            parameters = entry.check_parameters(msg.parameters)
        except ValueError as e:
            raise P.ProtocolError("invalid_parameter", str(e)[:300]) from None
        try:
            scene = await asyncio.to_thread(entry.scene, parameters)
        except SceneError as e:
            raise P.ProtocolError("scene_error", str(e).splitlines()[0]) from None
        s = msg.settings
        sw, sh = int(scene.sensor.width), int(scene.sensor.height)
        width, height = s.width, s.height
        if width is None and height is None and msg.scale > 1:
            width, height = max(1, sw // msg.scale), max(1, sh // msg.scale)
        width, height = resolve_resolution(sw, sh, width, height, cfg.max_resolution)
        # every render keeps every buffer a pane can show: a new view is a new choice of
        # layers from the same render, never a new render
        buffers = P.ALL_BUFFERS
        try:
            settings = Settings(**{**P.renderer_values(s), "width": width, "height": height},
                                buffers=buffers, threads=cfg.render_threads,
                                look_at=tuple(msg.look_at) if msg.look_at is not None else None)
        except SettingsError as e:
            raise P.ProtocolError("invalid_settings", str(e)) from None
        key = (entry.name, settings.replace(buffers=()), tuple(sorted(parameters.items())))
        old = self.panes.get(msg.pane)
        layers = layers_for(msg.view)

        if (old is not None and restart is None and old.key == key and old.sub.job is not None
                and old.sub.job.error is None and not old.sub.job.cancelled
                and (old.sub.latest is None or old.sub.latest.spp <= msg.target_spp)
                and (msg.target_spp == old.spec.target_spp or old.sub.job.rendering_to <= msg.target_spp)):
            # same render: change the target, pause state and view in place
            old.spec = msg
            old.sub.job.update(old.sub, target_spp=msg.target_spp, layers=layers, paused=msg.paused)
            old.stats_dirty = True
            old.sent_seq = -1
            self.send(self._pane_message(old))
            self._update_gates()
            return

        reference = None
        # the reference is of the scene as its file has it: no parameter changed, the camera not moved
        if (entry.has_reference and not parameters and settings.look_at is None
                and settings.resolved(scene).max_depth == scene.integrator.max_depth):
            reference = await asyncio.to_thread(entry.reference, width, height)
        self.ctx.gen += 1
        sub = Subscriber(pane=msg.pane, gen=self.ctx.gen, target_spp=msg.target_spp,
                         notify=self.notify_threadsafe, layers=layers, paused=msg.paused)
        try:
            job = self.ctx.hub.swap(old.sub if old else None, sub, key, scene, settings, reference,
                                    candidates=restart, recent=None if restart is not None else self.recent,
                                    label=f"{entry.name}/{settings.estimator}"
                                    + (f" WRONG: {settings.mistake}" if settings.mistake else ""))
        except RenderLimit as e:
            raise P.ProtocolError("render_limit", str(e)) from None
        pane = Pane(spec=msg, key=key, settings=settings, gen=sub.gen, sub=sub, width=width,
                    height=height, reference=P.encode_layer(reference) if reference is not None else None,
                    scene=scene)
        pane.info = {"scene_width": sw, "scene_height": sh, "scene_spp": int(scene.sensor.spp),
                     "scene_max_depth": int(scene.integrator.max_depth),
                     "scene_rr_depth": int(scene.integrator.rr_depth),
                     "parameters": parameters, "look_at": list(settings.look_at) if settings.look_at else None,
                     "camera": P.clean_json(scene.view())}
        self.panes[msg.pane] = pane
        self.send(self._pane_message(pane))
        self._update_gates()
        if restart is not None:
            restart.add(job)

    async def on_remove_pane(self, msg: P.RemovePane):
        pane = self._pane(msg.pane)
        del self.panes[msg.pane]
        self.ctx.hub.leave(pane.sub, self.recent)
        self.send({"type": "pane_removed", "pane": msg.pane})
        self._update_gates()

    async def on_control(self, msg: P.Control):
        panes = [self._pane(msg.pane)] if msg.pane is not None else list(self.panes.values())
        if msg.action == "reset":
            # leave every old render first, so that their slots count for the new ones
            for pane in panes:
                self.ctx.hub.leave(pane.sub)
            restarted = set()
            for pane in panes:
                await self.on_set_pane(pane.spec, restart=restarted)
            return
        for pane in panes:
            sub, job = pane.sub, pane.sub.job
            if job is None:
                continue
            if msg.action == "pause":
                job.update(sub, paused=True)
            elif msg.action == "resume":
                job.update(sub, paused=False, step_until=0)
            elif msg.action == "step":
                job.step(sub)
            pane.spec = pane.spec.model_copy(update={"paused": sub.paused})
            pane.stats_dirty = True
        self.wake.set()
        self._update_gates()

    async def on_sync(self, msg: P.Sync):
        self.sync_mode = msg.mode
        self.target_seconds = msg.target_seconds
        for pane in self.panes.values():
            pane.stats_dirty = True
        self._update_gates()
        self.send({"type": "sync", "mode": msg.mode, "target_seconds": msg.target_seconds})

    async def on_inspect(self, msg: P.Inspect):
        pane = self._pane(msg.pane)
        if not (msg.x < pane.width and msg.y < pane.height):
            raise P.ProtocolError("invalid_message", f"pixel ({msg.x}, {msg.y}) is outside the "
                                  f"{pane.width}×{pane.height} image")
        scene = pane.scene
        settings = pane.settings.replace(buffers=())
        async with self.ctx.inspect_lock:
            try:
                paths = await asyncio.to_thread(inspect_pixel, scene, settings, msg.x, msg.y,
                                                n_paths=msg.n_paths, seed=msg.seed)
            except Exception as e:
                log.exception("inspect_pixel failed")
                raise P.ProtocolError("inspect_failed", f"{type(e).__name__}: {e}"[:300]) from None
        self.send({"type": "inspect", "pane": msg.pane, "gen": pane.gen, "x": msg.x, "y": msg.y,
                   "width": pane.width, "height": pane.height, "paths": P.clean_json(paths)})

    async def on_save(self, msg: P.Save):
        pane = self._pane(msg.pane)
        render = pane.sub.job.render if pane.sub.job is not None else None
        if render is None:
            raise P.ProtocolError("save_failed", "this pane has no render to save yet (or it was "
                                  "freed): save it once it shows an image")
        mean, stderr = await asyncio.to_thread(lambda: (render.mean(), render.stderr()))
        spp = int(render.spp)
        data = await asyncio.to_thread(exr_bytes, mean, stderr)
        s = pane.settings
        name = f"{pane.key[0]}-{'ABCDEF'[msg.pane]}-{s.estimator}{'-' + s.mistake if s.mistake else ''}-{spp}spp.exr"
        token = self.ctx.downloads.put(name, "image/x-exr", data)
        self.send({"type": "download", "pane": msg.pane, "gen": pane.gen, "spp": spp,
                   "url": f"/api/download/{token}", "filename": name})

    def _pane(self, pane_id: int) -> Pane:
        pane = self.panes.get(pane_id)
        if pane is None:
            raise P.ProtocolError("unknown_pane", f"there is no pane {pane_id}")
        return pane

    def _pane_message(self, pane: Pane) -> dict:
        s = pane.settings
        return {"type": "pane", "pane": pane.spec.pane, "gen": pane.gen, "scene": pane.key[0],
                "width": pane.width, "height": pane.height, "target_spp": pane.spec.target_spp,
                "paused": pane.spec.paused, "has_reference": pane.reference is not None,
                "view": pane.spec.view.model_dump(), "note": self._view_note(pane), "viewers": pane.sub.job.viewers() if pane.sub.job else 0,
                "settings": P.page_values(s),
                **pane.info}

    def _view_note(self, pane: Pane) -> str | None:
        """Why the pane cannot show what its view asks for (shown in the pane), or None."""
        view = pane.spec.view
        note = P.view_note(view.component, pane.settings.estimator)
        if note is None and view.heatmap in ("flip", "relerr") and pane.reference is None:
            note = ("this heatmap compares with the scene's reference image: there is none for "
                    "this scene at these settings")
        return note

    # -- sync --------------------------------------------------------------------------------
    def _update_gates(self):
        """Equal-spp: no pane passes the next milestone above the slowest running pane.
        Equal-time: no pane runs more than TIME_SLACK seconds ahead of the slowest."""
        running = []
        for pane in self.panes.values():
            sub = pane.sub
            job = sub.job
            if job is None or job.error or job.cancelled or sub.paused:
                continue
            spp = sub.latest.spp if sub.latest else 0
            secs = sub.latest.seconds if sub.latest else 0.0
            if spp >= sub.target_spp or (self.target_seconds and secs >= self.target_seconds):
                continue
            running.append((spp, secs))
        gate_spp = gate_seconds = None
        if self.sync_mode == "spp" and running:
            gate_spp = next_milestone(min(r[0] for r in running))
        if self.sync_mode == "time":
            gate_seconds = (min(r[1] for r in running) + TIME_SLACK) if running else None
            if self.target_seconds:
                gate_seconds = min(gate_seconds or math.inf, self.target_seconds)
        elif self.target_seconds and self.sync_mode != "none":
            gate_seconds = self.target_seconds
        for pane in self.panes.values():
            if pane.sub.job is not None:
                pane.sub.job.update(pane.sub, gate_spp=gate_spp, gate_seconds=gate_seconds)

    # -- the sender --------------------------------------------------------------------------
    async def _sender(self):
        ws = self.ws
        while True:
            await self.wake.wait()
            self.wake.clear()
            while self.outbox:
                await ws.send_text(json.dumps(self.outbox.popleft(), allow_nan=False))
            for pane_id, pane in list(self.panes.items()):
                if self.panes.get(pane_id) is not pane:
                    continue        # replaced while we were sending
                await self._send_pane(pane)
                while self.outbox:   # an ack that arrived meanwhile goes before more frames
                    await ws.send_text(json.dumps(self.outbox.popleft(), allow_nan=False))
            self._update_gates()

    async def _send_pane(self, pane: Pane):
        ws, sub = self.ws, pane.sub
        job = sub.job
        if job is not None and job.error and not pane.error_sent:
            pane.error_sent = True
            await ws.send_text(json.dumps({"type": "error", "code": "render_failed", "pane": pane.spec.pane,
                                           "gen": pane.gen, "message": f"the render failed: {job.error}"}))
        if job is not None and job.evicted and not pane.error_sent:
            pane.error_sent = True
            await ws.send_text(json.dumps({
                "type": "error", "code": "render_freed", "pane": pane.spec.pane, "gen": pane.gen,
                "message": "this render was idle and was freed to make room for other viewers' "
                           "renders; press reset or change a setting to render it again"}))
        snap = sub.latest
        if snap is None:
            # its place: in line for room on the server, else in the queue for a worker
            room = self.ctx.hub.place(job) if job is not None else None
            ahead = room if room is not None else self.ctx.hub.scheduler.ahead(job) if job is not None else None
            if ahead is not None and (ahead, room is not None) != pane.ahead_sent:
                pane.ahead_sent = (ahead, room is not None)
                await ws.send_text(json.dumps({"type": "queue", "pane": pane.spec.pane, "gen": pane.gen,
                                               "ahead": ahead, "room": room is not None}))
            return
        if pane.reference is not None and not pane.reference_sent:
            pane.reference_sent = True
            await ws.send_bytes(P.frame_header(pane=pane.spec.pane, gen=pane.gen, seq=0, width=pane.width,
                                               height=pane.height, spp=0, seconds=0.0,
                                               buffer="reference") + pane.reference)
        if snap.seq != pane.sent_seq:
            pane.sent_seq = snap.seq
            pane.stats_dirty = True
            for layer in sorted(pane.layers, key=lambda n: n != "mean" and n != pane.spec.view.component):
                data = snap.layers.get(layer)
                if data is None:
                    continue    # the job makes a snapshot with it shortly
                await ws.send_bytes(P.frame_header(pane=pane.spec.pane, gen=pane.gen, seq=snap.seq,
                                                   width=snap.width, height=snap.height, spp=snap.spp,
                                                   seconds=snap.seconds, buffer=layer) + data)
        if pane.stats_dirty:
            pane.stats_dirty = False
            await ws.send_text(json.dumps(self._stats(pane, snap), allow_nan=False))

    def _stats(self, pane: Pane, snap) -> dict:
        sub, job = pane.sub, pane.sub.job
        st = snap.stats
        cap = sub.cap()
        points = [p for p in job.history[pane.history_sent:snap.history_len] if p[0] <= cap]
        reset = pane.history_sent == 0
        pane.history_sent = snap.history_len
        if job.error:
            state = "error"
        elif snap.spp >= sub.target_spp:
            state = "done"
        elif sub.paused and snap.spp >= cap:
            state = "paused"
        elif (sub.gate_spp is not None and snap.spp >= sub.gate_spp) or (
                sub.gate_seconds is not None and snap.seconds >= sub.gate_seconds):
            state = "done" if self.target_seconds and snap.seconds >= self.target_seconds else "waiting"
        else:
            state = "rendering"
        return P.clean_json({
            "type": "stats", "pane": pane.spec.pane, "gen": pane.gen, "seq": snap.seq, "spp": snap.spp,
            "target_spp": sub.target_spp, "seconds": snap.seconds,
            "samples_per_second": st.get("samples_per_second"), "rays": st.get("rays"),
            "rel_stderr": st.get("rel_stderr"), "relmse_est": st.get("relmse_est"),
            "relmse": st.get("relmse"), "state": state, "viewers": job.viewers(),
            # a view begun late holds fewer passes while it traces the earlier ones again;
            # a view the memory bound has no room for yet is left out of the frames
            "layer_spp": st.get("layer_spp"), "no_room": sorted(job.no_room) or None,
            "history": points, "history_reset": reset})


def resolve_resolution(sw: int, sh: int, width, height, max_resolution: int) -> tuple[int, int]:
    """The render's size: the scene's (shrunk by a whole factor to fit the cap) or the one
    asked for; a missing side follows the scene's aspect ratio. Over the cap is an error."""
    if width is None and height is None:
        f = max(1, math.ceil(max(sw, sh) / max_resolution))
        return max(1, sw // f), max(1, sh // f)
    if width is None:
        width = max(1, round(height * sw / sh))
    if height is None:
        height = max(1, round(width * sh / sw))
    if width > max_resolution or height > max_resolution:
        raise P.ProtocolError("limit", f"this server renders at most {max_resolution} pixels a "
                              f"side (asked for {width}×{height})")
    return int(width), int(height)
