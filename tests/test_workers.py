"""Worker processes (renderer/workers.py): the same image bit for bit as one thread, a dead
worker's chunk traced again, a worker's error raised in the render, cancel between chunks."""
from __future__ import annotations

import os
import pickle
import signal
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from renderer import Render, Settings, load_scene
from renderer import workers
from renderer.workers import shared_pool
from tests.common import SCENES as SCENE_DIR

TEST_SCENE_DIR = SCENE_DIR / "tests"


def image(scene, settings, parallel="processes", steps=(3, 2)):
    with Render(scene, settings, parallel=parallel) as r:
        for n in steps:
            r.step(n)
        return r.mean(), r.variance(), {k: r.buffer(k) for k in r.film.buffers}, r.stats


@pytest.mark.parametrize("name, settings", [
    ("cbox", Settings(estimator="mis", seed=4, width=96, height=80, threads=2,
                      buffers=("strategies", "bounces"))),
    ("veach_mis", Settings(estimator="nee", light_selection="tree", seed=2, width=96, height=64,
                           threads=3)),
])
def test_processes_threads_and_one_thread_give_the_same_image(name, settings):
    scene = load_scene(str(SCENE_DIR / f"{name}.xml"))
    one = image(scene, settings.replace(threads=1), "threads")
    for parallel in ("processes", "threads"):
        other = image(scene, settings, parallel)
        assert np.array_equal(one[0], other[0]) and np.array_equal(one[1], other[1])
        assert one[2].keys() == other[2].keys()
        assert all(np.array_equal(one[2][k], other[2][k]) for k in one[2])
        assert one[3]["rays"] == other[3]["rays"] and one[3]["samples"] == other[3]["samples"]
    assert len(shared_pool().pids) >= settings.threads


def test_gaussian_film_is_the_same_with_processes():
    """A splatting film adds whole passes in pass order, whichever process traced them."""
    scene = load_scene(str(TEST_SCENE_DIR / "filter_edges.xml"))
    s = Settings(seed=9, width=64, height=64, threads=2)
    a = image(scene, s.replace(threads=1), "threads", steps=(4,))
    b = image(scene, s, "processes", steps=(1, 3))
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_a_dead_worker_costs_only_time(monkeypatch):
    """A worker killed while it traces (as a crash in a native library would end it): its
    chunk is traced again here, the worker replaced, the image unchanged."""
    scene = load_scene(str(SCENE_DIR / "cbox.xml"))
    s = Settings(seed=1, width=128, height=128, threads=2, wave_size=4096)
    expected = image(scene, s.replace(threads=1), "threads", steps=(24,))[0]
    pool = shared_pool()
    pool.start(2, wait_ready=60)
    with Render(scene, s) as r:
        r.step(1)
        before = pool.recovered
        send, sent, victim = pool._send, [], []

        def send_then_kill(w, *args):
            # killed right after it was sent its third chunk of the step: it dies holding it
            # (a kill that landed between two chunks would only fail the next send); the
            # victim is the first worker sent a chunk (the pool may hold more than it leases)
            ok = send(w, *args)
            victim[:] = victim or [w.process.pid]
            if w.process.pid == victim[0]:
                sent.append(1)
                if len(sent) == 3:
                    os.kill(victim[0], signal.SIGKILL)
            return ok
        monkeypatch.setattr(pool, "_send", send_then_kill)
        r.step(23)
        monkeypatch.undo()
        assert len(sent) >= 3, "the victim was not sent three chunks"
        assert np.array_equal(r.mean(), expected)
    assert pool.recovered > before
    assert victim[0] not in pool.pids and len(pool.pids) >= 2
    assert np.array_equal(image(scene, s, steps=(24,))[0], expected)     # the pool still works


