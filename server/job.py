"""A shared progressive render: one RenderJob, its viewers (Subscriber) and its frames (Snapshot).

A RenderJob owns one renderer.Render. Every pane that watches it is a Subscriber; panes of
any page with the same scene and settings share one job (the Hub finds it, hub.py). A job
renders in slices of passes, stopping exactly at each subscriber's limit (its target spp,
the equal-spp gate of its page, a paused pane's last pass), so that every pane sees the
image at exactly the spp it asked for. After each slice it makes a Snapshot (encoded layers
and statistics) and puts it in each subscriber's one-frame slot: a slow page just finds a
newer snapshot there, never a queue. A job keeps the snapshot of each spp at which one of
its viewers stopped (its target, a paused pane's hold) while a viewer stops there: a pane
that comes later with that target (a follower of a class whose instructor's 1-spp pane
shares its render with a 16-spp one) joins the job and is shown the same frame and numbers,
rather than rendering it again.

Which job gets the next slice, on which worker thread, is the Scheduler's (scheduler.py).
Images do not depend on it: a render's passes are bit-identical however they are grouped
into slices and whichever processes trace them.

Memory: a render holds its film and its latest snapshot (float16 layers), and the snapshots
it keeps; the hub's bound is charged with what it holds (RenderJob.memory). The film holds
from the first pass only what the image and its statistics need (the float64 sums of L and
L², and a gaussian film's weight sums: exact from the first sample); a view's buffers (its
group's: Le, Ld and Li; the bounces; the strategies' parts) begin when a pane first shows
it (Render.start, after the hub has made room: Hub.grow), and the render then traces the
passes before again for them (Render.fill_late, the same samples) before it goes on, so that
the view holds every pass of the image; until then the pane is told how many it holds. A
render waiting to begin is charged first_bytes().

The first frame: the viewer's renders keep every buffer the page can show, and a first pass
with them costs several times one without (the cairn of bench/cairn.py at 512²: about 2 s
against 0.3 s). A large render whose panes show only the image (PREVIEW_PIXELS,
PREVIEW_LAYERS) therefore first traces its pass 0 without the buffers (_preview) and shows
it: the same seed and pass give the same samples, so that frame is the render's own 1-spp
image bit for bit, shown while the render with the buffers traces the same pass again.

FLIP: a pane that shows the FLIP heatmap gets a "flip" layer, the HDR-FLIP error map of the
mean against the reference (renderer.metrics.flip_map, replicated into 3 channels). It costs
about as much as a few passes (0.75 s for 256x256 on one core), so a job computes it at most
every FLIP_INTERVAL seconds, and once more when its viewers stop asking for passes; between
the two a snapshot carries the latest map, made at an spp a little lower.

Threads: a job's Render is touched by one worker at a time (a job is either queued, running
or neither); the event loop changes subscribers only through RenderJob methods, under the
job's condition variable. Lock order: Hub.lock, then a job's condition, then the scheduler's
condition; never the reverse.
"""
from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from renderer import buffer_names, metrics
from renderer.metrics import flip_map

from .protocol import COMPONENT_GROUPS, GROUP_BUFFERS, buffers_for, encode_layer

if TYPE_CHECKING:
    from .hub import Hub

log = logging.getLogger("pathlab.server")

SLICE_SECONDS = 0.15      # aim for a slice (and a snapshot) about this long once a pass is fast
FLIP_INTERVAL = 1.0       # seconds between two FLIP maps of one render
#: a render of at least this many pixels shows its first pass at once from a render without
#: the buffers (a first pass with the viewer's 25 buffers takes several times as long)
PREVIEW_PIXELS = 512 * 512
#: the layers that such a first frame carries (the buffers' views wait for the render's own)
PREVIEW_LAYERS = frozenset({"mean", "stderr"})


@dataclass
class Snapshot:
    seq: int
    spp: int
    seconds: float
    width: int
    height: int
    layers: dict            # layer name -> float16 bytes (H, W, 3)
    stats: dict             # renderer stats and error metrics
    history_len: int        # how many history points existed when it was made


