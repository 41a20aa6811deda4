"""Worker processes that trace a render's chunks in parallel (speed machinery of render.py).

Threads of one process share its GIL: numpy's many short steps per bounce queue behind each
other, and two threads trace only about 1.3× what one does. Worker processes do not share
it. Each worker keeps a copy of the scenes it was sent (pickled once per scene; the Embree
BVH is rebuilt from the same triangles) and a PathTracer per (scene, settings), and traces
the chunks it is sent, from the same random keys, with the same code. A chunk's result is
therefore the same bit for bit whichever process traced it, and the image the same as with
threads or with one thread.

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
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
import traceback
import weakref
from collections import OrderedDict
from multiprocessing.connection import wait

import numpy as np

from . import rng
from .wavefront import Counters

#: scenes a worker keeps (least recently used dropped), and PathTracers
SCENES_KEPT = 4
TRACERS_KEPT = 8
#: glibc's allocator in the workers: keep freed memory for the next bounce's arrays instead
#: of returning it to the system and faulting it in again (Cornell box 256², one pass: 3,981
#: page faults → 232, about 4 % less CPU time): environment variable → (mallopt() parameter
#: of the same setting, value)
MALLOC = {"MALLOC_MMAP_THRESHOLD_": (-3, 32 << 20), "MALLOC_TRIM_THRESHOLD_": (-1, 128 << 20),
          "MALLOC_TOP_PAD_": (-2, 16 << 20)}
_TUNED = False


def tune_allocator():
    """The workers' allocator settings (MALLOC) in this process too, through glibc's
    mallopt(), once: for renders traced here (one thread, or threads). Settings the user
    gave in the environment are left alone; nothing happens without glibc."""
    global _TUNED
    if _TUNED:
        return
    _TUNED = True
    try:
        import ctypes
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return
    for name, (param, value) in MALLOC.items():
        if name not in os.environ:
            mallopt(param, value)


class Channel:
    """Messages over one end of a socket pair: pickled with protocol 5, numpy arrays sent
    out of band, straight from their memory and received straight into theirs (a 786 KB
    result took 3.4 ms through multiprocessing's Connection, 0.5 ms this way)."""

    def __init__(self, sock: socket.socket):
        self.sock = sock

    def fileno(self):
        return self.sock.fileno()

    def send(self, obj):
        buffers = []
        head = pickle.dumps(obj, protocol=5, buffer_callback=buffers.append)
        raws = [b.raw() for b in buffers]
        sizes = [len(head)] + [r.nbytes for r in raws]
        self.sock.sendall(struct.pack(f"<I{len(sizes)}Q", len(sizes), *sizes) + head)
        for r in raws:
            self.sock.sendall(r)

    def recv(self):
        n, = struct.unpack("<I", self._read(4))
        sizes = struct.unpack(f"<{n}Q", self._read(8 * n))
        head = self._read(sizes[0])
        return pickle.loads(head, buffers=[self._read(size) for size in sizes[1:]])

    def _read(self, size) -> bytearray:
        buf = bytearray(size)
        view, got = memoryview(buf), 0
        while got < size:
            k = self.sock.recv_into(view[got:], size - got)
            if k == 0:
                raise EOFError("the other end has closed")
            got += k
        return buf

    def close(self):
        self.sock.close()


def trace_chunk(tracer, seed, width_height, a, b, first_pass, n_passes):
    """Trace pixels [a, b) of a W·H image for passes first_pass .. first_pass + n_passes − 1.
    Returns (counters, accumulator). The same in this process and in a worker."""
    P = width_height
    pix = np.arange(a, b, dtype=np.int64)
    passes = np.repeat(np.arange(first_pass, first_pass + n_passes, dtype=np.int64), b - a)
    pixel = np.tile(pix, n_passes)
    keys = rng.pixel_sample_keys(seed, passes, pixel, P)
    counters = Counters()
    t0 = time.perf_counter()
    acc = tracer.trace(keys, pixel, counters)
    counters.trace_seconds = time.perf_counter() - t0
    counters.samples = len(keys)
    return counters, acc


# -- the worker's side ------------------------------------------------------------------------
def main(fd: int):
    """A worker process: `python -c "from renderer.workers import main; main(fd)"`, fd one end
    of a socket pair. It says ('ready',) once imported, then answers messages: ('scene',
    token, blob), ('forget', token), ('chunk', token, settings, P, job) → ('ok', counters,
    acc) or ('error', exception, text), ('stop',)."""
    global IN_WORKER
    IN_WORKER = True
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from .integrator import PathTracer
    conn = Channel(socket.socket(fileno=fd))
    conn.send(("ready",))
    scenes: dict = {}
    tracers: OrderedDict = OrderedDict()
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):
            return                                  # the render's process has gone
        kind = msg[0]
        if kind == "stop":
            return
        if kind == "scene":
            scenes[msg[1]] = pickle.loads(msg[2])
        elif kind == "forget":
            scenes.pop(msg[1], None)
            for key in [k for k in tracers if k[0] == msg[1]]:
                del tracers[key]
        elif kind == "chunk":
            token, settings, P, job = msg[1:]
            try:
                key = (token, settings.replace(seed=0))   # (the seed comes with the job)
                tracer = tracers.pop(key, None) or PathTracer(scenes[token], settings)
                tracers[key] = tracer
                while len(tracers) > TRACERS_KEPT:
                    tracers.popitem(last=False)
                reply = ("ok",) + trace_chunk(tracer, settings.seed, P, *job)
            except BaseException as e:        # sent back, raised by the render that asked
                reply = ("error", _picklable(e), traceback.format_exc())
            conn.send(reply)


