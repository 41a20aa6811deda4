"""Worker processes that trace a render's chunks in parallel (speed machinery of render.py).

Threads of one process share its GIL: numpy's many short steps per bounce queue behind each
other, and two threads trace only about 1.3× what one does. Worker processes do not share
it. On Linux a worker is a fork of the render's process (fork_worker), started when a render
needs a worker for a scene that the free ones lack: it inherits every scene the process
holds, with its Embree BVH, as pages shared copy-on-write (tracing only reads them), so a
scene reaches each worker once, is never pickled, sent or built again, and costs the workers
only what they write. Elsewhere (no safe fork) a worker is a fresh interpreter sent a pickle
of each scene once (its BVH rebuilt there). A worker keeps a PathTracer per (scene,
settings) and traces the chunks it is sent, from the same random keys, with the same code.
A chunk's result is therefore the same bit for bit whichever process traced it, and the
image the same as with threads or with one thread.

    results = shared_pool().run(scene, settings, 2, W * H, jobs, cancel)
    # jobs: [(a, b, first_pass, n_passes)], results: [(Counters, Accumulator)]
    for result in shared_pool().imap(..., window=8): ...    # the same, as they arrive

A step's chunks are dealt out as workers become free, and the render adds each round to
its film while the workers trace the next ones.

One pool serves every render of the process: a step leases the free workers it asks for,
so renders running at once (in threads, as the viewer's server runs them) trace side by
side. A worker that dies (a crash inside a native library) costs nothing but time: its
chunk is traced again in this process and the worker replaced. Workers ignore Ctrl-C;
the render that owns the step handles it.
"""
from __future__ import annotations

import atexit
import functools
import itertools
import os
import pickle
import socket
import subprocess
import sys
import threading
import time
import weakref
from collections import OrderedDict
from multiprocessing.connection import wait

from .worker import MALLOC, Channel, fork_worker, trace_chunk, tune_allocator  # noqa: F401 (render.py, tests)

#: workers are forks of the render's process where fork is safe with numpy and Embree: Linux
#: (macOS's system libraries are not fork-safe; Windows has no fork)
FORK = hasattr(os, "fork") and sys.platform.startswith("linux")
#: scenes a (spawned) worker keeps (least recently used dropped)
SCENES_KEPT = 4
#: True inside a worker process (whose renders never start workers of their own)
IN_WORKER = False
class _Worker:
    """One worker process, joined to this process by a socket pair: a fork of this process
    holding the scenes it has (fork_worker; `scenes`: token → Scene), or without fork a fresh
    interpreter that imports this same renderer package (its folder first on sys.path), to
    which scenes are sent pickled."""

    def __init__(self, scenes: dict | None = None, tracers: dict | None = None):
        ours, theirs = socket.socketpair()
        #: forked: it holds the scenes of self.scenes since its start and is sent none
        self.forked = scenes is not None
        if self.forked:
            self.process = fork_worker(theirs, scenes, tracers or {})
            self.scenes = set(scenes)
        else:
            root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
            code = (f"import sys; sys.path.insert(0, {root!r}); "
                    f"from renderer.worker import main; main({theirs.fileno()})")
            env = {**{name: str(value) for name, (_, value) in MALLOC.items()},
                   **os.environ}                           # (a user's own settings win)
            # (stdout closed: nothing a worker prints can mix into the output of a command
            # that writes its result there; its errors still reach stderr)
            self.process = subprocess.Popen([sys.executable, "-c", code], pass_fds=(theirs.fileno(),),
                                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                            env=env)
            self.scenes: OrderedDict = OrderedDict()     # tokens sent to it, oldest first
        theirs.close()
        self.conn = Channel(ours)
        #: it has imported the renderer and said so ('ready'); until then it is not sent work
        #: (a fork is ready at once)
        self.ready = self.forked

    def send(self, msg):
        self.conn.send(msg)

    def stop(self, timeout=2.0):
        """Ask the worker to end; kill it if it is still busy after `timeout` s."""
        try:
            self.conn.send(("stop",))
        except (OSError, ValueError):
            pass
        try:
            self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self.conn.close()
        self.conn = None