def test_an_error_in_a_worker_is_raised_in_the_render():
    scene = load_scene(str(SCENE_DIR / "cbox.xml"))
    s = Settings(seed=1, width=32, height=32, threads=2)
    pool = shared_pool()
    pool.start(2, wait_ready=60)
    with pytest.raises(TypeError) as e:
        pool.run(scene, s, 2, 1024, [(0, 512, 0), (512, 1024, 0)], threading.Event())
    assert "in a render worker" in str(e.value.__cause__)
    pids = pool.pids
    out = pool.run(scene, s, 2, 1024, [(0, 512, 0, 1), (512, 1024, 0, 1)], threading.Event())
    assert [c.samples for c, _ in out] == [512, 512] and pool.pids == pids


def test_cancel_stops_between_chunks():
    scene = load_scene(str(SCENE_DIR / "cbox.xml"))
    s = Settings(seed=3, width=128, height=128, threads=2, wave_size=2048)
    with Render(scene, s) as r:
        r.step(1)

        def cancel_after_some_passes():
            deadline = time.monotonic() + 60
            while r.spp < 4 and time.monotonic() < deadline:
                time.sleep(0.005)
            r.cancel()

        threading.Thread(target=cancel_after_some_passes).start()
        done = r.step(200)
        assert 0 < done < 200 and r.spp == 1 + done
        got = r.mean()
    with Render(scene, s.replace(threads=1), parallel="threads") as r:
        r.step(1 + done)
        assert np.array_equal(got, r.mean())


def test_renders_in_a_worker_do_not_start_workers(monkeypatch):
    monkeypatch.setattr(workers, "IN_WORKER", True)
    scene = load_scene(str(SCENE_DIR / "cbox.xml"))
    with Render(scene, Settings(width=16, height=16, threads=2)) as r:
        assert r.parallel == "threads"


def test_one_thread_in_a_worker_process():
    """parallel='processes' with one thread (as the viewer's server renders): the chunks go
    to a worker, with the same image; 'auto' with one thread traces here."""
    scene = load_scene(str(SCENE_DIR / "cbox.xml"))
    s = Settings(seed=6, width=64, height=64, threads=1)
    with Render(scene, s) as r:
        assert r.parallel == "threads"
    pool = shared_pool()
    pool.start(2, wait_ready=60, scene=scene)
    recovered, pids = pool.recovered, pool.pids
    a = image(scene, s, "threads", steps=(8,))
    b = image(scene, s, "processes", steps=(8,))
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert a[3]["trace_seconds"] > 0 and b[3]["trace_seconds"] > 0
    assert pool.recovered == recovered and pool.pids == pids


def test_renders_side_by_side_lease_their_own_workers():
    """Two renders stepping at once in two threads each lease a worker (none waits for the
    other's round), and each image is its own one-thread image."""
    scene = load_scene(str(SCENE_DIR / "cbox.xml"))
    pool = shared_pool()
    pool.start(2, wait_ready=60)
    settings = [Settings(seed=k, width=96, height=96, threads=1) for k in (1, 2)]
    expected = [image(scene, s, "threads", steps=(6,))[0] for s in settings]
    got = [None, None]

    def run(k):
        got[k] = image(scene, settings[k], "processes", steps=(2, 4))[0]

    ts = [threading.Thread(target=run, args=(k,)) for k in (0, 1)]
    for t in ts:
        t.start()
    for t in ts:
        t.join(120)
    assert all(np.array_equal(g, e) for g, e in zip(got, expected))


def test_bad_parallel_is_refused():
    scene = load_scene(str(SCENE_DIR / "cbox.xml"))
    with pytest.raises(ValueError, match="parallel must be one of auto, processes, threads"):
        Render(scene, Settings(width=16, height=16), parallel="gpu")