@dataclass(eq=False)
class Subscriber:
    """One pane of one page watching a job. `notify` must be callable from any thread."""
    pane: int
    gen: int
    target_spp: int
    notify: object
    layers: frozenset = frozenset({"mean"})
    paused: bool = False
    hold: int = 0                   # a paused pane renders up to max(hold, step_until)
    step_until: int = 0
    gate_spp: int | None = None     # equal-spp sync of its page
    gate_seconds: float | None = None   # equal-time sync of its page
    latest: Snapshot | None = None
    job: "RenderJob | None" = None

    def limit(self) -> int | float:
        """How far (in passes) this pane wants the render to go now."""
        if self.paused:
            return max(self.hold, self.step_until)
        lim = self.target_spp
        if self.gate_spp is not None:
            lim = min(lim, self.gate_spp)
        return lim

    def cap(self) -> int:
        """The most passes of a snapshot this pane may be shown."""
        return max(self.hold, self.step_until) if self.paused else self.target_spp


def mean_metrics(mean, stderr, reference):
    """rel_stderr and relmse_est, the render's own noise (renderer.metrics.rel_stderr,
    relmse_estimate; NaN below 2 spp); relmse against the reference, or None without one."""
    relmse = None if reference is None else metrics.relmse(mean, reference)
    return metrics.rel_stderr(mean, stderr), metrics.relmse_estimate(mean, stderr), relmse


#: a film's sums held from the first pass, bytes a pixel: L and L² (3 float64 each), and at
#: most a gaussian film's ΣD, ΣD² (float64) and ΣN·D (3 float64)
FIRST_PIXEL_BYTES = 2 * 24 + 40
#: a view's buffer, bytes a pixel: 3 float64 sums
BUFFER_PIXEL_BYTES = 24
#: a snapshot's layer, bytes a pixel: 3 float16
LAYER_PIXEL_BYTES = 6


def first_bytes(width: int, height: int, layers=("mean",)) -> int:
    """What a render holds at its first pass, at most: the film's sums of the image and its
    statistics, and a snapshot of its layers (the buffers of views begin when one is shown)."""
    return width * height * (FIRST_PIXEL_BYTES + LAYER_PIXEL_BYTES * max(1, len(layers)))


def view_buffers(layer: str) -> tuple[str, ...]:
    """The film's buffers a layer needs, begun together with the rest of its group (one
    tracing of the earlier passes fills them all): Le, Ld, Li; the bounces; the strategies'
    parts (the MIS weight views are their ratio)."""
    group = COMPONENT_GROUPS.get(layer)
    if group is None:
        return ()
    return tuple(n for n in buffer_names(GROUP_BUFFERS[group])
                 if n in COMPONENT_GROUPS and not n.startswith("weight_"))


