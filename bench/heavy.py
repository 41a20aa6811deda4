"""A scene of the size users load, beside the small ones: load, start-up, render, memory.

    python -m bench.heavy < job.json        # one measurement, as bench/run.py's `heavy` runs it

The scene is bench/cairn.py's (440 PLY meshes, about 2 M triangles, an HDR sky, gaussian
film, 512²), generated into the cache folder on first use. Jobs, each in a process of its own:
  load         load_scene, timed: parsing, compiling (of which the Embree BVH), peak memory
  render       load, then one Render from its creation (start-up included: the workers, the
               tracers) to each spp of `schedule`; the times, CPU times and peak memory of
               the process tree (no memory sampled with "memory": false, as in the start-up
               runs, whose times make the start-up ratios)
  first_frame  the viewer's server (uvicorn, in this process) with the scene already loaded
               by its catalog; a page (a WebSocket client) asks for a pane and waits for its
               first frame
Peak memory is the sum of the proportional set sizes of the process and its render workers
(bench.common.TreeMemory: forked workers share the scene's pages), with the sum of their
peak RSS beside it.
"""
from __future__ import annotations

import json
import socket
import threading
import time
from pathlib import Path

from bench.common import TreeMemory, cpu_seconds, worker_main


class NoMemory:
    """TreeMemory's stand-in where memory is not sampled: `with NoMemory() as mem` gives an
    object whose report() is empty."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def report(self) -> dict:
        return {}


def timed_bvh():
    """Time Scene._build_bvh (the Embree build) wherever it is called; returns the record."""
    from renderer.scene.compile import Scene
    spent = {"seconds": 0.0}
    build = Scene._build_bvh

    def timed(self):
        t0 = time.perf_counter()
        build(self)
        spent["seconds"] += time.perf_counter() - t0
    Scene._build_bvh = timed
    return spent


def load_job(job):
    from renderer.scene import Scene, load_description
    bvh = timed_bvh()
    with TreeMemory() as mem:
        t0 = time.perf_counter()
        desc = load_description(job["scene"])
        t1 = time.perf_counter()
        scene = Scene(desc)
        t2 = time.perf_counter()
    return {"load_seconds": t2 - t0, "describe_seconds": t1 - t0, "compile_seconds": t2 - t1,
            "bvh_seconds": bvh["seconds"], "n_triangles": int(scene.n_triangles), **mem.report()}


def render_job(job):
    """job["memory"] False: no memory sampling (the start-up runs: reading the workers'
    smaps_rollup every 50 ms takes about 6 ms of CPU a process for the cairn, from the cores
    that the pool traces on, and nothing from one thread's render beside an idle core)."""
    from renderer import Render, Settings, load_scene
    with TreeMemory() if job.get("memory", True) else NoMemory() as mem:
        t0 = time.perf_counter()
        scene = load_scene(job["scene"])
        load_s = time.perf_counter() - t0
        c0, t0 = cpu_seconds(), time.perf_counter()
        marks = []
        with Render(scene, Settings(threads=job["threads"], seed=1)) as r:
            for spp in job["schedule"]:
                r.step(spp - r.spp)
                marks.append({"spp": r.spp, "seconds": time.perf_counter() - t0,
                              "cpu_seconds": cpu_seconds() - c0})
            st, parallel = r.stats, r.parallel
            mean = r.mean().reshape(-1, 3).mean(0).tolist()
    return {"load_seconds": load_s, "points": marks, "threads": job["threads"], "parallel": parallel,
            "embree_share": st["embree_share"], "mean_rgb": mean, "width": r.width,
            "height": r.height, **mem.report()}


def first_frame_job(job):
    """Seconds from a page's set_pane to its first frame, the scene loaded beforehand (no
    memory sampled unless job["memory"]: see render_job)."""
    import uvicorn
    from websockets.sync.client import connect
    from server import create_app
    from server.protocol import decode_frame
    path = Path(job["scene"])
    app = create_app(scene_dirs=[str(path.parent)], max_resolution=2048)
    with TreeMemory() if job.get("memory", False) else NoMemory() as mem:
        t0 = time.perf_counter()
        scene = app.state.ctx.catalog.get(path.stem).scene()
        load_s = time.perf_counter() - t0
        with socket.socket() as s:                       # a free port
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning",
                                               ws_per_message_deflate=False))
        thread = threading.Thread(target=server.run, daemon=True)
        thread.start()
        while not server.started:
            time.sleep(0.01)
        frames = []
        with connect(f"ws://127.0.0.1:{port}/ws", max_size=None) as ws:
            json.loads(ws.recv())                          # welcome
            t0 = time.perf_counter()
            ws.send(json.dumps({"type": "set_pane", "pane": 0, "scene": path.stem,
                                "target_spp": job["target_spp"],
                                "settings": {"width": scene.sensor.width, "height": scene.sensor.height}}))
            while not frames or frames[-1]["spp"] < job["target_spp"]:
                msg = ws.recv(timeout=600)
                if isinstance(msg, bytes):
                    header, _ = decode_frame(msg)
                    frames.append({"spp": header["spp"], "seconds": time.perf_counter() - t0})
                elif json.loads(msg).get("type") == "error":
                    raise RuntimeError(msg)
        server.should_exit = True
        thread.join(30)
    return {"load_seconds": load_s, "frames": frames, "first_frame_seconds": frames[0]["seconds"],
            **mem.report()}


