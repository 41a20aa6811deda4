"""The fair scheduler: a fixed pool of worker threads, time-sliced over the renders.

The Scheduler runs every job that wants passes on at most `workers` threads (the cores, each
render single-threaded, its passes traced by a worker process of its own while the slice
runs: hub.worker_render), one slice (about job.SLICE_SECONDS) at a time. Jobs that have no
frame yet go first, in the order they came; the others by the render time they have had,
least first, so that every render progresses at the same rate of CPU time however many there
are. A job that wakes up after idling starts at the least time of the others, not at its own
(it cannot claim the time it did not use). A render that runs alone (no other running or
waiting) traces its slice on as many worker processes as there are cores
(Scheduler.lease_for). Images do not depend on any of this: a render's passes are
bit-identical however they are grouped into slices and whichever processes trace them.
"""
from __future__ import annotations

import itertools
import os
import threading
import time
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .job import RenderJob

THREAD_PREFIX = "pathlab-render-"
LINGER_SECONDS = 1.0      # an idle worker thread waits this long for work, then ends


def cpu_cores() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


class Scheduler:
    """At most `workers` threads run slices of the jobs that want passes (see the module
    docstring for the order). Worker threads start when there is more work than running
    workers and end after LINGER_SECONDS without work, so an idle server has none."""

    def __init__(self, workers: int):
        self.workers = max(1, workers)
        self.cond = threading.Condition()
        self.ready: list[RenderJob] = []
        self.running: set[RenderJob] = set()
        self.rewake: set[RenderJob] = set()     # woken while running: queue it again after
        self.alive = 0
        self.closed = False
        self.most_running = 0                   # the most slices ever run at once
        self._names = itertools.count(1)

    @staticmethod
    def _key(job: RenderJob):
        if job.cancelled:
            return (0, 0.0)                     # closing a render frees its memory: first
        if job.latest is None:
            return (1, job.ident)               # no frame yet: in the order they came
        return (2, job.vtime)                   # the least render time had

    def wake(self, job: RenderJob):
        """The job may want a slice (or closing): queue it unless queued or running (or
        waiting in line for room: it has no render yet, and one that leaves the line is done)."""
        if not job.admitted:
            if job.cancelled:
                job.finished.set()
            return
        with self.cond:
            if job in self.running:
                self.rewake.add(job)
                return
            if job in self.ready or job.finished.is_set():
                return
            others = [j.vtime for j in self.ready + list(self.running) if j.latest is not None]
            if others:
                job.vtime = max(job.vtime, min(others))
            self.ready.append(job)
            if self.alive - len(self.running) < len(self.ready) and self.alive < self.workers:
                self.alive += 1
                threading.Thread(target=self._work, name=f"{THREAD_PREFIX}{next(self._names)}",
                                 daemon=True).start()
            self.cond.notify()

    def lease_for(self, job: RenderJob) -> int:
        """How many worker processes a slice of `job` may lease: its own threads, or every
        core while no other render runs or waits (a lone render, a first frame above all,
        then traces on the idle cores too; its image does not depend on it)."""
        with self.cond:
            alone = self.running <= {job} and not self.ready
        return max(job.settings.threads or 1, cpu_cores() if alone else 1)

    def ahead(self, job: RenderJob) -> int | None:
        """How many queued renders get a slice before this one, which has no frame yet."""
        with self.cond:
            if job not in self.ready or job.latest is not None:
                return None
            k = self._key(job)
            return sum(1 for j in self.ready if self._key(j) < k)

    def _next(self) -> RenderJob | None:
        with self.cond:
            while not self.ready:
                if self.closed or not self.cond.wait(LINGER_SECONDS) and not self.ready:
                    self.alive -= 1
                    return None
            job = min(self.ready, key=self._key)
            self.ready.remove(job)
            self.running.add(job)
            self.most_running = max(self.most_running, len(self.running))
            waiting = [j for j in self.ready if j.latest is None] if job.latest is None else []
        for j in waiting:            # their place in the queue changed
            j.notify_all()
        return job

    def _work(self):
        while (job := self._next()) is not None:
            t0 = time.perf_counter()
            goes_on = job.run_slice()
            dt = time.perf_counter() - t0
            again = goes_on and job.wants_slice()
            with self.cond:
                self.running.discard(job)
                job.vtime += dt
                job.longest_slice = max(job.longest_slice, dt)
                if goes_on and (again or job in self.rewake):
                    self.ready.append(job)
                    self.cond.notify()
                self.rewake.discard(job)

    def close(self):
        with self.cond:
            self.closed = True
            self.cond.notify_all()
