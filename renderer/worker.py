"""A worker process's side of renderer/workers.py: its loop (serve), how one is forked from
the render's process (fork_worker) or started afresh (main), the messages between them
(Channel) and the tracing of one chunk (trace_chunk, the same in either process)."""
from __future__ import annotations

import gc
import os
import pickle
import signal
import socket
import struct
import subprocess
import time
import traceback
import warnings
from collections import OrderedDict

import numpy as np

from . import blas
from .wavefront import Counters

#: PathTracers a worker keeps (least recently used dropped)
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
    rand = tracer.sampler.samples(seed, passes, pixel, P)
    counters = Counters()
    t0 = time.perf_counter()
    with blas.one_thread():                # (the chunks of a render run one per core)
        acc = tracer.trace(rand, pixel, counters)
    counters.trace_seconds = time.perf_counter() - t0
    counters.samples = rand.n
    return counters, acc


# -- the worker's side ------------------------------------------------------------------------
def main(fd: int):
    """A spawned worker process: `python -c "from renderer.worker import main; main(fd)"`, fd
    one end of a socket pair. It says ('ready',) once imported, then serves (see serve)."""
    _mark_worker()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    conn = Channel(socket.socket(fileno=fd))
    conn.send(("ready",))
    serve(conn, {})


def serve(conn, scenes: dict, tracers: dict | None = None):
    """A worker's loop: answers messages ('scene', token, blob), ('forget', token), ('chunk',
    token, settings, P, job) → ('ok', counters, acc) or ('error', exception, text), ('stop',).
    `scenes`: token → Scene, those it holds already (a forked worker's, inherited); `tracers`:
    (token, settings without the seed) → PathTracer, those it inherited."""
    from .integrator import PathTracer
    tracers = OrderedDict(tracers or {})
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


def fork_worker(sock: socket.socket, scenes: dict, tracers: dict | None = None) -> "_Forked":
    """Start a worker as a fork of this process: it inherits `scenes` (token → Scene) with
    their Embree BVHs, copy-on-write, so that no scene is pickled, sent or built again (the
    arrays and the BVH are read, never written, by tracing: their pages stay shared), and the
    renders' `tracers` ((token, settings) → PathTracer: their BSDF and light tables), so that
    it builds nothing before its first chunk. The child keeps only `sock` of this process's
    files and serves on it.

    Safe in a process with threads: the child runs only serve() — numpy and Embree's ray
    queries, no lock that another thread of the parent may have held at the fork (glibc's
    allocator is reset by fork itself), and it never builds a BVH (Embree's builder runs on
    a thread pool that the child does not have): a scene it lacks is not sent, the pool forks
    another worker (WorkerPool._stream)."""
    _release_free_memory()
    with warnings.catch_warnings():         # Python ≥ 3.12 warns about fork with threads
        warnings.simplefilter("ignore", DeprecationWarning)
        pid = os.fork()
    if pid:
        return _Forked(pid)
    code = 0
    try:
        _mark_worker()
        gc.freeze()           # the inherited objects are never collected: their pages stay shared
        tune_allocator()      # (the spawned workers' allocator settings)
        fd = sock.fileno()
        try:
            signal.set_wakeup_fd(-1)        # (an event loop's, whose file is closed below)
        except ValueError:
            pass
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        null = os.open(os.devnull, os.O_RDWR)
        os.dup2(null, 0)
        os.dup2(null, 1)      # (stdout closed, as a spawned worker's: see _Worker)
        os.closerange(3, fd)  # the parent's sockets and files (its ends of other workers' too)
        os.closerange(fd + 1, MAX_FD)
        serve(Channel(sock), scenes, tracers)
    except BaseException:                   # pragma: no cover - a crash of the child
        traceback.print_exc()
        code = 1
    finally:
        os._exit(code)        # never the parent's exit handlers


#: the file descriptors a forked worker closes (all but its socket and 0, 1, 2)
MAX_FD = 1 << 16


def _release_free_memory():
    """Return the allocator's free memory to the system before a fork (glibc's malloc_trim):
    pages that the parent reuses after the fork would otherwise be copied, the child's old
    copy of them held for nothing."""
    try:
        import ctypes
        ctypes.CDLL(None).malloc_trim(0)
    except (OSError, AttributeError):
        pass


class _Forked:
    """A forked worker's process, with the part of subprocess.Popen's interface the pool
    uses (pid, poll, wait, kill)."""

    def __init__(self, pid: int):
        self.pid = pid
        self.returncode = None

    def poll(self):
        if self.returncode is None:
            try:
                pid, status = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:
                pid, status = self.pid, 0
            if pid:
                self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode

    def wait(self, timeout=None):
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if deadline is not None and time.monotonic() >= deadline:
                raise subprocess.TimeoutExpired(f"worker {self.pid}", timeout)
            time.sleep(0.001)
        return self.returncode

    def kill(self):
        if self.poll() is None:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass


def _mark_worker():
    """This process is a worker: its renders start no workers of their own."""
    from . import workers
    workers.IN_WORKER = True


def _picklable(e):
    try:
        pickle.dumps(e)
        return e
    except Exception:
        return RuntimeError(f"{type(e).__name__}: {e}")


# -- the render's side ------------------------------------------------------------------------
