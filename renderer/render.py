"""Progressive rendering: passes of one sample per pixel, worked in chunks in parallel.

    r = Render(scene, Settings(estimator="mis"))
    r.step(4)            # four more passes
    r.mean(), r.variance(), r.stderr(), r.spp, r.stats

Sample i of pixel p in pass k draws its random numbers from the hash of (seed, k·P + p), and
each pixel adds its passes in pass order: the image is bit-identical for a given seed
however the passes are grouped into steps, chunks, threads or processes. Memory is bounded
by the wave size (paths in flight per chunk), not by the image.

Settings.threads chunks are traced at once. Render(..., parallel=...): 'auto' (the default)
sends them to worker processes (workers.py: threads of one process share the GIL) when there
are several threads, and traces in this thread when there is one; 'processes' sends even one
thread's chunks to a worker (for a server that runs renders side by side in its own threads);
'threads' uses a pool of threads of this process.
"""
from __future__ import annotations

import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from . import rng
from .film import Film
from .integrator import PathTracer
from .settings import Settings
from .wavefront import Accumulator, Counters
from . import workers
from .workers import trace_chunk

PARALLEL = ("auto", "processes", "threads")
#: a round with fewer paths than this is traced in this process (not worth sending)
MIN_PARALLEL_PATHS = 1 << 13
#: rounds sent at once: at most this many chunks a thread, and this many bytes of results
ROUNDS_CHUNKS = 4
ROUNDS_MEMORY = 64 << 20


def buffer_names(buffers) -> list[str]:
    """The film layers that Settings(buffers=...) records (e.g. 'strategies' → strategy_light,
    ..., 'bounces' → bounce0, ...): each is one float64 sum per pixel and channel."""
    return list(Accumulator(0, set(buffers)).buffers)


def default_threads() -> int:
    return max(1, min(len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                      else os.cpu_count() or 1, 8))


def start_workers(scene, n: int | None = None):
    """Start the worker processes that renders of `scene` trace in, now rather than at the
    first render: n of them (default: one a core) are made to hold the scene (forks of this
    process, which inherit it and every table made of it so far; without fork, fresh
    interpreters importing the renderer). A server calls it when it has loaded a scene, so
    that a page's first frame waits for no worker. Nothing inside a worker."""
    if not workers.IN_WORKER:
        workers.shared_pool().start(n or default_threads(), scene=scene)