KINDS = {"load": load_job, "render": render_job, "first_frame": first_frame_job}


# -- the section of bench/run.py ---------------------------------------------------------------
def section(bench, cfg, scene_files) -> dict:
    """The heavy section: `repeats` rounds, each measuring, one after the other, PathLab's
    load, Mitsuba 3 scalar_rgb (load and renders), PathLab's render on one thread and on all
    (two) cores, the viewer's first frame, and the start-up runs of every bench scene and the
    cairn (one thread, then the pool, without memory sampling)."""
    from bench import cairn
    from bench.common import THREADS, run_worker
    from pathlab import mitsuba
    from pathlab.common import BatchError
    xml = str(cairn.ensure())
    schedule = cfg["heavy_schedule"]
    out = {"scene": "cairn (bench/cairn.py)", "schedule": schedule, "load": [], "mitsuba": [],
           "render": {1: [], THREADS: []}, "first_frame": [], "startup": {}}
    peer = mitsuba.variant_status(["scalar_rgb"]).get("scalar_rgb") if mitsuba.available() else "not installed"
    out["peer"] = peer if bench.use_peers else "skipped (--no-peers)"

    def heavy(label, job):
        return bench.job(label, lambda: run_worker("heavy", job))

    def peer_run():
        try:
            return mitsuba.render_series(xml, variant="scalar_rgb", seed=1, seed_step=1, schedule=schedule,
                                         threads=THREADS, warmup_spp=1, timeout=1800)
        except BatchError as e:
            return {"error": str(e)}

    for rep in range(cfg["heavy_repeats"]):
        tag = f" (round {rep + 1})"
        out["load"].append(heavy("cairn: PathLab load" + tag, {"kind": "load", "scene": xml}))
        if out["peer"] == "ok":
            out["mitsuba"].append(bench.job("cairn: Mitsuba 3 scalar_rgb" + tag, peer_run))
        for threads in (1, THREADS):
            out["render"][threads].append(heavy(f"cairn: PathLab, {threads} thread(s)" + tag, {
                "kind": "render", "scene": xml, "threads": threads, "schedule": schedule}))
        out["first_frame"].append(heavy("cairn: the viewer's first frame" + tag, {
            "kind": "first_frame", "scene": xml, "target_spp": 2}))
        for name, path in {**scene_files, "cairn": xml}.items():
            for threads in (1, THREADS):
                out["startup"].setdefault(name, {1: [], THREADS: []})[threads].append(heavy(
                    f"{name}: start-up and {cfg['startup_spp']} spp, {threads} thread(s)" + tag,
                    {"kind": "render", "scene": str(path), "threads": threads, "memory": False,
                     "schedule": [cfg["startup_spp"]]}))
    return out

if __name__ == "__main__":
    worker_main(lambda job: KINDS[job["kind"]](job))


# -- the report ---------------------------------------------------------------------------------
def _median(xs):
    xs = sorted(x for x in xs if x is not None)
    if not xs:
        return None
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


def _ok(runs):
    return [r for r in runs if "error" not in r]


def _at(run, spp, key="seconds"):
    """A render job's (or a Mitsuba series') figure at `spp`."""
    return next((p[key] for p in run.get("points", []) if p["spp"] == spp), None)