class WorkerPool:
    """Worker processes, started on demand, that trace chunks of renders. A render's round
    leases the free workers it asks for (at least one, waiting for one if all are leased), so
    renders running at once in threads of this process trace side by side."""

    def __init__(self, size: int = 1, fork: bool | None = None):
        #: workers kept at least (more if a render asks for more)
        self.size = size
        #: workers are forks of this process (default where os.fork is safe: Linux), else
        #: fresh interpreters sent the scenes pickled
        self.fork = FORK if fork is None else fork
        self._workers: list[_Worker] = []
        self._free: list[_Worker] = []
        self._cond = threading.Condition()
        self._tokens = weakref.WeakKeyDictionary()   # scene → token
        #: the renders' PathTracers, (token, settings without the seed) → tracer, while their
        #: Render holds them: a fork inherits them and builds none of its own
        self._tracers = weakref.WeakValueDictionary()
        self._count = itertools.count()
        #: chunks traced again in this process because their worker died
        self.recovered = 0

    def run(self, scene, settings, n_workers, P, jobs, cancel, local=None):
        """Trace jobs [(a, b, first_pass, n_passes)] of a W·H = P image on up to n_workers
        workers. Results in job order; (None, None) for jobs left unsent once `cancel` is
        set. local(job) traces a job in this process: while none of the leased workers is
        ready (they are still starting) and for the job of a worker that died."""
        return list(self.imap(scene, settings, n_workers, P, jobs, cancel, local))

    def imap(self, scene, settings, n_workers, P, jobs, cancel, local=None, window=None):
        """run() as a stream: yields the results in job order, each as soon as it and those
        before it are traced, while the workers go on with the next jobs; at most `window`
        jobs (default: all) are traced ahead of the one the caller waits for. A worker's
        error is raised once the jobs already sent are done."""
        if local is None:
            from .integrator import PathTracer
            tracer = functools.cache(lambda: PathTracer(scene, settings))
            local = lambda job: trace_chunk(tracer(), settings.seed, P, *job)     # noqa: E731
        with self._cond:
            token = self._token(scene)
        lease = self._lease(n_workers, token)
        busy: dict = {}                      # connection → (lease index, job index)
        try:
            yield from self._stream(lease, busy, scene, token, settings, P, jobs, cancel, local,
                                    window or len(jobs))
        finally:
            # Ctrl-C, a failure between messages, or a caller that stopped reading: the
            # replies still due could no longer be matched to their jobs, so the workers
            # that owe one are stopped and others started in their place
            for k, _ in list(busy.values()):
                lease[k] = self._replace(lease[k])
            self._release(lease)

    def _stream(self, lease, busy, scene, token, settings, P, jobs, cancel, local, window):
        with self._cond:
            live = set(self._tokens.values())
        for k, w in enumerate(lease):
            # a forked worker is never sent a scene: one that lacks this one is replaced by a
            # new fork, which has it; so is one that holds scenes this process has dropped
            # (it would keep their memory)
            if w.forked and (token not in w.scenes or not w.scenes <= live):
                lease[k] = self._replace(w)
        blob = []                                     # the scene's pickle, made once if needed
        results = [None] * len(jobs)
        todo = list(range(len(jobs)))[::-1]           # the jobs not yet sent, next one last
        given = 0                                     # results handed to the caller so far
        error = None

        def may_send():
            return (bool(todo) and todo[-1] < given + window and not cancel.is_set()
                    and error is None)

        def send_next(k):
            """Give worker k the next job (the workers take them as they become free)."""
            if not may_send() or lease[k].conn in busy:
                return
            i = todo.pop()
            if self._send(lease[k], scene, token, blob, ("chunk", token, settings, P, jobs[i])):
                busy[lease[k].conn] = (k, i)
            else:                                     # it had gone: another takes the job
                todo.append(i)
                lease[k] = self._replace(lease[k])

        while given < len(jobs):
            while given < len(jobs) and results[given] is not None:
                yield results[given]
                given += 1
            for k, w in enumerate(lease):           # (the window may have moved on)
                if w.ready:
                    send_next(k)
            if given == len(jobs) or not (busy or may_send()):
                break
            starting = {w.conn: k for k, w in enumerate(lease) if not w.ready}
            if may_send() and not busy:
                # no leased worker is ready yet (they are starting): trace a job here
                i = todo.pop()
                results[i] = local(jobs[i])
                ready = wait(list(starting), timeout=0)
            else:
                ready = wait(list(busy) + list(starting))
            for conn in ready:
                if conn in starting:
                    k = starting[conn]
                    if self._hear_ready(lease, k):
                        send_next(k)
                    continue
                k, i = busy[conn]
                try:
                    reply = conn.recv()
                except (EOFError, OSError):           # it died: its job is traced here
                    del busy[conn]
                    results[i] = local(jobs[i])
                    self.recovered += 1
                    lease[k] = self._replace(lease[k])
                    continue
                del busy[conn]                        # (only once its reply is read whole)
                if reply[0] == "ok":
                    results[i] = (reply[1], reply[2])
                elif error is None:
                    error = reply
                send_next(k)
        if error is not None:
            raise error[1] from RuntimeError("in a render worker:\n" + error[2])
        for _ in range(given, len(jobs)):             # left unsent: cancelled
            yield None, None

    def _hear_ready(self, lease, k) -> bool:
        """Read the first message of a starting leased worker, which says it is ready; one
        that died starting is replaced in the lease. Whether lease[k] is now ready."""
        try:
            lease[k].ready = lease[k].conn.recv() == ("ready",)
        except (EOFError, OSError):
            lease[k] = self._replace(lease[k])
        return lease[k].ready

    def _send(self, w, scene, token, blob, msg) -> bool:
        """Send a message, and first the scene if this worker lacks it. False if the worker
        has gone."""
        try:
            if not w.forked and token not in w.scenes:
                if not blob:
                    blob.append(pickle.dumps(scene, protocol=pickle.HIGHEST_PROTOCOL))
                w.send(("scene", token, pickle.PickleBuffer(blob[0])))   # (out of band)
                w.scenes[token] = True
                while len(w.scenes) > SCENES_KEPT:
                    old, _ = w.scenes.popitem(last=False)
                    w.send(("forget", old))
            if not w.forked:
                w.scenes.move_to_end(token)
            w.send(msg)
            return True
        except (OSError, ValueError):
            return False

    def adopt(self, scene, settings, tracer):
        """The PathTracer a render made of (scene, settings): the workers forked from now on
        inherit it (its materials' and lights' tables) instead of building their own."""
        with self._cond:
            self._tracers[self._token(scene), settings.replace(seed=0)] = tracer

    def _token(self, scene):
        """The scene's number in this pool (under self._cond)."""
        token = self._tokens.get(scene)
        if token is None:
            token = self._tokens[scene] = next(self._count)
        return token

    # -- the workers: started, leased, released, replaced -----------------------------------
    def _lease(self, n, token=None) -> list[_Worker]:
        with self._cond:
            self._grow(n)
            while not self._free:
                self._cond.wait()
            # ready workers that hold the scene first, then the other ready ones; then those
            # still starting
            self._free.sort(key=lambda w: (not w.ready, token not in w.scenes))
            lease, self._free = self._free[:n], self._free[n:]
            return lease

    def _release(self, lease):
        with self._cond:
            self._free.extend(w for w in lease if w in self._workers)
            self._cond.notify_all()

    def _grow(self, n):
        dead = [w for w in self._workers if w.process.poll() is not None and w in self._free]
        for w in dead:
            self._swap(w)
        while len(self._workers) < max(n, self.size):
            w = self._new_worker()
            self._workers.append(w)
            self._free.append(w)

    def _replace(self, w) -> _Worker:
        """Stop a leased worker (killed if busy); another takes its place in the lease."""
        w.stop(timeout=0)
        with self._cond:
            return self._swap(w, into_free=False)

    def _new_worker(self) -> _Worker:
        """A worker (under self._cond): a fork holds every scene that has a token now, and
        the tracers of the renders alive (adopt)."""
        if not self.fork:
            return _Worker()
        return _Worker({token: scene for scene, token in self._tokens.items()}, dict(self._tracers))

    def _swap(self, w, into_free=True):
        new = self._new_worker()
        self._workers = [new if x is w else x for x in self._workers]
        if w in self._free:
            self._free.remove(w)
        if into_free:
            self._free.append(new)
        return new

    def start(self, n, wait_ready: float = 0.0, scene=None):
        """Start workers up to n now (spawned ones import the renderer while the scene is
        prepared); forked ones for `scene`: free forks that lack it are replaced by new ones
        (which lose nothing: a fork holds every scene this process holds), until n hold it.
        With wait_ready > 0, wait up to that many seconds for n of them to be ready."""
        with self._cond:
            token = None if scene is None else self._token(scene)
            self._grow(n)
            if token is not None and self.fork:
                holding = sum(token in w.scenes for w in self._workers)
                lacking = [w for w in self._free if w.forked and token not in w.scenes]
                for w in lacking[:max(0, n - holding)]:
                    w.stop(timeout=0)
                    self._swap(w)
        if wait_ready <= 0:
            return
        lease = self._lease(n)
        try:
            deadline = time.monotonic() + wait_ready
            while time.monotonic() < deadline:
                starting = {w.conn: k for k, w in enumerate(lease) if not w.ready}
                if not starting:
                    break
                for conn in wait(list(starting), max(0.0, deadline - time.monotonic())):
                    self._hear_ready(lease, starting[conn])
        finally:
            self._release(lease)

    def close(self):
        """Stop every worker (a render running meanwhile traces the rest here)."""
        with self._cond:
            workers, self._workers, self._free = self._workers, [], []
        for w in workers:
            w.stop()

    @property
    def pids(self) -> list[int]:
        """The process ids of the live workers."""
        return [w.process.pid for w in list(self._workers) if w.process.poll() is None]


_POOL: WorkerPool | None = None
_POOL_LOCK = threading.Lock()


def running_pids() -> list[int]:
    """The process ids of the shared pool's live workers ([] if none was started)."""
    return _POOL.pids if _POOL is not None else []


def shared_pool() -> WorkerPool:
    """The process's one pool of workers (started on first use, stopped at exit), at least
    one a core."""
    global _POOL
    with _POOL_LOCK:
        if _POOL is None:
            cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
            _POOL = WorkerPool(size=max(1, min(cores or 1, 8)))
            atexit.register(_POOL.close)
        return _POOL