class Render:
    def __init__(self, scene, settings: Settings | None = None, parallel: str = "auto",
                 first_pass: int = 0, held=None):
        """first_pass: the index of the render's first pass (its random numbers): a render of
        passes first_pass, first_pass + 1, ... continues another's sequence, as a sweep's
        chunks do (a stratified or Sobol sampler's strata then span the chunks). held: the
        buffers (buffer_names of Settings.buffers) its film holds from the first pass (None:
        all); the others begin when start() names them and fill their earlier passes by
        fill_late()."""
        if parallel not in PARALLEL:
            raise ValueError(f"parallel must be one of {', '.join(PARALLEL)}, not {parallel!r}")
        if not isinstance(first_pass, int) or first_pass < 0:
            raise ValueError(f"first_pass must be an integer ≥ 0, not {first_pass!r}")
        self.first_pass = first_pass
        self.scene = scene
        self.settings = settings or Settings()
        self.tracer = PathTracer(scene, self.settings)
        cam = self.tracer.camera
        self.width, self.height = cam.width, cam.height
        self.film = Film(self.width, self.height, tuple(buffer_names(self.settings.buffers)),
                         cam.filter if cam.filter.splats and not cam.sample_border else None,
                         held=held)
        self.counters = Counters()
        self.threads = self.settings.threads or default_threads()
        if parallel == "auto":
            parallel = "processes" if self.threads > 1 else "threads"
        #: where chunks are traced: 'processes' (workers.shared_pool) or 'threads' (this one
        #: with one thread); a render inside a worker never starts workers of its own
        self.parallel = "threads" if workers.IN_WORKER else parallel
        self._pool = (ThreadPoolExecutor(self.threads)
                      if self.threads > 1 and self.parallel == "threads" else None)
        #: how many worker processes a step may lease, at most (at least one; 'processes'):
        #: Settings.threads by default; a server may raise it while a render runs alone, to
        #: trace its passes on the idle cores too (the image does not depend on it)
        self.workers = self.threads
        if self.parallel == "processes":
            pool = workers.shared_pool()
            pool.adopt(scene, self.settings, self.tracer)     # (the forks inherit the tracer)
            pool.start(self.threads, scene=scene)
        self._cancel = threading.Event()
        #: held while passes are added to the film, so that a reader never sees half a round
        self._film_lock = threading.Lock()
        #: the chunks' pixel boundaries when there is one chunk per thread (None: equal tiles)
        self._bounds = None


    # -- the public interface -------------------------------------------------------------
    @property
    def spp(self) -> int:
        return self.film.spp

    @property
    def stats(self) -> dict:
        d = self.counters.to_dict()
        d["spp"] = self.film.spp
        d["samples_per_second"] = self.counters.samples / self.counters.seconds if self.counters.seconds else 0.0
        return d

    def mean(self):
        with self._film_lock:
            return self.film.mean()

    def variance(self):
        with self._film_lock:
            return self.film.variance()

    def stderr(self):
        with self._film_lock:
            return self.film.stderr()

    def buffer(self, name):
        with self._film_lock:
            return self.film.buffer(name)

    def buffer_spp(self, name) -> int:
        """The passes in a buffer: spp, or fewer while one begun late fills its earlier ones."""
        with self._film_lock:
            return self.film.buffer_spp(name)

    def holds(self, name) -> bool:
        """Does the film hold this buffer (held from the first pass, or begun by start)?"""
        return name in self.film.buffers

    @property
    def memory(self) -> int:
        """The bytes its film holds (Film.nbytes)."""
        return self.film.nbytes

    def start(self, names) -> int:
        """Let the film hold the buffers among `names` (buffer_names) that it does not hold
        yet: they take every pass from now on, and fill_late() adds the earlier ones. Returns
        the bytes the film grew by."""
        with self._film_lock:
            before = self.film.nbytes
            self.film.start(set(names))
            return self.film.nbytes - before

    @property
    def late_passes(self) -> int:
        """The earlier passes still to add to the buffers begun late."""
        return sum(late.missing for late in self.film.late)

    def fill_late(self, spp: int = 1) -> int:
        """Trace `spp` of the earlier passes again for the buffers begun late (the oldest
        group first): the same random numbers give the same samples, and only those buffers
        take them; the image, its spp, statistics and counters do not change. Returns the
        passes done."""
        spp = int(spp)
        if spp < 1:
            raise ValueError("spp must be ≥ 1")
        try:
            return self._step(spp, late=True)
        finally:
            self._cancel.clear()

    def sums(self):
        """The film's raw float64 sums: (sum, sum of squares, {buffer: sum}), each (3, W·H)
        in row-major pixel order, and spp — what merging independent renders needs (a
        gaussian film's weight sums come among the buffers: see Film.sums)."""
        with self._film_lock:
            return self.film.sums()

    def cancel(self):
        """Ask a running step() to stop after the passes it has finished."""
        self._cancel.set()

    def close(self):
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def step(self, spp: int = 1) -> int:
        """Render `spp` more passes (fewer if cancel() is called). Returns the passes done."""
        spp = int(spp)
        if spp < 1:
            raise ValueError("spp must be ≥ 1")
        t0 = time.perf_counter()
        try:
            return self._step(spp)
        finally:
            # cleared at the end, so that a cancel() arriving just before a step still stops it
            self._cancel.clear()
            self.counters.seconds += time.perf_counter() - t0

    @property
    def passes_per_round(self) -> int:
        """How many passes each chunk traces at once: a step of a multiple of it keeps every
        chunk a full wave (a step of one pass at 256² on two threads traces half-waves)."""
        return self._tiling()[1]

    def _at_once(self) -> int:
        """How many chunks are traced at once: the threads, or the workers a step may lease
        when there are more (a server's render alone on the cores: one chunk a worker even
        in a step of one pass)."""
        return max(self.threads, self.workers) if self.parallel == "processes" else self.threads

    def _tiling(self):
        """Tiles of pixels, at least one per thread (or leased worker); a small tile is
        traced for several passes at once so that every chunk holds about a wave of paths."""
        P = self.width * self.height
        wave = self.settings.wave_size
        tile = max(1, min(wave, -(-P // self._at_once())))
        return tile, max(1, wave // tile)

    def _tiles(self, tile):
        """The pixel ranges [a, b) of a round's chunks. With one chunk per thread the threads
        wait for the slowest at the end of every round, so the boundaries follow the work of
        the last round (see _balance); with more chunks than threads the pool evens it out."""
        P = self.width * self.height
        n = self._at_once()
        if self._bounds is not None and -(-P // tile) == n == len(self._bounds) - 1:
            return list(zip(self._bounds[:-1].tolist(), self._bounds[1:].tolist()))
        return [(a, min(a + tile, P)) for a in range(0, P, tile)]

    def _balance(self, tiles, results):
        """Boundaries that give every thread the same share of the rays of the last round
        (each chunk's spread evenly over its pixels): where a part of the image has longer
        paths, its tile shrinks. The image does not depend on the tiling."""
        if len(tiles) != self._at_once() or len(tiles) < 2:
            return
        cost = np.array([c.camera_rays + c.extension_rays + c.shadow_rays for c, _ in results],
                        np.float64)
        if not np.all(cost > 0):
            return
        edges = np.array([a for a, _ in tiles] + [tiles[-1][1]], np.float64)
        cum = np.concatenate(([0.0], np.cumsum(cost)))
        bounds = np.interp(cum[-1] * np.arange(len(tiles) + 1) / len(tiles), cum, edges)
        bounds = np.round(bounds).astype(np.int64)
        bounds[0], bounds[-1] = 0, self.width * self.height
        if np.all(np.diff(bounds) > 0):
            self._bounds = bounds

    def _step(self, spp, late=False):
        """Trace and add `spp` passes: the next ones, or (late) earlier ones for the oldest
        group of buffers begun late (Film.late), at most the passes it misses."""
        group = self.film.late[0] if late and self.film.late else None
        if late:
            if group is None:
                return 0
            spp = min(spp, group.missing)
        tile, per_round = self._tiling()
        passes_per_chunk = min(spp, per_round)
        done = 0
        while done < spp and not self._cancel.is_set():
            tiles = self._tiles(tile)
            rounds = self._plan(len(tiles), passes_per_chunk, spp - done)
            first = self.first_pass + (group.filled if group is not None else self.film.spp)
            jobs = []
            for n in rounds:
                jobs += [(a, b, first, n) for a, b in tiles]
                first += n
            results = self._trace(jobs, self._window(len(tiles), passes_per_chunk))
            try:
                for r, n in enumerate(rounds):
                    mine = [next(results) for _ in tiles]
                    for counters, _ in mine:
                        if counters is not None and group is None:
                            self.counters.merge(counters)
                    if any(acc is None for _, acc in mine):
                        return done           # cancelled inside these passes: drop them whole
                    self._balance(tiles, mine)
                    self._commit(jobs[r * len(tiles):(r + 1) * len(tiles)], mine, n, group)
                    done += n
            finally:
                results.close()
        return done

    def _plan(self, n_tiles, passes_per_chunk, spp):
        """The passes of each round traced at once. Worker processes get the whole step as
        one stream (their results are read round by round as they arrive, see _window);
        threads several rounds at once (up to ROUNDS_CHUNKS chunks a thread and
        ROUNDS_MEMORY of results), so that they do not wait for each other at the end of
        every round."""
        rounds, planned = [], 0
        while planned < spp and (self.parallel == "processes" or not rounds or (
                (len(rounds) + 1) * n_tiles <= ROUNDS_CHUNKS * self.threads and
                (len(rounds) + 1) * self._round_bytes(passes_per_chunk) <= ROUNDS_MEMORY)):
            rounds.append(min(passes_per_chunk, spp - planned))
            planned += rounds[-1]
        if self.parallel == "processes" and len(rounds) > 1 and rounds[-1] > 1:
            # the tail: the last round in two halves, so that a worker that finishes first
            # waits for half a chunk at most, and the film adds the first half meanwhile
            last = rounds.pop()
            rounds += [last - last // 2, last // 2]
        return rounds

    def _window(self, n_tiles, passes_per_chunk):
        """How many chunks the workers may trace ahead of the round being added to the
        film: ROUNDS_MEMORY of results, and at least two rounds."""
        return n_tiles * max(2, ROUNDS_MEMORY // self._round_bytes(passes_per_chunk))

    def _round_bytes(self, n):
        """The memory that a round's results take: n passes of every pixel, float64 RGB for
        the image and each buffer."""
        return n * self.width * self.height * 24 * (1 + len(self.film.names))

    def _commit(self, jobs, results, n, late=None):
        """Add a round of passes to the film (or to a Late group's buffers); an interrupt
        (Ctrl-C) arriving meanwhile is held until the round is complete, so the film never
        holds part of a pass."""
        with self._film_lock:
            self._commit_locked(jobs, results, n, late)

    def _commit_locked(self, jobs, results, n, late):
        if self.film.splats:       # a gaussian film: whole passes, in pass order
            units = [(self._splat, (jobs, results, k, late)) for k in range(n)]
        else:
            units = [(self._add, (a, b, n, acc, late)) for (a, b, _, _), (_, acc) in zip(jobs, results)]
        i = 0
        interrupted = None
        while i < len(units):
            try:
                add, args = units[i]
                add(*args)
                i += 1
            except KeyboardInterrupt as e:      # pragma: no cover - timing dependent
                interrupted = e
                i += 1
        if late is None:
            self.film.spp += n
        else:
            self.film.done_late(late, n)
        if interrupted is not None:
            raise interrupted

    def _trace(self, jobs, window):
        """The chunks [(a, b, first_pass, n_passes)] of a step → an iterator of their
        (counters, accumulator) in job order, from worker processes (at most `window`
        chunks ahead of the one read), the thread pool or this thread."""
        paths = sum((b - a) * n for a, b, _, n in jobs)
        if self.parallel == "processes" and paths >= MIN_PARALLEL_PATHS:
            return workers.shared_pool().imap(self.scene, self.settings, max(1, self.workers),
                                              self.width * self.height, jobs, self._cancel,
                                              local=lambda job: self._chunk(*job), window=window)
        if self._pool is not None and len(jobs) > 1:
            return self._pool.map(lambda j: self._chunk(*j), jobs)
        return (self._chunk(*j) for j in jobs)

    def _chunk(self, a, b, first_pass, n_passes):
        """Trace pixels [a, b) for passes first_pass .. first_pass + n_passes − 1 here.
        Returns (counters, accumulator); (None, None) when cancelled before it started."""
        if self._cancel.is_set():
            return None, None
        if self.parallel == "threads":          # (this process traces by design)
            workers.tune_allocator()
        return trace_chunk(self.tracer, self.settings.seed, self.width * self.height,
                           a, b, first_pass, n_passes)

    def _add(self, a, b, n_passes, acc, late=None):
        """Add a chunk to the film pass by pass (the order that makes images bit-identical)."""
        k = b - a
        for i in range(n_passes):
            part = slice(i * k, (i + 1) * k)
            extra = {name: buf[:, part] for name, buf in acc.buffers.items()}
            if late is None:
                self.film.add(slice(a, b), acc.L[:, part], extra)
            else:
                self.film.add_late(late, slice(a, b), extra)

    def _splat(self, jobs, results, k, late=None):
        """Splat pass k of a round into a gaussian film: the pass's samples of all the
        chunks (which tile the image in pixel order) at the jitter the integrator gave the
        camera (rng.PIXEL), so that the image does not depend on the chunking."""
        P = self.width * self.height
        parts = [(acc, slice(k * (b - a), (k + 1) * (b - a))) for (a, b, _, _), (_, acc) in zip(jobs, results)]
        names = self.film.buffers if late is None else late.names
        extra = {name: np.concatenate([acc.buffers[name][:, part] for acc, part in parts], axis=1)
                 for name in names}
        rand = self.tracer.sampler.samples(self.settings.seed, np.full(P, jobs[0][2] + k), np.arange(P), P)
        jx, jy = rand.uniform2(None, rng.PIXEL)
        if late is not None:
            self.film.splat_late(late, extra, jx, jy)
            return
        radiance = np.concatenate([acc.L[:, part] for acc, part in parts], axis=1)
        self.film.splat(radiance, jx, jy, extra)