def summary(h) -> dict:
    """Medians over the rounds: load, render at each spp, peak memory, first frame, and each
    scene's start-up ratio (one thread's time over the pool's, from Render's creation to the
    last spp, the median of the rounds' ratios)."""
    from bench.common import THREADS
    sched = h["schedule"]
    render = {int(k): _ok(v) for k, v in h["render"].items()}
    mit = _ok(h.get("mitsuba", []))
    s = {"load": _median(r["load_seconds"] for r in _ok(h["load"])),
         "mitsuba_load": _median(r.get("load_seconds") for r in mit),
         "render": {t: {spp: _median(_at(r, spp) for r in runs) for spp in sched} for t, runs in render.items()},
         "cpu": {t: {spp: _median(_at(r, spp, "cpu_seconds") for r in runs) for spp in sched}
                 for t, runs in render.items()},
         "mitsuba": {spp: _median(_at(r, spp) for r in mit) for spp in sched},
         "mitsuba_cpu": {spp: _median(_at(r, spp, "cpu_seconds") for r in mit) for spp in sched},
         "memory": {t: max((r["peak_pss_mb"] for r in runs), default=None) for t, runs in render.items()},
         "memory_rss_sum": {t: max((r["peak_rss_sum_mb"] for r in runs), default=None) for t, runs in render.items()},
         "mitsuba_memory": max((r.get("peak_rss_mb") or 0 for r in mit), default=None) or None,
         "first_frame": _median(r["first_frame_seconds"] for r in _ok(h["first_frame"])),
         "startup": {}}
    last = sched[-1]
    # the median of the rounds' ratios: each round's one-thread run over its pool run, the
    # two measured back to back (a machine whose load drifts moves both)
    # (the cairn's own start-up runs, without memory sampling; before them, its render runs)
    runs = {"cairn": (h["render"].get(1, h["render"].get("1", [])),
                      h["render"].get(THREADS, h["render"].get(str(THREADS), [])))}
    for name, by in h["startup"].items():
        runs[name] = (by.get(1, by.get("1", [])), by.get(THREADS, by.get(str(THREADS), [])))
    for name, (one, pool) in runs.items():
        ratios = [a["points"][-1]["seconds"] / b["points"][-1]["seconds"] for a, b in zip(one, pool)
                  if "error" not in a and "error" not in b]
        if ratios:
            s["startup"][name] = _median(ratios)
    return s


def targets(data) -> list:
    """The targets of the heavy scene: (name, measured, met?)."""
    h = data.get("heavy")
    if not h:
        return []
    from bench.common import THREADS
    s, T = summary(h), []
    last = h["schedule"][-1]
    if s["startup"]:
        worst = min(s["startup"], key=s["startup"].get)
        T.append((f"start-up: the pool (2 workers) ≥ 1.8× one thread on every bench scene, start-up included "
                  f"({last} spp from Render's creation)", ", ".join(f"{k} {v:.2f}×" for k, v in s["startup"].items()),
                  s["startup"][worst] >= 1.8))
    if s["first_frame"] is not None:
        T.append(("start-up: the viewer's first frame of the cairn ≤ 1 s after the scene has loaded",
                  f"{s['first_frame']:.2f} s", s["first_frame"] <= 1.0))
    if s["load"] is not None:
        if s["mitsuba_load"]:
            x = s["load"] / s["mitsuba_load"]
            T.append(("load: the cairn ≤ 1.5× Mitsuba 3's load_file", f"{x:.2f}× ({s['load']:.2f} s against "
                      f"{s['mitsuba_load']:.2f} s)", x <= 1.5))
        else:
            T.append(("load: the cairn ≤ 1.5× Mitsuba 3's load_file", f"{s['load']:.2f} s; Mitsuba 3: {h['peer']}", None))
    mem = s["memory"].get(THREADS)
    if mem is not None:
        T.append(("memory: the cairn's peak ≤ 1.5 GB for the whole process tree at 512² on 2 cores",
                  f"{mem / 1024:.2f} GB (proportional set sizes; sum of peak RSS {s['memory_rss_sum'][THREADS] / 1024:.2f} GB)",
                  mem <= 1.5 * 1024))
    pl, mi = s["render"].get(THREADS, {}).get(last), s["mitsuba"].get(last)
    if pl is not None:
        T.append((f"render: the cairn at {last} spp, all cores, ≤ 2× Mitsuba 3 scalar_rgb's time",
                  f"{pl / mi:.2f}× ({pl:.2f} s, start-up included, against {mi:.2f} s)" if mi else
                  f"{pl:.2f} s; Mitsuba 3: {h['peer']}", pl <= 2 * mi if mi else None))
    pc, mc = s["cpu"].get(THREADS, {}).get(last), s["mitsuba_cpu"].get(last)
    if pc and mc:        # on a busy machine the wall times say how the processes were scheduled
        T.append((f"(information) render, CPU seconds: the cairn at {last} spp, all cores, against Mitsuba 3 "
                  "scalar_rgb's", f"{pc / mc:.2f}× ({pc:.2f} s of the process tree against {mc:.2f} s)", None))
    return T


