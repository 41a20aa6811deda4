"""Shared progressive renders, each run by its own worker thread.

A RenderJob owns one renderer.Render. Every pane that watches it is a Subscriber; panes of
any page with the same scene and settings share one job. The job thread renders in chunks of
passes, stopping exactly at each subscriber's limit (its target spp, the equal-spp gate of its
page, a paused pane's last pass), so that every pane sees the image at exactly the spp it
asked for. After each chunk it makes a Snapshot (encoded layers and statistics) and puts it in
each subscriber's one-frame slot: a slow page just finds a newer snapshot there, never a queue.

Threads: the job thread alone touches its Render; the event loop changes subscribers only
through RenderJob methods, under the job's condition variable. Lock order: Hub.lock before a
job's condition, never the reverse.
"""
from __future__ import annotations

import itertools
import logging
import threading
import time
from dataclasses import dataclass

import numpy as np

import renderer

from .protocol import COMPONENT_GROUPS, buffers_for, encode_layer

log = logging.getLogger("pathlab.server")

CHUNK_SECONDS = 0.15      # aim for a snapshot about this often once a pass is fast
THREAD_PREFIX = "pathlab-render-"


class RenderLimit(Exception):
    pass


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
    """rel_stderr: mean of stderr / sqrt(mean² + 0.01) (NaN below 2 spp); relmse_est: the
    relMSE that this variance alone implies, mean(stderr² / (mean² + 0.01)); relmse: against
    the reference, mean((x - r)² / (r² + 0.01)), or None without one."""
    m = mean.astype(np.float64)
    s = stderr.astype(np.float64)
    denom = m * m + 0.01
    rel_stderr = float(np.mean(s / np.sqrt(denom)))
    relmse_est = float(np.mean(s * s / denom))
    relmse = None
    if reference is not None:
        r = reference.astype(np.float64)
        relmse = float(np.mean((m - r) ** 2 / (r * r + 0.01)))
    return rel_stderr, relmse_est, relmse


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
        self.cond = threading.Condition()
        self.subs: list[Subscriber] = []
        self.cancelled = False
        self.refresh = False
        self.render = None
        self.spp = 0                 # passes in the latest snapshot
        self.rendering_to = 0        # passes when the chunk under way is done
        self.seconds = 0.0
        self.pass_seconds = None     # running estimate of one pass's time
        self.seq = 0
        self.latest: Snapshot | None = None
        self.history: list[list] = []  # [spp, seconds, rel_stderr, relmse_est, relmse]
        self.error: str | None = None
        self.finished = threading.Event()
        self.thread = threading.Thread(target=self._run, name=f"{THREAD_PREFIX}{ident}", daemon=True)

    # -- called from the event loop ---------------------------------------------------------
    def add(self, sub: Subscriber):
        with self.cond:
            self.subs.append(sub)
            sub.job = self
            self._offer(sub, self.latest)
            if self.latest is not None and not sub.layers <= self.latest.layers.keys():
                self.refresh = True
            self.cond.notify_all()

    def remove(self, sub: Subscriber) -> bool:
        """Drop a subscriber; returns True (and stops the job) when it was the last."""
        with self.cond:
            if sub in self.subs:
                self.subs.remove(sub)
            if not self.subs:
                self._stop_locked()
                return True
            self.cond.notify_all()
            return False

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
            if self.latest is not None:
                if not sub.layers <= self.latest.layers.keys():
                    self.refresh = True
                self._offer(sub, self.latest)
            self.cond.notify_all()

    def step(self, sub: Subscriber):
        """Pause the pane and render exactly one more pass for it."""
        with self.cond:
            base = max(self.rendering_to, sub.step_until, sub.hold)
            if not sub.paused:
                sub.paused = True
                sub.hold = self.rendering_to
            sub.step_until = base + 1
            self.cond.notify_all()

    def viewers(self) -> int:
        with self.cond:
            return len(self.subs)

    def joinable(self, key, buffers, target_spp) -> bool:
        with self.cond:
            return (self.key == key and buffers <= self.buffers and not self.cancelled
                    and self.error is None and self.rendering_to <= target_spp)

    def stop(self):
        with self.cond:
            self._stop_locked()

    def _stop_locked(self):
        self.cancelled = True
        if self.render is not None:
            self.render.cancel()
        self.cond.notify_all()

    # -- the worker thread ------------------------------------------------------------------
    def _offer(self, sub: Subscriber, snap: Snapshot | None):
        if snap is not None and snap.spp <= sub.cap() and (sub.latest is None or snap.seq > sub.latest.seq):
            sub.latest = snap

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
        # grow geometrically at first (1, 2, 4, ... passes), then chunks of ~CHUNK_SECONDS
        n = min(n, max(1, self.spp), max(1, int(CHUNK_SECONDS / max(self.pass_seconds, 1e-6))))
        gates = [s.gate_seconds for s in self.subs if s.gate_seconds is not None and not s.paused]
        if gates:
            n = min(n, max(1, int((min(gates) - self.seconds) / max(self.pass_seconds, 1e-6))))
        return int(n)

    def _run(self):
        r = None
        slot = False
        try:
            # a replaced render stops only after the pass under way: until it has, the new
            # one waits here, so that no more than max_renders renders use CPU and memory
            while not (slot := self.hub.slots.acquire(timeout=0.05)):
                if self.cancelled:
                    return
            r = self.hub.render_factory(self.scene, self.settings)
            with self.cond:
                self.render = r
                if self.cancelled:
                    return
            while True:
                with self.cond:
                    while True:
                        if self.cancelled:
                            return
                        n = self._plan()
                        if n or self.refresh:
                            break
                        self.cond.wait()
                    self.refresh = False
                    self.rendering_to = self.spp + n
                    layers = set().union(*(s.layers for s in self.subs)) if self.subs else {"mean"}
                if n:
                    t0 = time.perf_counter()
                    done = r.step(n)
                    dt = time.perf_counter() - t0
                    if done:
                        per = dt / done
                        self.pass_seconds = per if self.pass_seconds is None else 0.5 * (self.pass_seconds + per)
                if self.cancelled:
                    return
                snap = self._snapshot(r, layers)
                with self.cond:
                    self.latest = snap
                    self.spp = snap.spp
                    self.rendering_to = snap.spp
                    self.seconds = snap.seconds
                    for s in self.subs:
                        self._offer(s, snap)
                    notify = [s.notify for s in self.subs]
                for f in notify:
                    f()
        except Exception as e:  # a crash in the renderer ends this render, not the server
            log.exception("render %s failed", self.label or self.ident)
            msg = str(e).strip().splitlines()[0] if str(e).strip() else ""
            with self.cond:
                self.error = f"{type(e).__name__}: {msg}" if msg else type(e).__name__
                notify = [s.notify for s in self.subs]
            for f in notify:
                f()
        finally:
            if r is not None:
                try:
                    r.close()
                except Exception:
                    log.exception("closing render %s", self.ident)
            if slot:
                self.hub.slots.release()
            self.hub._discard(self)
            self.finished.set()

    def _snapshot(self, r, layers) -> Snapshot:
        stats = dict(r.stats)
        spp = int(r.spp)
        mean = r.mean()
        stderr = r.stderr()
        images = {"mean": mean, "stderr": stderr}
        encoded = {}
        for name in layers:
            if name in images:
                encoded[name] = encode_layer(images[name])
            elif name != "total" and name in COMPONENT_GROUPS and set(buffers_for(name)) <= self.buffers:
                encoded[name] = encode_layer(r.buffer(name))
        rel_stderr = relmse_est = relmse = None
        if spp >= 1:
            rel_stderr, relmse_est, relmse = mean_metrics(mean, stderr, self.reference)
        if spp < 2:     # no variance estimate from a single sample
            rel_stderr = relmse_est = None
        stats.update(rel_stderr=rel_stderr, relmse_est=relmse_est, relmse=relmse)
        seconds = float(stats.get("seconds", 0.0))
        if spp > (self.history[-1][0] if self.history else 0):
            self.history.append([spp, seconds, rel_stderr, relmse_est, relmse])
        self.seq += 1
        h, w = mean.shape[:2]
        return Snapshot(self.seq, spp, seconds, w, h, encoded, stats, len(self.history))


