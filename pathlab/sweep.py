"""`pathlab sweep`: scenes × settings × spp from a TOML or JSON file, rendered in seeded
chunks on local processes or a Dask cluster.

Every image is split into fixed-size chunks of passes; chunk j renders passes j·chunk …
(j + 1)·chunk − 1 with the sweep's seed (Render's first_pass), so the chunks of an image are
the passes one render of it would trace, and a stratified or Sobol sampler's strata span
them. The chunks' sums are merged in chunk order, so a sweep's images are bit-identical
however many workers, processes or machines ran it (and a 16-spp image is the first chunk
of the 64-spp one).
"""
from __future__ import annotations

import csv
import hashlib
import io
import itertools
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from renderer import BUFFERS, Film, Render, Settings, SettingsError, load_scene
from renderer.imageio import FORMATS, atomic_path, save_json
from renderer.metrics import relmse

from .common import (BatchError, file_sha256, film_size, integrator_values, load_reference,
                     make_output_dir, mistake, parse_resolution, positive_list, resolve_scene,
                     stamp)
from .progress import Progress, duration
from .render import RenderResult, derived_layers, write_render

DEFAULT_CHUNK = 16           # passes per sweep chunk
DASK_CONNECT_TIMEOUT = 15    # seconds to reach a Dask scheduler
SPEC_KEYS = {"scenes", "spp", "seed", "chunk", "resolution", "formats", "exposure", "settings",
             "buffers", "defines", "references", "downsample_reference"}
SWEEP_SETTINGS = set(Settings.options()) - {"seed", "width", "height", "threads", "buffers"}