def report_lines(data) -> list[str]:
    h = data.get("heavy")
    if not h:
        return []
    from bench.common import THREADS
    from bench.report import g, table
    s = summary(h)
    n = len(h["load"])
    L = ["## A heavy scene\n",
         f"The cairn (bench/cairn.py: 440 PLY meshes, {_ok(h['load'])[0]['n_triangles']:,} triangles, an HDR sky, "
         f"gaussian film, 512², generated into bench/cache), {n} round(s), each measurement in a fresh process, "
         "the rounds interleaved; medians. PathLab's render is timed from the creation of its Render (start-up "
         "included: workers, tracers) to each spp; Mitsuba 3's renders are independent renders after its load "
         "and an untimed 1-spp render. Peak memory: the sum of the proportional set sizes of the process and "
         "its workers (forked workers share the scene's pages), sampled every 50 ms; in brackets the sum of "
         "their peak RSS, which counts shared pages once per process. The start-up ratios come from runs "
         "of their own, which sample no memory (reading the workers' smaps_rollup costs the pool's cores CPU "
         "time).\n"]
    rows = [["load", g(s["load"]), g(s["load"]), g(s["mitsuba_load"])]]
    for spp in h["schedule"]:
        rows.append([f"render, {spp} spp", g(s["render"].get(THREADS, {}).get(spp)),
                     g(s["render"].get(1, {}).get(spp)), g(s["mitsuba"].get(spp))])
        rows.append([f"CPU seconds, {spp} spp", g(s["cpu"].get(THREADS, {}).get(spp)),
                     g(s["cpu"].get(1, {}).get(spp)), g(s["mitsuba_cpu"].get(spp))])

    def mem(t):
        m = s["memory"].get(t)
        return "–" if m is None else f"{m / 1024:.2f} GB ({s['memory_rss_sum'][t] / 1024:.2f})"
    rows.append(["peak memory", mem(THREADS), mem(1),
                 f"{s['mitsuba_memory'] / 1024:.2f} GB" if s["mitsuba_memory"] else "–"])
    L.append(table(["", "PathLab, all cores", "PathLab, `--threads 1`", "Mitsuba 3 scalar_rgb"], rows))
    L.append("")
    loads = _ok(h["load"])
    if loads:
        L.append("PathLab's load, by part (median): parsing " + g(_median(r["describe_seconds"] for r in loads))
                 + " s, compiling " + g(_median(r["compile_seconds"] - r["bvh_seconds"] for r in loads))
                 + " s, the Embree BVH " + g(_median(r["bvh_seconds"] for r in loads)) + " s; peak memory of "
                 "the load alone " + g(max(r["peak_pss_mb"] for r in loads) / 1024) + " GB.\n")
    if s["first_frame"] is not None:
        ff = _ok(h["first_frame"])
        L.append("The viewer (uvicorn and a WebSocket page in one process, the scene loaded by the server's "
                 "catalog first): from the page's set_pane to its first frame " + ", ".join(
                     f"{r['first_frame_seconds']:.2f}" for r in ff) + " s.\n")
    rows = [[name, g(x)] for name, x in s["startup"].items()]
    L.append(f"Start-up included, the pool's speed-up over one thread (the time from Render's creation to "
             f"{h['schedule'][-1]} spp on the cairn, to the small scenes' own spp, one thread over two workers; the median "
             f"of the rounds' ratios, each round's two runs back to back):\n")
    L.append(table(["scene", "one thread / pool"], rows))
    L.append("")
    return L