class RenderJob:
    def __init__(self, hub: "Hub", ident: int, key, scene, settings, reference, label=""):
        self.hub = hub
        self.ident = ident
        self.key = key
        self.label = label
        self.scene = scene
        self.settings = settings
        self.buffers = frozenset(settings.buffers)
        self.reference = reference
        #: the bytes its film and latest snapshot hold (the most at its first pass until it
        #: has a Render; then what it holds, set by the worker thread after each change)
        self.film_memory = first_bytes(settings.width, settings.height)
        self.late_passes = 0          # earlier passes the views begun late still miss
        self.no_room: set[str] = set()   # views that could not begin: the bound had no room
        self.cond = threading.Condition()
        self.subs: list[Subscriber] = []
        self.cancelled = False
        self.evicted = False         # freed to make room for other renders
        self.refresh = False
        self.render = None
        self.spp = 0                 # passes in the latest snapshot
        self.rendering_to = 0        # passes when the slice under way is done
        self.seconds = 0.0
        self.pass_seconds = None     # running estimate of one pass's time
        self.seq = 0
        self.latest: Snapshot | None = None
        self.kept: dict[int, Snapshot] = {}   # spp -> the snapshot where a viewer stopped
        self.kept_bytes = 0
        self.history: list[list] = []  # [spp, seconds, rel_stderr, relmse_est, relmse]
        self.error: str | None = None
        self.vtime = 0.0             # render time had, for the scheduler's order
        self.longest_slice = 0.0     # seconds
        self.last_active = time.monotonic()
        self.finished = threading.Event()
        self.admitted = True         # False while it waits in line for room (Hub.line)
        self.flip = None             # (spp, encoded map, time.monotonic() when made)

    @property
    def memory(self) -> int:
        """Bytes held: the film and its latest snapshot (film_memory), and the kept snapshots."""
        return self.film_memory + self.kept_bytes

    # -- called from the event loop ---------------------------------------------------------
    def add(self, sub: Subscriber):
        with self.cond:
            self.subs.append(sub)
            sub.job = self
            self._offer(sub, self.latest)
            if self.latest is not None and not sub.layers <= self.latest.layers.keys():
                self.refresh = True
        self.hub.scheduler.wake(self)

    def remove(self, sub: Subscriber, keep: bool = False) -> bool:
        """Drop a subscriber; returns True (and stops the job) when it was the last, unless
        `keep` and the job has a frame to come back to (it then waits, idle, for a viewer)."""
        with self.cond:
            if sub in self.subs:
                self.subs.remove(sub)
            last = not self.subs and not (keep and self.latest is not None and self.error is None)
            if last:
                self.cancelled = True
                if self.render is not None:
                    self.render.cancel()
            self._prune_kept()
        self.hub.scheduler.wake(self)
        return last

    def update(self, sub: Subscriber, **fields):
        """Change a subscriber's scheduling fields (target_spp, paused, gates, layers, ...)."""
        with self.cond:
            if "paused" in fields and fields["paused"] and not sub.paused:
                sub.hold = self.rendering_to
            changed = False
            for name, value in fields.items():
                if getattr(sub, name) != value:
                    setattr(sub, name, value)
                    changed = True
            if not changed:
                return
            self._prune_kept()
            if self.latest is not None:
                if not sub.layers <= self.latest.layers.keys():
                    self.refresh = True
                self._offer(sub, self.latest)
        self.hub.scheduler.wake(self)

    def step(self, sub: Subscriber):
        """Pause the pane and render exactly one more pass for it."""
        with self.cond:
            base = max(self.rendering_to, sub.step_until, sub.hold)
            if not sub.paused:
                sub.paused = True
                sub.hold = self.rendering_to
            sub.step_until = base + 1
        self.hub.scheduler.wake(self)

    def viewers(self) -> int:
        with self.cond:
            return len(self.subs)

    def joinable(self, key, buffers, target_spp) -> bool:
        """Can a viewer of `target_spp` be served: the render has not passed it, or its
        frame at that spp is kept."""
        with self.cond:
            return (self.key == key and buffers <= self.buffers and not self.cancelled
                    and self.error is None and (self.rendering_to <= target_spp
                                                or target_spp in self.kept))

    def stop(self, evicted: bool = False):
        with self.cond:
            self.cancelled = True
            self.evicted = evicted
            if self.render is not None:
                self.render.cancel()
            notify = [s.notify for s in self.subs] if evicted else []
        self.hub.scheduler.wake(self)
        for f in notify:
            f()

    def idle(self) -> bool:
        """Has a frame and no viewer wants more passes now (all done, or paused)."""
        with self.cond:
            return (not self.cancelled and self.latest is not None and not self.refresh
                    and self._plan() == 0 and self.late_passes == 0)

    def describe(self) -> dict:
        with self.cond:
            return {"id": self.ident, "label": self.label, "width": self.settings.width,
                    "height": self.settings.height, "spp": self.spp,
                    "target_spp": max((s.target_spp for s in self.subs), default=0),
                    "viewers": len(self.subs), "seconds": round(self.seconds, 3),
                    "memory_mib": round(self.memory / 2**20, 3), "error": self.error,
                    "state": ("error" if self.error else "kept" if not self.subs and self.latest is not None
                              else "idle" if self.latest is not None
                              and self._plan() == 0 else "rendering" if self.latest else "waiting")}

    # -- run by a worker thread -------------------------------------------------------------
    def _offer(self, sub: Subscriber, snap: Snapshot | None):
        """Put snap in the subscriber's slot, or, past its cap, the kept snapshot of its cap."""
        if snap is not None and snap.spp > sub.cap():
            snap = self.kept.get(sub.cap())
        if snap is not None and snap.spp <= sub.cap() and (sub.latest is None or snap.seq > sub.latest.seq):
            sub.latest = snap

    def _keep(self, snap: Snapshot):
        """Keep snap if a viewer stops at its spp (called holding the condition)."""
        if any(s.cap() == snap.spp for s in self.subs) and snap.spp not in self.kept:
            self.kept[snap.spp] = snap
            self.kept_bytes += sum(len(b) for b in snap.layers.values())

    def _prune_kept(self):
        """Forget the kept snapshots at which no viewer stops any more (holding the condition)."""
        caps = {s.cap() for s in self.subs}
        for spp in [k for k in self.kept if k not in caps]:
            snap = self.kept.pop(spp)
            self.kept_bytes -= sum(len(b) for b in snap.layers.values())

    def _plan(self) -> int:
        """Passes to render now: up to the nearest limit above the current count."""
        limits = []
        for s in self.subs:
            lim = s.limit()
            if (not s.paused and s.gate_seconds is not None and self.seconds >= s.gate_seconds):
                lim = min(lim, self.spp)
            if lim > self.spp:
                limits.append(lim)
        if not limits:
            return 0
        n = min(limits) - self.spp
        if self.pass_seconds is None:
            return 1
        # grow geometrically at first (1, 2, 4, ... passes), then slices of ~SLICE_SECONDS
        n = min(n, max(1, self.spp), max(1, int(SLICE_SECONDS / max(self.pass_seconds, 1e-6))))
        gates = [s.gate_seconds for s in self.subs if s.gate_seconds is not None and not s.paused]
        if gates:
            n = min(n, max(1, int((min(gates) - self.seconds) / max(self.pass_seconds, 1e-6))))
        return int(n)

    def notify_all(self):
        with self.cond:
            notify = [s.notify for s in self.subs]
        for f in notify:
            f()

    def run_slice(self) -> bool:
        """One slice: create the Render if needed, render the planned passes, snapshot.
        Returns whether the job goes on (False: it was stopped or failed, and is closed)."""
        try:
            if self.cancelled:
                return self._close()
            if self.render is None and self.latest is None and self._preview():
                return True
            if self.render is None:
                r = self.hub.render_factory(self.scene, self.settings)
                with self.cond:
                    self.render = r
                if self.cancelled:
                    return self._close()
            r = self.render
            with self.cond:
                layers = set().union(*(s.layers for s in self.subs)) if self.subs else {"mean"}
            self._start_views(r, layers)
            fill = r.late_passes
            with self.cond:
                n = 0 if fill else self._plan()
                if not (n or fill or self.refresh or self.cancelled):
                    return True
                self.refresh = False
                self.rendering_to = self.spp + n
            if self.cancelled:
                return self._close()
            if fill:
                # the views begun late first trace the passes they miss, a slice at a time
                per = self.pass_seconds or SLICE_SECONDS
                r.workers = self.hub.scheduler.lease_for(self)
                r.fill_late(min(fill, max(1, int(SLICE_SECONDS / max(per, 1e-6)))))
            if n:
                r.workers = self.hub.scheduler.lease_for(self)
                t0 = time.perf_counter()
                done = r.step(n)
                dt = time.perf_counter() - t0
                if done:
                    per = dt / done
                    self.pass_seconds = per if self.pass_seconds is None else 0.5 * (self.pass_seconds + per)
            if self.cancelled:
                return self._close()
            snap = self._snapshot(r, layers)
            with self.cond:
                self.late_passes = r.late_passes
                self.film_memory = r.memory + sum(len(b) for b in snap.layers.values())
                self.latest = snap
                self.spp = snap.spp
                self.rendering_to = snap.spp
                self.seconds = snap.seconds
                self.last_active = time.monotonic()
                self._keep(snap)
                for s in self.subs:
                    self._offer(s, snap)
                notify = [s.notify for s in self.subs]
            for f in notify:
                f()
            if self.hub.line and self.idle():      # its room may go to a render waiting in line
                self.hub.admit()
            return True
        except Exception as e:  # a crash in the renderer ends this render, not the server
            log.exception("render %s failed", self.label or self.ident)
            msg = str(e).strip().splitlines()[0] if str(e).strip() else ""
            with self.cond:
                self.error = f"{type(e).__name__}: {msg}" if msg else type(e).__name__
                notify = [s.notify for s in self.subs]
            for f in notify:
                f()
            return self._close()

    def _preview(self) -> bool:
        """Show pass 0 traced without the buffers, when the render is large and its panes
        show only PREVIEW_LAYERS (see the module docstring). Whether it was shown."""
        with self.cond:
            layers = set().union(*(s.layers for s in self.subs)) if self.subs else {"mean"}
            if not (self.buffers and layers <= PREVIEW_LAYERS and self._plan() > 0
                    and self.settings.width * self.settings.height >= PREVIEW_PIXELS):
                return False
        r = self.hub.render_factory(self.scene, self.settings.replace(buffers=()))
        try:
            r.workers = self.hub.scheduler.lease_for(self)
            if self.cancelled or r.step(1) < 1:
                return False
            snap = self._snapshot(r, layers, record=False)
        finally:
            r.close()
        with self.cond:
            # job.spp stays 0: the render's own pass 0 (with the buffers) is still to come
            self.latest = snap
            self.last_active = time.monotonic()
            for s in self.subs:
                self._offer(s, snap)
            notify = [s.notify for s in self.subs]
        for f in notify:
            f()
        return True

    def wants_slice(self) -> bool:
        with self.cond:
            return self.cancelled or self.refresh or self.late_passes > 0 or self._plan() > 0

    def _start_views(self, r, layers):
        """Let the film hold the buffers of the views shown that it does not hold yet, when
        the hub has room for them (Hub.grow frees idle renders for it); a view without room
        is left out of the frames and its panes are told (no_room), and tried again at the
        next slice."""
        names = {n for layer in layers for n in view_buffers(layer)}
        new = sorted(n for n in names if n in buffer_names(self.settings.buffers)
                     and not r.holds(n))
        room = set()
        if new:
            w, h = self.settings.width, self.settings.height
            need = w * h * (BUFFER_PIXEL_BYTES * len(new) + 8)     # (+ a gaussian film's ΣD of them)
            if self.hub.grow(self, need):
                r.start(new)
                with self.cond:
                    snapshot = sum(len(b) for b in self.latest.layers.values()) if self.latest else 0
                    self.film_memory = r.memory + snapshot
            else:
                room = set(new)
        with self.cond:
            self.no_room = room

    def _close(self) -> bool:
        """Close the Render and leave the hub (called holding no lock: it takes Hub.lock)."""
        if self.render is not None:
            try:
                self.render.close()
            except Exception:
                log.exception("closing render %s", self.ident)
            self.render = None
        self.hub.discard(self)
        self.finished.set()
        return False

    def _snapshot(self, r, layers, record: bool = True) -> Snapshot:
        stats = dict(r.stats)
        spp = int(r.spp)
        mean = r.mean()
        stderr = r.stderr()
        images = {"mean": mean, "stderr": stderr}
        encoded = {}
        for name in layers:
            if name in images:
                encoded[name] = encode_layer(images[name])
            elif (name != "total" and name in COMPONENT_GROUPS and set(buffers_for(name)) <= self.buffers
                  and r.holds(name)):
                encoded[name] = encode_layer(r.buffer(name))
                if r.buffer_spp(name) < spp:
                    stats.setdefault("layer_spp", {})[name] = r.buffer_spp(name)
        if "flip" in layers and self.reference is not None:
            encoded["flip"] = self._flip(mean, spp)
        rel_stderr = relmse_est = relmse = None
        if spp >= 1:
            rel_stderr, relmse_est, relmse = mean_metrics(mean, stderr, self.reference)
        if spp < 2:     # no variance estimate from a single sample
            rel_stderr = relmse_est = None
        stats.update(rel_stderr=rel_stderr, relmse_est=relmse_est, relmse=relmse)
        seconds = float(stats.get("seconds", 0.0))
        if record and spp > (self.history[-1][0] if self.history else 0):
            self.history.append([spp, seconds, rel_stderr, relmse_est, relmse])
        self.seq += 1
        h, w = mean.shape[:2]
        return Snapshot(self.seq, spp, seconds, w, h, encoded, stats, len(self.history))

    def _flip(self, mean, spp: int) -> bytes:
        """The FLIP layer: a new map when the last is FLIP_INTERVAL old, or stale and no
        viewer wants more passes now; else the last one."""
        with self.cond:
            last_slice = not any(s.limit() > spp for s in self.subs)
        now = time.monotonic()
        if self.flip is None or (self.flip[0] != spp and (
                last_slice or now - self.flip[2] >= FLIP_INTERVAL)):
            error = flip_map(mean, self.reference)
            self.flip = (spp, encode_layer(np.repeat(error[..., None], 3, axis=-1)), now)
        return self.flip[1]