def test_the_stream_gives_results_in_job_order_within_its_window(monkeypatch):
    """imap: the results of run() in job order, one at a time, while no worker was ever sent
    a job more than `window` ahead of the one the caller waits for."""
    scene = load_scene(str(SCENE_DIR / "cbox.xml"))
    s = Settings(seed=8, width=32, height=32, threads=2)
    jobs = [(a, a + 256, k, 1) for k in range(3) for a in range(0, 1024, 256)]    # 12 chunks
    pool = shared_pool()
    pool.start(2, wait_ready=60)
    expected = pool.run(scene, s, 2, 1024, jobs, threading.Event())
    send, sent = pool._send, []

    def record(w, scene_, token, blob, msg):
        sent.append(jobs.index(msg[4]))
        return send(w, scene_, token, blob, msg)
    monkeypatch.setattr(pool, "_send", record)
    for window in (1, 3):
        sent.clear()
        for given, (counters, acc) in enumerate(pool.imap(scene, s, 2, 1024, jobs,
                                                          threading.Event(), window=window)):
            assert max(sent) < given + window, f"job {max(sent)} sent while the caller waited for {given}"
            assert counters.samples == 256 and np.array_equal(acc.L, expected[given][1].L)
        assert sorted(sent) == list(range(len(jobs)))


def test_a_caller_that_stops_reading_leaves_the_pool_working():
    """Closing the stream with chunks still owed (an exception in the caller): the workers
    that owe them are replaced, and the next stream's results are right."""
    scene = load_scene(str(SCENE_DIR / "cbox.xml"))
    s = Settings(seed=8, width=64, height=64, threads=2)
    jobs = [(a, a + 1024, k, 1) for k in range(4) for a in range(0, 4096, 1024)]
    pool = shared_pool()
    pool.start(2, wait_ready=60)
    expected = pool.run(scene, s, 2, 4096, jobs, threading.Event())
    stream = pool.imap(scene, s, 2, 4096, jobs, threading.Event())
    next(stream)
    stream.close()
    got = pool.run(scene, s, 2, 4096, jobs, threading.Event())
    assert all(np.array_equal(a[1].L, b[1].L) for a, b in zip(expected, got))


def test_the_channel_carries_arrays_out_of_band_and_reports_a_closed_end():
    a, b = socket.socketpair()
    ours, theirs = workers.Channel(a), workers.Channel(b)
    big = np.random.default_rng(1).random((3, 50_000))
    msg = ("ok", {"L": big, "view": big[:, ::7], "empty": np.zeros((3, 0))},
           pickle.PickleBuffer(b"scene bytes"), [1, 2.5, None])
    sender = threading.Thread(target=ours.send, args=(msg,))   # (larger than the socket's buffer)
    sender.start()
    got = theirs.recv()
    sender.join()
    assert got[0] == "ok" and got[3] == [1, 2.5, None] and bytes(got[2]) == b"scene bytes"
    assert np.array_equal(got[1]["L"], big) and np.array_equal(got[1]["view"], big[:, ::7])
    assert got[1]["empty"].shape == (3, 0)
    ours.close()
    with pytest.raises(EOFError):
        theirs.recv()
    theirs.close()


def test_a_render_traced_here_reuses_its_memory():
    """A render traced in this process sets glibc's allocator as the workers' (keep freed
    memory for the next bounce's arrays): few page faults a pass, where the default
    allocator took about 3,600 for the Cornell box at 256² (returning the arrays' memory to
    the system after each bounce and faulting it in again)."""
    code = (
        "import resource, sys\n"
        "from renderer import Render, Settings, load_scene\n"
        f"scene = load_scene({str(SCENE_DIR / 'cbox.xml')!r})\n"
        "r = Render(scene, Settings(estimator='mis', seed=1, width=256, height=256, threads=1))\n"
        "r.step(2)\n"
        "f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt\n"
        "r.step(3)\n"
        "print((resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0) / 3)\n")
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, env=env, cwd=str(SCENE_DIR.parent))
    assert out.returncode == 0, out.stderr
    assert float(out.stdout) < 1000, f"{out.stdout.strip()} page faults a pass"


# -- forked workers (Linux): the scene is inherited, not sent -------------------------------------
forked_only = pytest.mark.skipif(not workers.FORK, reason="workers are forks only where os.fork is safe (Linux)")