class Hub:
    """All render jobs of a server, with the cap on how many may exist at once."""

    def __init__(self, max_renders: int = 4, render_factory=None):
        self.max_renders = max_renders
        self.render_factory = render_factory or renderer.Render
        #: held by a job thread while it has a Render: jobs that were cancelled but are still
        #: finishing a pass count too, so a burst of changes cannot pile renders up
        self.slots = threading.BoundedSemaphore(max(1, max_renders))
        self.lock = threading.Lock()
        self.jobs: list[RenderJob] = []
        self._ids = itertools.count(1)

    def swap(self, old: Subscriber | None, new: Subscriber, key, scene, settings, reference,
             candidates=None, label="") -> RenderJob:
        """Atomically move a pane from `old` (or nothing) to a job for key: an existing one with
        the buffers needed (only among `candidates` when given), else a new one if the cap
        allows (counting the slot that leaving `old` frees). On RenderLimit nothing changed."""
        buffers = frozenset(settings.buffers)
        with self.lock:
            pool = self.jobs if candidates is None else [j for j in self.jobs if j in candidates]
            job = next((j for j in pool if j.joinable(key, buffers, new.target_spp)), None)
            if job is None:
                frees = old is not None and old.job in self.jobs and old.job.viewers() == 1
                if len(self.jobs) - frees >= self.max_renders:
                    raise RenderLimit(f"the server runs at most {self.max_renders} renders at once")
                job = RenderJob(self, next(self._ids), key, scene, settings, reference, label)
                self.jobs.append(job)
                job.thread.start()
            job.add(new)            # before leaving `old`, which may be a viewer of the same job
            if old is not None:
                self._leave_locked(old)
            return job

    def leave(self, sub: Subscriber):
        with self.lock:
            self._leave_locked(sub)

    def _leave_locked(self, sub: Subscriber):
        job = sub.job
        if job is not None and job.remove(sub) and job in self.jobs:
            self.jobs.remove(job)

    def _discard(self, job: RenderJob):
        with self.lock:
            if job in self.jobs:
                self.jobs.remove(job)

    def active(self) -> int:
        with self.lock:
            return len(self.jobs)

    def shutdown(self, timeout: float = 10.0):
        with self.lock:
            jobs = list(self.jobs)
            self.jobs.clear()
        for j in jobs:
            j.stop()
        deadline = time.monotonic() + timeout
        for j in jobs:
            j.thread.join(max(0.0, deadline - time.monotonic()))


def next_milestone(spp: int) -> int:
    """The equal-spp sync points: 1, 2, 3, 4, 6, 8, 12, 16, 24, 32, ... (≈ ×1.5 apart)."""
    if spp < 1:
        return 1
    p = 1 << (spp.bit_length() - 1)       # largest power of two ≤ spp
    if spp < p + p // 2:
        return max(p + p // 2, spp + 1)
    return 2 * p
