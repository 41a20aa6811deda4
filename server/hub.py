"""All the shared renders of a server: found or made for each pane, bounded in count and memory.

A pane's settings name a render (a RenderJob, job.py); panes of any page with the same scene
and settings share one, which the Hub finds or makes (Hub.swap), and the Scheduler
(scheduler.py) gives each a fair share of the worker threads.

Going back: a render that a page's pane leaves for other settings (or a pane removed) is
kept, idle, with its film and its last frame (Recent: a page's last KEEP_RECENT renders), so
that a setting it returns to continues where it was (DI off, then on again, finds its 593
spp). A kept render is the first to go at the bounds, and goes with its page.

Memory: a render holds its film and one snapshot and the snapshots it keeps
(RenderJob.memory: what it holds; a render waiting to begin is charged job.first_bytes, its
first pass's), and a view's buffers come when a pane first shows it, after Hub.grow has made
room for them. The Hub holds at most `max_renders` jobs and `max_memory` bytes of them; at either
bound the job idle the longest (every viewer has its spp, or is paused) is freed and its
viewers are told (`evicted`), the kept ones that nobody watches first; if every job is
rendering for someone, a new one waits in line (Hub.line: its viewers are told their place)
and comes in, in order, when a render ends or goes idle. Only a render larger than the
memory bound is refused (RenderLimit).

Threads: lock order Hub.lock, then a job's condition, then the scheduler's condition; never
the reverse.
"""
from __future__ import annotations

import itertools
import threading
import time

import renderer

from .job import RenderJob, Subscriber, first_bytes
from .scheduler import Scheduler, cpu_cores

KEEP_RECENT = 8           # renders a page has left and may come back to


class RenderLimit(Exception):
    pass


def worker_render(scene, settings):
    """A job's Render: its passes are traced in a worker process (renderer.workers), so that
    the renders that the worker threads run side by side do not queue for one GIL."""
    return renderer.Render(scene, settings, parallel="processes", held=())


class Recent:
    """The renders a page has left, newest last: kept for it to come back to (at most `size`;
    the hub frees them first at its bounds, and they go with the page)."""

    def __init__(self, size: int = KEEP_RECENT):
        self.size = size
        self.jobs: list[RenderJob] = []

    def add(self, job: RenderJob) -> list[RenderJob]:
        """Keep job; returns the older ones it pushes out."""
        if job in self.jobs:
            self.jobs.remove(job)
        self.jobs.append(job)
        out, self.jobs = self.jobs[:-self.size], self.jobs[-self.size:]
        return out