def big_scene(n=400):
    """The Cornell box with a wavy grid of 2·(n − 1)² triangles (smooth normals) in it."""
    from renderer.scene import Scene, load_description
    from renderer.scene.description import MeshData, ShapeDesc, Source
    desc = load_description(str(SCENE_DIR / "cbox.xml"))
    x, z = (a.ravel() for a in np.meshgrid(np.linspace(-0.5, 0.5, n), np.linspace(-0.5, 0.5, n)))
    v = np.stack([x, 0.1 * np.sin(20 * x) * np.cos(20 * z) + 0.3, z], 1)
    i = np.arange((n - 1) ** 2)
    a = (i // (n - 1)) * n + i % (n - 1)
    f = np.concatenate([np.stack([a, a + 1, a + n], 1), np.stack([a + 1, a + n + 1, a + n], 1)])
    desc.shapes.append(ShapeDesc("obj", np.eye(4), Source("test", 0, "shape"), bsdf=desc.shapes[0].bsdf,
                                 mesh=MeshData(v, f), smooth_normals=True))
    return Scene(desc)


def memory_mb(pid) -> dict:
    out = {}
    for line in open(f"/proc/{pid}/smaps_rollup"):
        key, *value = line.split()
        if value and value[0].isdigit():
            out[key.rstrip(":")] = int(value[0]) / 1024
    return out


@forked_only
def test_a_forked_worker_shares_the_scene_and_is_sent_none(monkeypatch):
    """A fork holds the scene it was started for: no scene message goes to it, the image is
    one thread's, and the scene's arrays and BVH (about 128 bytes a triangle) stay pages
    shared with this process: the worker's own memory after a render is a fraction of them."""
    scene = big_scene(500)
    arrays = (sum(a.nbytes for a in vars(scene).values() if isinstance(a, np.ndarray))
              + 128 * scene.n_triangles) / 2**20
    s = Settings(seed=5, width=96, height=96, threads=1)      # (≥ MIN_PARALLEL_PATHS a pass)
    sent = []
    send = workers._Worker.send
    monkeypatch.setattr(workers._Worker, "send", lambda w, msg: (sent.append(msg[0]), send(w, msg))[1])
    with Render(scene, s, parallel="processes") as r:
        r.step(3)
        pool_pids = shared_pool().pids
        got = r.mean()
    assert "scene" not in sent and "chunk" in sent
    assert np.array_equal(got, image(scene, s, "threads", steps=(3,))[0])
    own = [memory_mb(p)["Private_Dirty"] + memory_mb(p)["Private_Clean"] for p in pool_pids]
    assert arrays > 120 and max(own) < 0.3 * arrays, (own, arrays)


@forked_only
def test_a_forked_worker_keeps_only_its_socket():
    """The fork closes this process's other files: the parent's ends of the other workers'
    sockets (else a worker would not see its parent end), and any a server holds."""
    pool = shared_pool()
    pool.start(2, wait_ready=60)
    for pid in pool.pids:
        fds = os.listdir(f"/proc/{pid}/fd")
        kinds = sorted(os.readlink(f"/proc/{pid}/fd/{fd}").split(":")[0] for fd in fds if int(fd) > 2)
        assert kinds == ["socket"], (pid, kinds)


@forked_only
def test_workers_that_hold_a_dropped_scene_are_replaced():
    """A fork keeps the scenes it inherited alive in its memory: once this process drops a
    scene, the workers that hold it are replaced (by forks without it) when next leased."""
    import gc
    pool = shared_pool()
    old = load_scene(str(SCENE_DIR / "cbox.xml"))
    n = max(2, len(pool.pids))
    pool.start(n, wait_ready=60, scene=old)
    s = Settings(seed=2, width=32, height=32, threads=n)
    with Render(old, s, parallel="processes") as r:
        r.step(1)
    held = set(pool.pids)
    del old, r
    gc.collect()
    new = load_scene(str(SCENE_DIR / "veach_mis.xml"))
    with Render(new, s, parallel="processes") as r:
        r.step(1)
    assert held and not held & set(pool.pids)


def test_spawned_workers_are_sent_the_scene_and_trace_the_same(monkeypatch):
    """Without fork (macOS, Windows) workers are fresh interpreters sent the pickled scene
    once each: the same chunks bit for bit, all traced by them."""
    scene = load_scene(str(TEST_SCENE_DIR / "filter_edges.xml"))
    s = Settings(seed=9, width=32, height=32, threads=2)
    jobs = [(a, a + 256, k, 2) for k in (0, 2) for a in range(0, 1024, 256)]
    expected = shared_pool().run(scene, s, 2, 1024, jobs, threading.Event())
    pool = workers.WorkerPool(size=2, fork=False)
    sent = []
    send = workers._Worker.send
    monkeypatch.setattr(workers._Worker, "send", lambda w, msg: (sent.append(msg[0]), send(w, msg))[1])
    try:
        pool.start(2, wait_ready=60)
        assert len(pool.pids) == 2 and all(w.ready and not w.forked for w in pool._workers)
        got = pool.run(scene, s, 2, 1024, jobs, threading.Event())
    finally:
        pool.close()
    assert sent.count("scene") == 2 and sent.count("chunk") == len(jobs) and pool.recovered == 0
    assert all(np.array_equal(a[1].L, b[1].L) for a, b in zip(expected, got))


@forked_only
def test_a_fork_inherits_the_render_s_tracer_and_builds_none(monkeypatch):
    """Workers forked for a render inherit its PathTracer (the BSDF and light tables of its
    scene and settings): a worker that built one of its own would fail here. The image is
    one thread's."""
    from renderer.integrator import PathTracer
    scene = load_scene(str(SCENE_DIR / "veach_mis.xml"))      # (new: the pool forks for it)
    s = Settings(estimator="mis", light_selection="tree", seed=6, width=64, height=64, threads=2)
    want = image(scene, s.replace(threads=1), "threads", steps=(2,))
    build = PathTracer.__init__

    def in_this_process_only(self, *args, **kw):
        if workers.IN_WORKER:
            raise RuntimeError("a worker built a PathTracer of its own")
        build(self, *args, **kw)
    monkeypatch.setattr(PathTracer, "__init__", in_this_process_only)
    got = image(scene, s, "processes", steps=(2,))
    assert np.array_equal(want[0], got[0]) and np.array_equal(want[1], got[1])
    assert got[3]["samples"] == 2 * 64 * 64


def test_a_step_s_last_round_in_two_halves_gives_the_same_image():
    """The workers trace a step's last round as two rounds of half its passes (a shorter
    tail); the image is one thread's bit for bit, a gaussian film's too."""
    scene = load_scene(str(TEST_SCENE_DIR / "filter_edges.xml"))
    s = Settings(seed=3, width=64, height=64, threads=2, wave_size=8192)
    with Render(scene, s, parallel="processes") as r:
        assert r.passes_per_round == 4 and r._plan(2, 4, 10) == [4, 4, 1, 1]
    a = image(scene, s.replace(threads=1), "threads", steps=(10,))
    b = image(scene, s, "processes", steps=(3, 7))
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_a_render_of_one_thread_on_two_leased_workers_traces_a_chunk_on_each():
    """A server's render (one thread, its passes in worker processes) that may lease two
    workers cuts even a one-pass step into two chunks; the image is one thread's."""
    scene = load_scene(str(SCENE_DIR / "cbox.xml"))
    s = Settings(seed=8, width=128, height=128, threads=1)       # (a whole wave a pass)
    want = image(scene, s, "threads", steps=(1, 2))
    with Render(scene, s, parallel="processes") as r:
        assert len(r._tiles(r._tiling()[0])) == 1
        r.workers = 2
        assert len(r._tiles(r._tiling()[0])) == 2
        r.step(1)
        r.workers = 1                      # (another render came: its share is one worker)
        r.step(2)
        assert np.array_equal(r.mean(), want[0]) and np.array_equal(r.variance(), want[1])