def chunk_plan(spp: int, chunk: int) -> list[tuple[int, int]]:
    """[(chunk index, passes)]: passes [j·chunk, (j+1)·chunk), the last one shorter."""
    return [(j, min(chunk, spp - j * chunk)) for j in range(-(-spp // chunk))]


def load_spec(spec) -> tuple[dict, Path]:
    """A sweep spec from a .toml or .json file (or a dict), and the folder its relative
    paths are relative to."""
    if isinstance(spec, dict):
        return dict(spec), Path(".")
    p = Path(spec)
    if not p.is_file():
        raise BatchError(f"no sweep file {str(spec)!r}")
    text = p.read_bytes()
    try:
        if p.suffix.lower() == ".toml":
            import tomllib
            data = tomllib.loads(text.decode("utf-8"))
        elif p.suffix.lower() == ".json":
            data = json.loads(text)
        else:
            raise BatchError(f"{p.name}: a sweep file ends in .toml or .json")
    except (ValueError, UnicodeDecodeError) as e:
        raise BatchError(f"{p.name}: {str(e).splitlines()[0]}") from None
    if not isinstance(data, dict):
        raise BatchError(f"{p.name}: the sweep must be a table of keys")
    return data, p.parent


def _as_list(v):
    return list(v) if isinstance(v, (list, tuple)) else [v]


def plan_sweep(spec, base: Path = Path(".")) -> dict:
    """Validate a sweep spec and expand it into jobs (every scene × every combination of
    settings × every spp), each with its chunks. Scenes and references are checked here."""
    unknown = sorted(set(spec) - SPEC_KEYS)
    if unknown:
        raise BatchError(f"sweep: unknown key {unknown[0]!r}; keys are {', '.join(sorted(SPEC_KEYS))}")
    if "scenes" not in spec or not _as_list(spec["scenes"]):
        raise BatchError("sweep: 'scenes' lists no scene")
    if "spp" not in spec:
        raise BatchError("sweep: 'spp' is missing")
    spps = positive_list(_as_list(spec["spp"]), "sweep: spp", int)
    seed = spec.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise BatchError(f"sweep: seed must be a whole number ≥ 0, not {seed!r}")
    chunk = spec.get("chunk", DEFAULT_CHUNK)
    if not isinstance(chunk, int) or isinstance(chunk, bool) or chunk < 1:
        raise BatchError(f"sweep: chunk must be a whole number ≥ 1, not {chunk!r}")
    w, h = parse_resolution(spec.get("resolution"))
    formats = [str(f).lower().lstrip(".") for f in _as_list(spec.get("formats", ["exr"]))]
    for f in formats:
        if "." + f not in FORMATS:
            raise BatchError(f"sweep: unknown format {f!r}; choose from "
                             + ", ".join(x.lstrip(".") for x in FORMATS))
    exposure = spec.get("exposure", 0.0)
    if not isinstance(exposure, (int, float)) or isinstance(exposure, bool):
        raise BatchError(f"sweep: exposure must be a number, not {exposure!r}")
    buffers = tuple(_as_list(spec.get("buffers", [])))
    for b in buffers:
        if b not in BUFFERS:
            raise BatchError(f"sweep: unknown buffer {b!r}; choose from {', '.join(BUFFERS)}")
    defines = spec.get("defines", {})
    if not isinstance(defines, dict):
        raise BatchError("sweep: 'defines' must be a table NAME = VALUE")
    defines = {str(k): str(v) for k, v in defines.items()}
    groups = spec.get("settings", {})
    groups = [groups] if isinstance(groups, dict) else groups
    if not isinstance(groups, list) or not all(isinstance(g, dict) for g in groups):
        raise BatchError("sweep: 'settings' must be a table (or a list of tables) of settings")
    combos = []
    for g in groups:
        bad = sorted(set(g) - SWEEP_SETTINGS)
        if bad:
            raise BatchError(f"sweep: unknown setting {bad[0]!r}; settings are {', '.join(sorted(SWEEP_SETTINGS))}")
        keys = list(g)
        for values in itertools.product(*(_as_list(g[k]) for k in keys)):
            combo = dict(zip(keys, values))
            if combo not in combos:
                combos.append(combo)
    if not combos:
        combos = [{}]
    varying = [k for k in sorted({k for c in combos for k in c})
               if len({json.dumps(c.get(k)) for c in combos}) > 1]
    refs = spec.get("references", {})
    if not isinstance(refs, dict):
        raise BatchError("sweep: 'references' must be a table SCENE = FILE")
    scenes = []
    for s in _as_list(spec["scenes"]):
        q = base / s if not Path(s).is_absolute() and (base / s).is_file() else s
        path = resolve_scene(q).resolve()
        sc = load_scene(path, defines)
        scenes.append({"name": path.stem, "path": path, "sha256": file_sha256(path), "scene": sc})
    names = [s["name"] for s in scenes]
    if len(set(names)) != len(names):
        raise BatchError("sweep: two scenes have the same name: " + ", ".join(names))
    for k in refs:
        if k not in names:
            raise BatchError(f"sweep: reference for {k!r}, which is not one of the scenes ({', '.join(names)})")
    jobs = []
    for si, s in enumerate(scenes):
        for ci, combo in enumerate(combos):
            try:
                st = Settings(**combo, width=w, height=h, buffers=buffers, seed=seed)
            except (SettingsError, TypeError) as e:
                raise BatchError(f"sweep: {e}") from None
            size = film_size(s["scene"], st)
            ref = None
            if s["name"] in refs:
                rp = Path(refs[s["name"]])        # a file (relative to the spec) or a built-in name
                if not rp.is_absolute() and (rp.suffix or (base / rp).is_file()):
                    rp = base / rp
                ref = load_reference(rp, size, bool(spec.get("downsample_reference", False)))
            for n in spps:
                parts = [s["name"]] + [f"{k}-{_slug(combo.get(k))}" for k in varying] + [f"{n}spp"]
                jobs.append({"index": len(jobs), "name": "_".join(parts), "scene": si,
                             "combo": ci, "settings": st, "spp": n, "size": size,
                             "chunks": chunk_plan(n, chunk), "reference": ref,
                             "reference_path": str(refs[s["name"]]) if s["name"] in refs else None})
    return {"scenes": scenes, "combos": combos, "jobs": jobs, "seed": seed, "chunk": chunk,
            "formats": formats, "exposure": float(exposure), "defines": defines,
            "buffers": buffers, "varying": varying}


def _slug(v) -> str:
    s = str(v).lower() if not isinstance(v, bool) else ("on" if v else "off")
    return "".join(c if c.isalnum() or c in "-." else "-" for c in s)


_SCENE_CACHE: dict = {}


def render_chunk(task: dict) -> dict:
    """One chunk of a sweep (runs in a worker process, a Dask worker or in-process):
    `passes` passes of the scene from pass `first_pass` on. Returns the film's sums."""
    key = (task["scene"], task["sha256"], json.dumps(task["defines"], sort_keys=True))
    sc = _SCENE_CACHE.get(key)
    if sc is None:
        path = Path(task["scene"])
        if not path.is_file():
            raise BatchError(f"worker: no scene file {str(path)!r} on this machine")
        if file_sha256(path) != task["sha256"]:
            raise BatchError(f"worker: {path} differs from the file the sweep was planned with")
        sc = load_scene(path, task["defines"])
        _SCENE_CACHE.clear()
        _SCENE_CACHE[key] = sc
    st = Settings(**task["settings"]).replace(seed=task["seed"], threads=task["threads"])
    t0 = time.perf_counter()
    with Render(sc, st, first_pass=task["first_pass"]) as r:
        done = r.step(task["passes"])
        if done != task["passes"]:
            raise BatchError("chunk cancelled")
        total, total_sq, buffers, spp = r.sums()
        return {"key": task["key"], "sum": total, "sumsq": total_sq, "buffers": buffers, "spp": spp,
                "seconds": time.perf_counter() - t0, "counters": r.stats,
                "width": r.width, "height": r.height}


def merge_chunks(chunks: list[dict]) -> dict:
    """Sums of chunks added in the given (chunk) order to one film: mean, variance (of one
    sample), stderr and the buffer means, as (H, W, 3) float32, and spp."""
    film = Film(chunks[0]["width"], chunks[0]["height"], tuple(chunks[0]["buffers"]))
    for c in chunks:
        film.add_sums(c["sum"], c["sumsq"], c["buffers"], c["spp"])
    return {"mean": film.mean(), "variance": film.variance(), "stderr": film.stderr(),
            "buffers": {k: film.buffer(k) for k in film.buffers}, "spp": film.spp}


@dataclass
class SweepResult:
    out: Path
    jobs: list                     # dicts: name, scene, settings, spp, seconds, relmse, files, image, ...
    index: dict
    interrupted: bool = False

    def image(self, name: str):
        for j in self.jobs:
            if j["name"] == name:
                return j["image"]
        raise KeyError(name)


def sweep(spec, out, *, workers: int | None = None, scheduler: str | None = None,
          progress: bool | None = None) -> SweepResult:
    """Run a sweep (a .toml / .json file or a dict) into the folder `out`: one image per
    scene × settings × spp, NAME.{exr,png,npy} + NAME.json, and index.json / index.csv.
    Chunks run on a local process pool of `workers` processes (default: the cores; 1 runs
    in this process), or on the Dask cluster at `scheduler` ('tcp://host:8786')."""
    data, base = load_spec(spec)
    plan = plan_sweep(data, base)
    if workers is not None and (int(workers) != workers or workers < 1):
        raise BatchError(f"workers must be ≥ 1, not {workers!r}")
    outdir = make_output_dir(out)
    client = _dask_client(scheduler) if scheduler else None
    if workers is None:
        workers = _cores()
    jobs = plan["jobs"]
    # the distinct chunks: a 16-spp image is the first chunk(s) of the 64-spp one
    tasks, needed_by = {}, {}
    for job in jobs:
        s = plan["scenes"][job["scene"]]
        for j, passes in job["chunks"]:
            key = (job["scene"], job["combo"], j, passes)
            needed_by.setdefault(key, []).append(job["index"])
            if key not in tasks:
                st = job["settings"]
                tasks[key] = {"key": key, "scene": str(s["path"]), "sha256": s["sha256"],
                              "defines": plan["defines"], "settings": st.to_dict() | {"buffers": tuple(st.buffers)},
                              "seed": plan["seed"], "first_pass": j * plan["chunk"], "passes": passes,
                              "threads": None if (client is None and workers == 1) else 1}
    results, remaining = {}, {job["index"]: len(job["chunks"]) for job in jobs}
    finished: dict[int, dict] = {}
    t_start = time.perf_counter()
    bar = Progress("sweep", progress)
    interrupted = False
    counts = {"done": 0}

    def on_result(res):
        key = tuple(res["key"])
        results[key] = res
        counts["done"] += 1
        elapsed = time.perf_counter() - t_start
        left = elapsed / counts["done"] * (len(tasks) - counts["done"])
        bar.update(counts["done"] / len(tasks), f"{counts['done']}/{len(tasks)} chunks, "
                   f"{len(finished)}/{len(jobs)} images, {duration(left)} left")
        for ji in needed_by[key]:
            remaining[ji] -= 1
            if remaining[ji] == 0:
                finished[ji] = _finish_job(plan, jobs[ji], results, outdir)
                _write_index(plan, data, outdir, finished, workers, scheduler, t_start, partial=True)
        # drop chunk sums no job still waits for
        for k in [k for k in results if all(remaining[j] == 0 for j in needed_by[k])]:
            del results[k]

    try:
        order = list(tasks.values())
        if client is not None:
            _run_dask(client, order, on_result)
        elif workers == 1 or len(order) == 1:
            for t in order:
                on_result(render_chunk(t))
        else:
            _run_pool(min(workers, len(order)), order, on_result)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
        if client is not None:
            client.close()
    index = _write_index(plan, data, outdir, finished, workers, scheduler, t_start,
                         partial=False, interrupted=interrupted)
    out_jobs = [finished[i] for i in sorted(finished)]
    return SweepResult(out=outdir, jobs=out_jobs, index=index, interrupted=interrupted)


def _cores() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


def _ignore_sigint():
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _run_pool(workers, tasks, on_result):
    import concurrent.futures as cf
    import multiprocessing as mp
    with cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                                initializer=_ignore_sigint) as pool:
        futures = [pool.submit(render_chunk, t) for t in tasks]
        try:
            for f in cf.as_completed(futures):
                on_result(f.result())
        except BaseException:
            for f in futures:
                f.cancel()
            raise


def _dask_client(address):
    try:
        from distributed import Client
    except ImportError:
        raise BatchError("--scheduler needs Dask distributed (pip install 'pathlab[sweep]')") from None
    try:
        return Client(address, timeout=DASK_CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as e:
        raise BatchError(f"cannot reach the Dask scheduler at {address}: {str(e).splitlines()[0]}") from None


def _run_dask(client, tasks, on_result):
    from distributed import as_completed
    futures = [client.submit(render_chunk, t, pure=False) for t in tasks]
    try:
        for f in as_completed(futures):
            on_result(f.result())
    except BaseException:
        client.cancel(futures)
        raise


def _finish_job(plan, job, results, outdir: Path) -> dict:
    """Merge a job's chunks in chunk order and write its files."""
    s = plan["scenes"][job["scene"]]
    chunks = [results[(job["scene"], job["combo"], j, n)] for j, n in job["chunks"]]
    m = merge_chunks(chunks)
    st = job["settings"]
    integ = integrator_values(s["scene"], st)
    layers = derived_layers(m["buffers"], st.estimator, integ["max_depth"])
    seconds = sum(c["seconds"] for c in chunks)
    e = relmse(m["mean"], job["reference"]) if job["reference"] is not None else None
    name = job["name"]
    meta = {**stamp(), "operation": "sweep", "name": name, "scene": str(s["path"]),
            "scene_sha256": s["sha256"], "defines": plan["defines"],
            "settings": {k: v for k, v in st.to_dict().items() if k not in ("seed", "threads")},
            "mistake": mistake(st), "integrator": integ, "sweep_seed": plan["seed"], "spp": m["spp"],
            "chunk": plan["chunk"],
            "chunks": [{"index": j, "passes": n, "first_pass": j * plan["chunk"]} for j, n in job["chunks"]],
            "width": job["size"][0], "height": job["size"][1], "seconds": seconds,
            "layers": ["variance", "stderr", *layers], "reference": job["reference_path"],
            "relmse": e}
    res = RenderResult(image=m["mean"], variance=m["variance"], stderr=m["stderr"], layers=layers,
                       spp=m["spp"], seconds=seconds, interrupted=False, settings=st, meta=meta,
                       relmse=e)
    outs = [outdir / f"{name}.{f}" for f in plan["formats"]]
    files = write_render(res, outs, plan["exposure"])
    combo = plan["combos"][job["combo"]]
    return {"index": job["index"], "name": name, "scene": s["name"], "settings": combo,
            "estimator": st.estimator, "spp": m["spp"], "seconds": seconds, "relmse": e,
            "files": [os.path.relpath(f, outdir) for f in files],
            "image": m["mean"], "variance": m["variance"], "layers": layers}


def _write_index(plan, spec, outdir, finished, workers, scheduler, t_start, partial, interrupted=False):
    rows = [{k: v for k, v in finished[i].items() if k not in ("image", "variance", "layers")}
            for i in sorted(finished)]
    index = {**stamp(), "operation": "sweep", "spec": spec,
             "spec_sha256": hashlib.sha256(json.dumps(spec, sort_keys=True, default=str).encode()).hexdigest(),
             "seed": plan["seed"], "chunk": plan["chunk"], "jobs_planned": len(plan["jobs"]),
             "jobs_done": len(rows), "complete": len(rows) == len(plan["jobs"]),
             "interrupted": interrupted, "workers": None if scheduler else workers,
             "scheduler": scheduler, "wall_seconds": time.perf_counter() - t_start, "jobs": rows}
    save_json(outdir / "index.json", index)
    keys = ["index", "name", "scene", "estimator", "spp", "seconds", "relmse"]
    extra = sorted({k for r in rows for k in r["settings"]} - set(keys))
    buf = io.StringIO()
    wr = csv.writer(buf)
    wr.writerow(keys + extra + ["files"])
    for r in rows:
        wr.writerow([r[k] for k in keys] + [r["settings"].get(k, "") for k in extra]
                    + [" ".join(r["files"])])
    with atomic_path(outdir / "index.csv") as tmp:
        Path(tmp).write_text(buf.getvalue())
    return index