class Hub:
    """All render jobs of a server: at most max_renders of them and max_memory bytes held
    (create_app gives ServerConfig's)."""

    def __init__(self, max_renders: int, render_factory=None, *, workers: int | None = None,
                 max_memory: int):
        self.max_renders = max_renders
        self.max_memory = max_memory
        self.render_factory = render_factory or worker_render
        self.scheduler = Scheduler(workers or cpu_cores())
        self.lock = threading.Lock()
        self.jobs: list[RenderJob] = []
        self.line: list[RenderJob] = []        # jobs waiting for room, first come first
        self.evictions = 0
        self._ids = itertools.count(1)

    def swap(self, old: Subscriber | None, new: Subscriber, key, scene, settings, reference,
             candidates=None, label="", recent: Recent | None = None) -> RenderJob:
        """Atomically move a pane from `old` (or nothing) to a job for key: an existing one with
        the buffers needed (only among `candidates` when given), else a new one, which waits in
        line until the bounds have room for it. The job left is kept among `recent` when
        given. RenderLimit (and nothing changed) for a render larger than the memory bound."""
        buffers = frozenset(settings.buffers)
        with self.lock:
            pool = self.jobs if candidates is None else [j for j in self.jobs if j in candidates]
            job = next((j for j in pool if j.joinable(key, buffers, new.target_spp)), None)
            if job is None:
                need = first_bytes(settings.width, settings.height, new.layers)
                if need > self.max_memory:
                    raise RenderLimit(f"this render needs {need / 2**20:.0f} MiB, more than the "
                                      f"{self.max_memory / 2**20:.0f} MiB the server keeps for renders: "
                                      "choose a lower resolution or fewer layers")
                job = RenderJob(self, next(self._ids), key, scene, settings, reference, label)
                job.admitted = False
                self.jobs.append(job)
                self.line.append(job)
            job.add(new)            # before leaving `old`, which may be a viewer of the same job
            if old is not None:
                self._leave_locked(old, recent)
            self._admit_locked()
            return job

    def _room_locked(self, need: int, growing: RenderJob | None = None) -> list[RenderJob] | None:
        """The idle jobs to free so that one more job of `need` bytes fits (or, `growing`, a
        job held grows by `need`: the count stays), the kept ones that nobody watches first,
        then the longest idle; None if it does not fit now."""
        held = [j for j in self.jobs if j.admitted]
        count, memory = len(held), sum(j.memory for j in held)
        # idle whether or not a worker still holds it: after its last frame a job stays in
        # the scheduler's hands a moment, and stopping it there is safe (run_slice checks)
        idle = sorted((j for j in held if j.idle() and j is not growing),
                      key=lambda j: (j.viewers() > 0, j.last_active))
        victims = []
        while (growing is None and count >= self.max_renders) or memory + need > self.max_memory:
            if not idle:
                return None
            victim = idle.pop(0)
            victims.append(victim)
            count, memory = count - 1, memory - victim.memory
        return victims

    def grow(self, job: RenderJob, need: int) -> bool:
        """Make room for a held job to hold `need` bytes more (a view's buffers), freeing idle
        renders as for a new one; False (nothing freed) when it does not fit now."""
        with self.lock:
            if job not in self.jobs:
                return False
            victims = self._room_locked(need, growing=job)
            if victims is None:
                return False
            for victim in victims:
                self.jobs.remove(victim)
                self.evictions += 1
                victim.stop(evicted=True)
            return True

    def admit(self):
        """Let in the renders waiting in line that fit now (a render went idle)."""
        with self.lock:
            self._admit_locked()

    def _admit_locked(self):
        """The renders waiting in line come in, in order, while the bounds have room for the
        first (freeing idle ones); those left are told their new place."""
        moved = False
        while self.line:
            job = self.line[0]
            if job.cancelled or job not in self.jobs:
                self.line.pop(0)
                continue
            victims = self._room_locked(job.memory)
            if victims is None:
                break
            for victim in victims:
                self.jobs.remove(victim)
                self.evictions += 1
                victim.stop(evicted=True)
            self.line.pop(0)
            job.admitted = True
            moved = True
            self.scheduler.wake(job)
        if moved:
            for job in self.line:
                job.notify_all()

    def place(self, job: RenderJob) -> int | None:
        """How many renders wait in line for room before this one (None: it is not waiting)."""
        with self.lock:
            return self.line.index(job) if job in self.line else None

    def leave(self, sub: Subscriber, recent: Recent | None = None):
        """A pane leaves its job (kept among `recent` when given and it was the last viewer)."""
        with self.lock:
            self._leave_locked(sub, recent)
            self._admit_locked()

    def _leave_locked(self, sub: Subscriber, recent: Recent | None = None):
        job = sub.job
        if job is None:
            return
        if job.remove(sub, keep=recent is not None):
            if job in self.jobs:
                self.jobs.remove(job)
            if job in self.line:
                self.line.remove(job)
        elif recent is not None and job.viewers() == 0 and job in self.jobs:
            for older in recent.add(job):
                self._release_locked(older)

    def forget(self, recent: Recent):
        """A page has gone: free the renders it kept that nobody watches."""
        with self.lock:
            for job in recent.jobs:
                self._release_locked(job)
            recent.jobs.clear()
            self._admit_locked()

    def _release_locked(self, job: RenderJob):
        if job in self.jobs and job.viewers() == 0:
            self.jobs.remove(job)
            job.stop()

    def discard(self, job: RenderJob):
        with self.lock:
            if job in self.jobs:
                self.jobs.remove(job)
            self._admit_locked()

    def active(self) -> int:
        """The renders held (let in; not those waiting in line for room)."""
        with self.lock:
            return sum(1 for j in self.jobs if j.admitted)

    def watched(self) -> int:
        """The renders some pane watches (the others are kept for a page to come back to)."""
        with self.lock:
            return sum(1 for j in self.jobs if j.viewers())

    def memory(self) -> int:
        """Bytes held by the renders let in (those waiting in line hold nothing yet)."""
        with self.lock:
            return sum(j.memory for j in self.jobs if j.admitted)

    def describe(self) -> list[dict]:
        with self.lock:
            jobs = list(self.jobs)
        out = []
        for j in jobs:
            d = j.describe()
            d["ahead"] = self.scheduler.ahead(j)
            d["in_line"] = self.place(j)
            out.append(d)
        return out

    def shutdown(self, timeout: float = 10.0):
        with self.lock:
            jobs = list(self.jobs)
            self.jobs.clear()
        for j in jobs:
            j.stop()
        deadline = time.monotonic() + timeout
        for j in jobs:
            j.finished.wait(max(0.0, deadline - time.monotonic()))
        self.scheduler.close()


def next_milestone(spp: int) -> int:
    """The equal-spp sync points: 1, 2, 3, 4, 6, 8, 12, 16, 24, 32, ... (≈ ×1.5 apart)."""
    if spp < 1:
        return 1
    p = 1 << (spp.bit_length() - 1)       # largest power of two ≤ spp
    if spp < p + p // 2:
        return max(p + p // 2, spp + 1)
    return 2 * p