#: True inside a worker process (whose renders never start workers of their own)
IN_WORKER = False


def _picklable(e):
    try:
        pickle.dumps(e)
        return e
    except Exception:
        return RuntimeError(f"{type(e).__name__}: {e}")


# -- the render's side ------------------------------------------------------------------------
class _Worker:
    """One worker process: a fresh interpreter that imports this same renderer package (its
    folder first on sys.path), joined to this process by a socket pair."""

    def __init__(self):
        ours, theirs = socket.socketpair()
        root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        code = (f"import sys; sys.path.insert(0, {root!r}); "
                f"from renderer.workers import main; main({theirs.fileno()})")
        env = {**{name: str(value) for name, (_, value) in MALLOC.items()},
               **os.environ}                           # (a user's own settings win)
        # (stdout closed: nothing a worker prints can mix into the output of a command that
        # writes its result there; its errors still reach stderr)
        self.process = subprocess.Popen([sys.executable, "-c", code], pass_fds=(theirs.fileno(),),
                                        stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, env=env)
        theirs.close()
        self.conn = Channel(ours)
        self.scenes: OrderedDict = OrderedDict()     # tokens this worker holds, oldest first
        #: it has imported the renderer and said so ('ready'); until then it is not sent work
        self.ready = False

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

    def __init__(self, size: int = 1):
        #: workers kept at least (more if a render asks for more)
        self.size = size
        self._workers: list[_Worker] = []
        self._free: list[_Worker] = []
        self._cond = threading.Condition()
        self._tokens = weakref.WeakKeyDictionary()   # scene → token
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
        lease = self._lease(n_workers)
        busy: dict = {}                      # connection → (lease index, job index)
        try:
            yield from self._stream(lease, busy, scene, settings, P, jobs, cancel, local,
                                    window or len(jobs))
        finally:
            # Ctrl-C, a failure between messages, or a caller that stopped reading: the
            # replies still due could no longer be matched to their jobs, so the workers
            # that owe one are stopped and others started in their place
            for k, _ in list(busy.values()):
                lease[k] = self._replace(lease[k])
            self._release(lease)

    def _stream(self, lease, busy, scene, settings, P, jobs, cancel, local, window):
        with self._cond:
            token = self._token(scene)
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
            if token not in w.scenes:
                if not blob:
                    blob.append(pickle.dumps(scene, protocol=pickle.HIGHEST_PROTOCOL))
                w.send(("scene", token, pickle.PickleBuffer(blob[0])))   # (out of band)
                w.scenes[token] = True
                while len(w.scenes) > SCENES_KEPT:
                    old, _ = w.scenes.popitem(last=False)
                    w.send(("forget", old))
            w.scenes.move_to_end(token)
            w.send(msg)
            return True
        except (OSError, ValueError):
            return False

    def _token(self, scene):
        token = self._tokens.get(scene)
        if token is None:
            token = self._tokens[scene] = next(self._count)
        return token

    # -- the workers: started, leased, released, replaced -----------------------------------
    def _lease(self, n) -> list[_Worker]:
        with self._cond:
            self._grow(n)
            while not self._free:
                self._cond.wait()
            # ready workers first; then those still starting
            self._free.sort(key=lambda w: not w.ready)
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
            w = _Worker()
            self._workers.append(w)
            self._free.append(w)

    def _replace(self, w) -> _Worker:
        """Stop a leased worker (killed if busy); another takes its place in the lease."""
        w.stop(timeout=0)
        with self._cond:
            return self._swap(w, into_free=False)

    def _swap(self, w, into_free=True):
        new = _Worker()
        self._workers = [new if x is w else x for x in self._workers]
        if w in self._free:
            self._free.remove(w)
        if into_free:
            self._free.append(new)
        return new

    def start(self, n, wait_ready: float = 0.0):
        """Start workers up to n now (they import the renderer while the scene is prepared);
        with wait_ready > 0, wait up to that many seconds for n of them to be ready."""
        with self._cond:
            self._grow(n)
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
