"""Scripted rendering: the operations behind `pathlab render | compare | bench | sweep`.

    from pathlab import batch
    res = batch.render("cbox", spp=16, estimator="nee", buffers=("direct",), out="cbox.exr")
    res.image, res.stderr, res.layers["direct"]           # (H, W, 3) float32 arrays
    grid = batch.compare("veach_mis", estimators=("bsdf", "nee", "mis"), spp=(1, 4, 16))
    grid.figure                                           # a PIL image: rows estimators, columns spp
    b = batch.bench("cbox", "scenes/references/cbox.npy", budget=10)
    b.figure, b.records, b.summary                        # relMSE against spp and seconds
    s = batch.sweep("sweep.toml", out="runs/")            # scenes x settings x spp, in chunks

Everything here uses only the renderer's public interface (load_scene, Render, Settings) and
writes every file atomically. A render is driven in a worker thread so that Ctrl-C (a
KeyboardInterrupt in the main thread) cancels it between passes and what was rendered so far
is still consistent and can be written.

Sweeps split every image into fixed-size chunks of passes; chunk j has its own seed, derived
from (sweep seed, j) alone, and the chunks' sums are merged in chunk order, so a sweep's
images are bit-identical however many workers, processes or machines ran it.
"""
from __future__ import annotations

import csv
import datetime
import hashlib
import io
import itertools
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from renderer import __version__, load_scene
from renderer.errors import PathLabError, SettingsError
from renderer.imageio import FORMATS, atomic_path, read_exr, save_image, save_json, tonemap
from renderer.render import Render
from renderer.settings import BUFFERS, ESTIMATORS, Settings

SCENES_DIR = Path(__file__).resolve().parent.parent / "scenes"
STEP_SECONDS = 0.25          # a step of passes lasts about this long (progress, Ctrl-C latency)
DEFAULT_CHUNK = 16           # passes per sweep chunk
PEERS = ("mitsuba",)
DASK_CONNECT_TIMEOUT = 15    # seconds to reach a Dask scheduler


class BatchError(PathLabError):
    """A batch job cannot run as asked (bad arguments, missing files, size mismatch)."""


# -- small helpers shared by the operations ------------------------------------------------
def resolve_scene(scene) -> Path:
    """A scene file, or the name of a built-in scene ('cbox', 'veach_mis', ...)."""
    p = Path(scene)
    if p.is_file():
        return p
    if p.exists():
        raise BatchError(f"scene {str(scene)!r} is not a file")
    name = str(scene)
    builtin = SCENES_DIR / (name if name.endswith(".xml") else name + ".xml")
    if os.sep not in name and builtin.is_file():
        return builtin
    known = ", ".join(sorted(q.stem for q in SCENES_DIR.glob("*.xml")))
    raise BatchError(f"no scene file {name!r} (and no built-in scene of that name"
                     + (f"; built-in: {known})" if known else ")"))


def file_sha256(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def relmse(image, reference) -> float:
    """mean((x − r)² / (r² + 0.01)) over all pixels and channels."""
    x = np.asarray(image, np.float64)
    r = np.asarray(reference, np.float64)
    return float(np.mean((x - r) ** 2 / (r * r + 1e-2)))


def parse_resolution(value) -> tuple[int | None, int | None]:
    """'WxH', (W, H) or None."""
    if value is None:
        return None, None
    if isinstance(value, str):
        try:
            w, h = (int(x) for x in value.lower().split("x"))
        except ValueError:
            raise BatchError(f"resolution {value!r} is not WxH, e.g. 256x256") from None
    else:
        try:
            w, h = (int(x) for x in value)
        except (TypeError, ValueError):
            raise BatchError(f"resolution {value!r} is not (width, height)") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise BatchError(f"resolution {w}x{h}: width and height must be in 1..16384")
    return w, h


def check_writable_folder(folder: Path, what: str = "output"):
    """The folder exists and a file can really be created in it (os.access lies for root)."""
    folder = Path(folder) if str(folder) else Path(".")
    if not folder.is_dir():
        raise BatchError(f"{what} folder {str(folder)!r} does not exist")
    try:
        fd, probe = tempfile.mkstemp(prefix=".pathlab-probe-", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        raise BatchError(f"{what} folder {str(folder)!r} is not writable") from None


def check_output(path, formats=FORMATS) -> Path:
    """An output file name with a known extension in a writable folder (checked up front,
    before any rendering)."""
    path = Path(path)
    if path.suffix.lower() not in formats:
        raise BatchError(f"{path.name}: the output must end in {', '.join(formats)}")
    if path.is_dir():
        raise BatchError(f"output {str(path)!r} is a folder")
    check_writable_folder(path.parent)
    return path


def make_output_dir(path) -> Path:
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise BatchError(f"output {str(path)!r} exists and is not a folder")
    if not path.exists():
        check_writable_folder(path.parent if str(path.parent) else Path("."))
        path.mkdir(parents=False)
    check_writable_folder(path)
    return path


def load_reference(path, size: tuple[int, int] | None = None, downsample: bool = False):
    """A reference image (H, W, 3) float32 from .npy or .exr. With `size` = (W, H) it must
    match the render; `downsample` box-filters a reference whose size is an integer multiple
    (exact for the box pixel filter: a big pixel is the mean of the small ones)."""
    p = Path(path)
    if not p.is_file():
        raise BatchError(f"no reference file {str(path)!r}")
    try:
        if p.suffix.lower() == ".npy":
            ref = np.load(p, allow_pickle=False)
        elif p.suffix.lower() == ".exr":
            layers = read_exr(p)
            key = next((k for k in ("RGB", "RGBA") if k in layers), None)
            if key is None:
                raise BatchError(f"reference {p.name}: no RGB layer in the EXR")
            ref = layers[key]
        else:
            raise BatchError(f"reference {p.name}: use a .npy or .exr file")
    except BatchError:
        raise
    except Exception as e:  # a corrupt file of the right name
        raise BatchError(f"reference {p.name} cannot be read: {e}") from None
    ref = np.asarray(ref)
    if ref.ndim != 3 or ref.shape[2] < 3:
        raise BatchError(f"reference {p.name} has shape {ref.shape}, not (H, W, 3)")
    ref = np.ascontiguousarray(ref[..., :3], np.float32)
    if not np.isfinite(ref).all():
        raise BatchError(f"reference {p.name} holds NaN or infinite values")
    if size is not None:
        w, h = size
        rh, rw = ref.shape[:2]
        if (rw, rh) != (w, h):
            fx, fy = rw // w, rh // h
            exact = fx == fy and fx >= 1 and fx * w == rw and fy * h == rh
            if downsample and exact:
                ref = ref.reshape(h, fy, w, fx, 3).astype(np.float64).mean(axis=(1, 3)).astype(np.float32)
            else:
                hint = f"render at --resolution {rw}x{rh}"
                if exact and not downsample:
                    hint += " or box-filter the reference down (--downsample-reference)"
                raise BatchError(f"reference {p.name} is {rw}x{rh} but the render is {w}x{h}: {hint}")
    return ref


def _prepare(scene, settings, defaults, resolution, kw):
    """(scene file, loaded scene, Settings) from what a caller handed us."""
    if hasattr(scene, "desc") and hasattr(scene, "sensor"):     # an already loaded scene
        sc, path = scene, Path(scene.desc.path)
    else:
        path = resolve_scene(scene)
        sc = load_scene(path, dict(defaults or {}))
    st = settings if settings is not None else Settings()
    if not isinstance(st, Settings):
        raise BatchError("settings must be a renderer.Settings")
    w, h = parse_resolution(resolution)
    if w is not None:
        kw = {**kw, "width": w, "height": h}
    if kw:
        unknown = sorted(set(kw) - {f.name for f in fields(Settings)})
        if unknown:
            raise BatchError(f"unknown setting {unknown[0]!r}; settings are "
                             + ", ".join(f.name for f in fields(Settings)))
        if "buffers" in kw:
            kw["buffers"] = tuple(kw["buffers"])
        st = st.replace(**kw)
    return path, sc, st


def _film_size(sc, st) -> tuple[int, int]:
    return (st.width or sc.sensor.width, st.height or sc.sensor.height)


def _integrator(sc, st) -> dict:
    """The integrator values a render really uses (settings override the scene's)."""
    return {"max_depth": st.max_depth if st.max_depth is not None else sc.integrator.max_depth,
            "rr_depth": st.rr_depth if st.rr_depth is not None else sc.integrator.rr_depth,
            "hide_emitters": (st.hide_emitters if st.hide_emitters is not None
                              else sc.integrator.hide_emitters),
            "russian_roulette": st.russian_roulette}


def _stamp() -> dict:
    return {"renderer": "pathlab", "version": __version__, "python": platform.python_version(), "numpy": np.__version__,
            "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}


ESTIMATOR_LABELS = {"bsdf": "BSDF sampling", "nee": "light sampling", "mis": "MIS"}


def estimator_label(estimator: str, settings: Settings | None = None) -> str:
    label = ESTIMATOR_LABELS.get(estimator, estimator)
    if estimator == "mis" and settings is not None:
        label += f" ({settings.heuristic})"
    return label


def derived_layers(buffers: dict, estimator: str, max_depth: int) -> dict:
    """The image layers a student asks for, from the film's buffer means (name → (H, W, 3)):
    emitted / direct / indirect, bounce0.. (up to the last possible bounce), strategy_light /
    strategy_bsdf, and under MIS the mean first-vertex weight of each strategy per pixel,
    mis_weight_light / mis_weight_bsdf = weight / count where count > 0 (else 0)."""
    out = {}
    for name, value in buffers.items():
        if name.startswith("bounce"):
            if max_depth != -1 and int(name[6:]) >= max_depth:
                continue
            out[name] = value
        elif name.startswith(("weight_", "count_")):
            continue
        else:
            out[name] = value
    if estimator == "mis":
        for s in ("light", "bsdf"):
            wsum, count = buffers.get(f"weight_{s}"), buffers.get(f"count_{s}")
            if wsum is None or count is None:
                continue
            with np.errstate(divide="ignore", invalid="ignore"):
                mean_w = np.where(count > 0, wsum / np.where(count > 0, count, 1), 0)
            out[f"mis_weight_{s}"] = mean_w.astype(np.float32)
    return out


# -- driving a progressive render ----------------------------------------------------------
def _step(r: Render, n: int) -> int:
    """r.step(n) in a worker thread. On Ctrl-C the step is cancelled, and only once it has
    returned (the film consistent again) is the KeyboardInterrupt passed on."""
    box = {}

    def work():
        try:
            box["done"] = r.step(n)
        except BaseException as e:  # noqa: BLE001 - handed to the caller's thread
            box["error"] = e

    t = threading.Thread(target=work, name="pathlab-step", daemon=True)
    interrupted = False
    started = False
    while True:
        # every statement of the wait is inside the try: a Ctrl-C landing anywhere here
        # must still wait for the step to finish (or the film would be read mid-pass)
        try:
            if not started:
                started = True
                t.start()
            if interrupted:
                r.cancel()
            if not t.is_alive():
                break
            t.join(0.1)
        except KeyboardInterrupt:
            interrupted = True
    if "error" in box:
        raise box["error"]
    if interrupted:
        raise KeyboardInterrupt
    return box["done"]


class _Bar:
    """A progress line on stderr (only on a terminal, only once a render lasts > 0.5 s):
    spp, samples/s and the time left."""

    WIDTH = 30

    def __init__(self, desc: str, enabled: bool | None = None, stream=None):
        self.stream = stream or sys.stderr
        if enabled is None:
            enabled = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.enabled = enabled
        self.desc = desc
        self.shown = False
        self.t0 = time.perf_counter()

    def update(self, fraction: float, text: str):
        if not self.enabled or time.perf_counter() - self.t0 < 0.5:
            return
        fraction = min(max(fraction, 0.0), 1.0)
        full = int(round(fraction * self.WIDTH))
        bar = "#" * full + "-" * (self.WIDTH - full)
        self.stream.write(f"\r{self.desc}: {100 * fraction:3.0f}% [{bar}] {text}\x1b[K")
        self.stream.flush()
        self.shown = True

    def close(self):
        if self.shown:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
            self.shown = False


def _progress_text(spp, rate, left=None) -> str:
    text = f"{spp} spp, {rate / 1e6:.2f} M samples/s"
    if left is not None:
        text += f", {_duration(left)} left"
    return text


def _duration(s: float) -> str:
    s = max(0.0, s)
    if s < 60:
        return f"{s:.1f} s"
    m, s = divmod(int(round(s)), 60)
    if m < 60:
        return f"{m}:{s:02d}"
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}"


class _Progressive:
    """Steps a Render towards a number of passes or a time budget, in steps of about
    STEP_SECONDS. `seconds` is the time spent rendering (the clock of relMSE-vs-time)."""

    def __init__(self, r: Render, bar: _Bar | None = None):
        self.r = r
        self.bar = bar
        self.seconds = 0.0
        self.pass_seconds = None

    def advance(self, spp: int | None = None, seconds: float | None = None):
        """More passes until r.spp ≥ spp or `seconds` of rendering are used up: a pass is
        not started when less than half of it would fit in the budget (at least one pass is
        always rendered). Raises KeyboardInterrupt after a clean cancel."""
        r = self.r
        while True:
            n = max(1, int(STEP_SECONDS / self.pass_seconds)) if self.pass_seconds else 1
            if spp is not None:
                if r.spp >= spp:
                    return
                n = min(n, spp - r.spp)
            if seconds is not None:
                remaining = seconds - self.seconds
                if r.spp >= 1 and (remaining <= 0 or (self.pass_seconds is not None and
                                                      remaining < 0.5 * self.pass_seconds)):
                    return
                if self.pass_seconds:
                    n = min(n, max(1, int(round(remaining / self.pass_seconds))))
            t0 = time.perf_counter()
            done = _step(r, n)
            dt = time.perf_counter() - t0
            self.seconds += dt
            if done:
                self.pass_seconds = dt / done
            if self.bar is not None:
                self._show(spp, seconds)
            if done < n:
                return

    def _show(self, spp, seconds):
        r = self.r
        rate = r.stats["samples_per_second"]
        if seconds is not None and (spp is None or (seconds - self.seconds) <
                                    (spp - r.spp) * (self.pass_seconds or 0)):
            frac, left = self.seconds / seconds, seconds - self.seconds
        elif spp is not None:
            frac, left = r.spp / spp, (spp - r.spp) * (self.pass_seconds or 0)
        else:
            frac, left = 0.0, None
        self.bar.update(frac, _progress_text(r.spp, rate, left))


# -- render -----------------------------------------------------------------------------
@dataclass
class RenderResult:
    """A finished (or interrupted) render: arrays are (H, W, 3) float32 linear RGB."""
    image: np.ndarray
    variance: np.ndarray
    stderr: np.ndarray
    layers: dict
    spp: int
    seconds: float
    interrupted: bool
    settings: Settings
    meta: dict
    relmse: float | None = None
    files: list = field(default_factory=list)


def render(scene, settings: Settings | None = None, *, spp: int | None = None,
           time: float | None = None, out=(), exposure: float = 0.0, defaults: dict | None = None,
           resolution=None, reference=None, downsample_reference: bool = False,
           progress: bool | None = None, **setting_values) -> RenderResult:
    """Render `scene` (a file, a built-in name or a loaded scene) for `spp` passes, or for
    `time` seconds (neither: the scene's sample count). Settings come from `settings` and/or
    keyword values (estimator="nee", max_depth=2, buffers=("direct",), seed=3, ...);
    resolution="WxH" overrides the film size. `out` is a path or a list of paths (.exr keeps
    mean, variance, stderr and every layer; .png and .npy write the layers beside the image
    as NAME.LAYER.png|npy), each with NAME.json holding what was rendered. With a reference
    image the result's relMSE is computed too. Ctrl-C ends the render early; the result
    (and the files) hold the passes finished so far and `interrupted` is True."""
    path, sc, st = _prepare(scene, settings, defaults, resolution, setting_values)
    outs = [check_output(o) for o in ([out] if isinstance(out, (str, os.PathLike)) else list(out or ()))]
    if spp is not None and time is not None:
        raise BatchError("give spp or time, not both")
    if spp is not None and (not isinstance(spp, (int, np.integer)) or spp < 1):
        raise BatchError(f"spp must be a whole number ≥ 1, not {spp!r}")
    if time is not None and not time > 0:
        raise BatchError(f"the time budget must be > 0 seconds, not {time!r}")
    target = int(spp) if spp is not None else (None if time is not None else sc.sensor.spp)
    size = _film_size(sc, st)
    ref = load_reference(reference, size, downsample_reference) if reference is not None else None
    interrupted = False
    wall0 = _now()
    r = Render(sc, st)
    bar = _Bar(path.stem, progress)
    prog = _Progressive(r, bar)
    try:
        prog.advance(spp=target, seconds=time)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
        r.close()
    if r.spp == 0:
        raise KeyboardInterrupt
    buffers = {name: r.buffer(name) for name in r.film.buffers}
    integ = _integrator(sc, st)
    layers = derived_layers(buffers, st.estimator, integ["max_depth"])
    image = r.mean()
    res = RenderResult(image=image, variance=r.variance(), stderr=r.stderr(), layers=layers,
                       spp=r.spp, seconds=prog.seconds, interrupted=interrupted, settings=st,
                       meta={})
    if ref is not None:
        res.relmse = relmse(image, ref)
    res.meta = {
        **_stamp(), "operation": "render",
        "scene": str(path), "scene_sha256": file_sha256(path), "defines": dict(defaults or {}),
        "settings": st.to_dict(), "integrator": integ, "seed": st.seed,
        "width": r.width, "height": r.height, "spp": r.spp, "requested_spp": target,
        "time_budget": time, "seconds": prog.seconds, "wall_seconds": _now() - wall0,
        "interrupted": interrupted, "counters": r.stats,
        "layers": ["variance", "stderr", *layers],
        "reference": str(reference) if reference is not None else None,
        "relmse": res.relmse,
    }
    if outs:
        res.files = write_render(res, outs, exposure)
    return res


def _now():
    return time.perf_counter()


def write_render(res: RenderResult, outs, exposure: float = 0.0) -> list[str]:
    """Write the images of a render and NAME.json beside each (see render())."""
    files, sidecars = [], {}
    for out in outs:
        out = Path(out)
        ext = out.suffix.lower()
        if ext == ".exr":
            save_image(out, res.image, {"variance": res.variance, "stderr": res.stderr, **res.layers})
            files.append(str(out))
        else:
            save_image(out, res.image, exposure=exposure)
            files.append(str(out))
            extra = dict(res.layers)
            if ext == ".npy":
                extra = {"variance": res.variance, "stderr": res.stderr, **extra}
            for name, layer in extra.items():
                p = out.with_name(f"{out.stem}.{name}{out.suffix}")
                weights = name.startswith("mis_weight")
                save_image(p, layer, exposure=0.0 if weights else exposure)
                files.append(str(p))
        sidecars.setdefault(out.with_suffix(".json"), []).append(out)
    for js in sidecars:
        meta = dict(res.meta, files=files, exposure=exposure)
        save_json(js, meta)
        files.append(str(js))
    return files


# -- compare: the grid of figures -----------------------------------------------------------
@dataclass
class CompareResult:
    """A grid of renders: rows estimators, columns spp (or seconds)."""
    rows: list
    columns: list
    mode: str                       # "spp" or "time"
    cells: list                     # dicts: estimator, column, spp, seconds, relmse, image
    figure: object                  # PIL.Image.Image of the labelled grid
    meta: dict
    reference: np.ndarray | None = None
    files: list = field(default_factory=list)

    def image(self, estimator: str, column):
        for c in self.cells:
            if c["estimator"] == estimator and c["column"] == column:
                return c["image"]
        raise KeyError((estimator, column))


def compare(scene, estimators=("bsdf", "nee", "mis"), spp=(1, 4, 16), *,
            equal_time=None, reference=None, downsample_reference: bool = False, out=None,
            exposure: float = 0.0, settings: Settings | None = None, defaults: dict | None = None,
            resolution=None, progress: bool | None = None, **setting_values) -> CompareResult:
    """Render `scene` once per estimator with the same seed, keeping the image at each spp of
    `spp` (or, with equal_time=[seconds, ...], after each time budget): a labelled grid,
    rows estimators and columns spp or time, with relMSE under each cell when a reference
    is given (and the reference as a last column). `out` (.png) gets the grid, and
    out.json the figures."""
    path, sc, st = _prepare(scene, settings, defaults, resolution, setting_values)
    rows = _estimator_list(estimators)
    if equal_time is not None:
        columns = _positive_list(equal_time, "equal_time", float)
        mode = "time"
    else:
        columns = _positive_list(spp, "spp", int)
        mode = "spp"
    columns = sorted(set(columns))
    outp = check_output(out, (".png",)) if out is not None else None
    size = _film_size(sc, st)
    ref = load_reference(reference, size, downsample_reference) if reference is not None else None
    cells = []
    bar = _Bar(f"{path.stem} grid", progress)
    try:
        for i, est in enumerate(rows):
            r = Render(sc, st.replace(estimator=est))
            prog = _Progressive(r)
            try:
                for k, col in enumerate(columns):
                    if mode == "spp":
                        prog.advance(spp=col)
                    else:
                        prog.advance(seconds=col)
                    img = r.mean()
                    cells.append({"estimator": est, "label": estimator_label(est, st),
                                  "column": col, "spp": r.spp, "seconds": prog.seconds,
                                  "samples_per_second": r.stats["samples_per_second"],
                                  "relmse": relmse(img, ref) if ref is not None else None,
                                  "image": img})
                    bar.update((i + (k + 1) / len(columns)) / len(rows),
                               f"{est}: " + _progress_text(r.spp, r.stats["samples_per_second"]))
            finally:
                r.close()
    finally:
        bar.close()
    fig = grid_figure(rows, columns, mode, cells, ref, exposure,
                      title=f"{path.name}  {size[0]}x{size[1]}  seed {st.seed}",
                      labels={e: estimator_label(e, st) for e in rows})
    meta = {**_stamp(), "operation": "compare", "scene": str(path),
            "scene_sha256": file_sha256(path), "defines": dict(defaults or {}),
            "settings": st.to_dict(), "integrator": _integrator(sc, st), "seed": st.seed,
            "width": size[0], "height": size[1], "mode": mode, "rows": rows, "columns": columns,
            "exposure": exposure, "reference": str(reference) if reference is not None else None,
            "cells": [{k: v for k, v in c.items() if k != "image"} for c in cells]}
    res = CompareResult(rows=rows, columns=columns, mode=mode, cells=cells, figure=fig,
                        meta=meta, reference=ref)
    if outp is not None:
        with atomic_path(outp) as tmp:
            fig.save(tmp, format="PNG")
        js = outp.with_suffix(".json")
        meta["files"] = [str(outp), str(js)]
        save_json(js, meta)
        res.files = meta["files"]
    return res


def _estimator_list(estimators) -> list[str]:
    if isinstance(estimators, str):
        estimators = [e.strip() for e in estimators.split(",") if e.strip()]
    estimators = list(estimators)
    if not estimators:
        raise BatchError("no estimator given")
    for e in estimators:
        if e not in ESTIMATORS:
            raise BatchError(f"unknown estimator {e!r}; choose from {', '.join(ESTIMATORS)}")
    if len(set(estimators)) != len(estimators):
        raise BatchError(f"estimator listed twice in {','.join(estimators)}")
    return estimators


def _positive_list(values, name, kind) -> list:
    if isinstance(values, str):
        values = [v.strip() for v in values.split(",") if v.strip()]
    elif isinstance(values, (int, float)):
        values = [values]
    out = []
    for v in values:
        try:
            x = kind(v)
            if kind is int and isinstance(v, float) and v != int(v):
                raise ValueError
        except (TypeError, ValueError):
            raise BatchError(f"{name}: {v!r} is not a {'whole number' if kind is int else 'number'}") from None
        if not (x > 0 and math.isfinite(x)):
            raise BatchError(f"{name}: {v!r} must be > 0")
        out.append(x)
    if not out:
        raise BatchError(f"{name}: no value given")
    return out


def _font(size: int):
    from PIL import ImageFont
    try:
        return ImageFont.load_default(size=size)
    except TypeError:           # Pillow < 10.1: the bitmap font of one size
        return ImageFont.load_default()


def _column_label(mode, col) -> str:
    return f"{col} spp" if mode == "spp" else f"{col:g} s"


def grid_figure(rows, columns, mode, cells, reference=None, exposure=0.0, title="", labels=None):
    """The labelled grid as a PIL image (white background, black text; cells enlarged by
    whole factors, nearest neighbour, so that the noise stays visible)."""
    from PIL import Image, ImageDraw
    labels = labels or {}
    font, small = _font(15), _font(12)
    probe = ImageDraw.Draw(Image.new("RGB", (1, 1)))

    def text_size(text, f):
        x0, y0, x1, y1 = probe.textbbox((0, 0), text, font=f)
        return x1 - x0, y1 - y0

    by = {(c["estimator"], c["column"]): c for c in cells}
    first = cells[0]["image"] if cells else reference
    h, w = first.shape[:2]
    scale = max(1, math.ceil(160 / max(w, h)))
    cw, ch = w * scale, h * scale
    pad, line = 8, text_size("Ag", small)[1] + 4
    ncols = len(columns) + (1 if reference is not None else 0)

    def caption(c):
        lines = []
        if c.get("relmse") is not None:
            lines.append(f"relMSE {c['relmse']:.4g}")
        lines.append(f"{c['spp']} spp, {c['seconds']:.2f} s")
        return lines

    captions = {k: caption(c) for k, c in by.items()}
    n_lines = max((len(v) for v in captions.values()), default=1)
    col_w = max([cw] + [text_size(t, small)[0] for v in captions.values() for t in v]
                + [text_size(_column_label(mode, c), font)[0] for c in columns]) + pad
    label_w = max([text_size(labels.get(e, e), font)[0] for e in rows] + [text_size("reference", font)[0]]) + 2 * pad
    head = text_size("Ag", font)[1] + 2 * pad
    title_h = text_size("Ag", small)[1] + pad if title else 0
    row_h = ch + n_lines * line + pad
    W = label_w + ncols * col_w + pad
    H = title_h + head + len(rows) * row_h + pad
    img = Image.new("RGB", (W, H), "white")
    d = ImageDraw.Draw(img)
    if title:
        d.text((pad, pad // 2), title, fill=(80, 80, 80), font=small)
    heads = [_column_label(mode, c) for c in columns] + (["reference"] if reference is not None else [])
    for j, t in enumerate(heads):
        tw, _ = text_size(t, font)
        d.text((label_w + j * col_w + (col_w - pad - tw) // 2, title_h + pad), t, fill="black", font=font)
    for i, est in enumerate(rows):
        y = title_h + head + i * row_h
        t = labels.get(est, est)
        _, th = text_size(t, font)
        d.text((pad, y + (ch - th) // 2), t, fill="black", font=font)
        for j, col in enumerate(columns):
            x = label_w + j * col_w + (col_w - pad - cw) // 2
            c = by.get((est, col))
            if c is None:
                continue
            tile = Image.fromarray(tonemap(c["image"], exposure), "RGB")
            if scale > 1:
                tile = tile.resize((cw, ch), Image.NEAREST)
            img.paste(tile, (x, y))
            for k, t in enumerate(captions[(est, col)]):
                tw, _ = text_size(t, small)
                d.text((label_w + j * col_w + (col_w - pad - tw) // 2, y + ch + 2 + k * line), t,
                       fill="black", font=small)
        if reference is not None and i == 0:
            x = label_w + len(columns) * col_w + (col_w - pad - cw) // 2
            tile = Image.fromarray(tonemap(reference, exposure), "RGB")
            if scale > 1:
                tile = tile.resize((cw, ch), Image.NEAREST)
            img.paste(tile, (x, y))
    return img


# -- bench: error against time and samples ---------------------------------------------------
@dataclass
class BenchResult:
    records: list                   # dicts: renderer, estimator, label, spp, seconds, relmse, efficiency
    summary: list                   # one dict per series: its last point and efficiency
    figure: object                  # matplotlib Figure: log-log plots + the efficiency table
    meta: dict
    interrupted: bool = False
    files: list = field(default_factory=list)


def bench(scene, reference, estimators=("bsdf", "nee", "mis"), budget: float = 10.0, *,
          out=None, peer: str | None = None, peer_variant: str = "auto",
          max_spp: int | None = None, settings: Settings | None = None,
          defaults: dict | None = None, resolution=None, downsample_reference: bool = False,
          progress: bool | None = None, **setting_values) -> BenchResult:
    """For each estimator, render progressively for `budget` seconds and record relMSE
    against the reference at 1, 2, 4, ... spp (and where the budget ends), with the seconds
    spent rendering. peer="mitsuba" measures Mitsuba 3 on the same scene file too (in a
    subprocess, independent renders at the same spp schedule, timed). `out` is a folder
    that gets bench.csv, bench.json and bench.png (log-log plots with the 1/N guide and
    the efficiency table, 1 / (relMSE × seconds))."""
    path, sc, st = _prepare(scene, settings, defaults, resolution, setting_values)
    rows = _estimator_list(estimators)
    try:
        budget = float(budget)
    except (TypeError, ValueError):
        raise BatchError(f"budget {budget!r} is not a number of seconds") from None
    if not (budget > 0 and math.isfinite(budget)):
        raise BatchError(f"the budget must be > 0 seconds, not {budget!r}")
    if max_spp is not None and (int(max_spp) != max_spp or max_spp < 1):
        raise BatchError(f"max_spp must be ≥ 1, not {max_spp!r}")
    if peer is not None and peer not in PEERS:
        raise BatchError(f"unknown peer {peer!r}; known: {', '.join(PEERS)}")
    if peer == "mitsuba":
        _check_mitsuba()
    outdir = make_output_dir(out) if out is not None else None
    size = _film_size(sc, st)
    if reference is None:
        raise BatchError("bench needs a reference image")
    ref = load_reference(reference, size, downsample_reference)
    records, interrupted = [], False
    bar = _Bar(f"{path.stem} bench", progress)
    try:
        for i, est in enumerate(rows):
            s = st.replace(estimator=est)
            r = Render(sc, s)
            prog = _Progressive(r)
            try:
                target = 1
                while True:
                    prog.advance(spp=target, seconds=budget)
                    img = r.mean()
                    e = relmse(img, ref)
                    records.append(_record("pathlab", est, estimator_label(est, s), r.spp,
                                           prog.seconds, e, r.stats["samples_per_second"]))
                    bar.update((i + min(1.0, prog.seconds / budget)) / len(rows),
                               f"{est}: " + _progress_text(r.spp, r.stats["samples_per_second"],
                                                           (len(rows) - i) * budget - prog.seconds))
                    if r.spp < target or prog.seconds >= budget or (max_spp and r.spp >= max_spp):
                        break
                    if prog.pass_seconds and prog.seconds + 0.5 * prog.pass_seconds > budget:
                        break
                    target = min(2 * target, max_spp) if max_spp else 2 * target
            finally:
                r.close()
        peer_info = None
        if peer == "mitsuba":
            peer_info = run_mitsuba_peer(path, sc, st, ref, budget, max_spp, peer_variant, defaults)
            records.extend(peer_info.pop("records"))
    except KeyboardInterrupt:
        interrupted = True
        peer_info = None
    finally:
        bar.close()
    if not records:
        raise KeyboardInterrupt
    summary = _bench_summary(records)
    meta = {**_stamp(), "operation": "bench", "scene": str(path),
            "scene_sha256": file_sha256(path), "defines": dict(defaults or {}),
            "settings": st.to_dict(), "integrator": _integrator(sc, st), "seed": st.seed,
            "width": size[0], "height": size[1], "budget": budget, "max_spp": max_spp,
            "reference": str(reference), "peer": peer_info, "interrupted": interrupted,
            "records": records, "summary": summary}
    fig = bench_figure(records, summary, title=f"{path.name}  {size[0]}x{size[1]}  budget {budget:g} s")
    res = BenchResult(records=records, summary=summary, figure=fig, meta=meta, interrupted=interrupted)
    if outdir is not None:
        csv_path, json_path, png_path = (outdir / f"bench.{x}" for x in ("csv", "json", "png"))
        with atomic_path(csv_path) as tmp:
            with open(tmp, "w", newline="") as f:
                wr = csv.DictWriter(f, fieldnames=list(records[0]))
                wr.writeheader()
                wr.writerows(records)
        with atomic_path(png_path) as tmp:
            fig.savefig(tmp, format="png", dpi=110)
        meta["files"] = [str(csv_path), str(json_path), str(png_path)]
        save_json(json_path, meta)
        res.files = meta["files"]
    return res


def _record(renderer_name, estimator, label, spp, seconds, e, rate):
    return {"renderer": renderer_name, "estimator": estimator, "label": label, "spp": int(spp),
            "seconds": float(seconds), "relmse": float(e),
            "efficiency": 1.0 / (e * seconds) if e > 0 and seconds > 0 else float("inf"),
            "samples_per_second": float(rate)}


def _bench_summary(records) -> list:
    """The last point of each series: the efficiency table."""
    last = {}
    for rec in records:
        last[(rec["renderer"], rec["estimator"])] = rec
    return [{"renderer": k[0], "estimator": k[1], "label": v["label"], "spp": v["spp"],
             "seconds": v["seconds"], "relmse": v["relmse"], "efficiency": v["efficiency"]}
            for k, v in last.items()]


def bench_figure(records, summary, title=""):
    """relMSE against spp and against seconds (log-log, with 1/N guides) and the
    efficiency table, as a matplotlib Figure (no pyplot: safe in notebooks and servers)."""
    from matplotlib.figure import Figure
    fig = Figure(figsize=(11, 6))
    gs = fig.add_gridspec(2, 2, height_ratios=[3.2, 1.1], hspace=0.35, wspace=0.25)
    ax_spp, ax_t, ax_tab = fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, :])
    series = {}
    for rec in records:
        series.setdefault((rec["renderer"], rec["estimator"]), []).append(rec)
    for (rend, est), pts in series.items():
        label = pts[0]["label"]
        style = "-o" if rend == "pathlab" else "--s"
        spp = [p["spp"] for p in pts]
        sec = [p["seconds"] for p in pts]
        err = [p["relmse"] for p in pts]
        ax_spp.plot(spp, err, style, label=label, ms=4)
        ax_t.plot(sec, err, style, label=label, ms=4)
    for ax, key in ((ax_spp, "spp"), (ax_t, "seconds")):
        xs = [p[key] for p in records if p[key] > 0]
        es = [p["relmse"] for p in records if p[key] > 0 and p["relmse"] > 0]
        if xs and es:
            x0, x1 = min(xs), max(xs)
            if x1 <= x0:
                x1 = x0 * 2
            # the 1/N guide through the geometric mean of the first points
            firsts = [pts[0] for pts in series.values() if pts[0][key] > 0 and pts[0]["relmse"] > 0]
            gx = math.exp(np.mean([math.log(p[key]) for p in firsts]))
            gy = math.exp(np.mean([math.log(p["relmse"]) for p in firsts]))
            gxs = np.geomspace(x0, x1, 16)
            ax.plot(gxs, gy * gx / gxs, ":", color="gray", label="∝ 1/N" if key == "spp" else "∝ 1/t")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_ylabel("relMSE")
        ax.set_xlabel("samples per pixel" if key == "spp" else "seconds")
        ax.legend(fontsize=8)
    ax_spp.set_title("relMSE against spp", fontsize=10)
    ax_t.set_title("relMSE against time", fontsize=10)
    ax_tab.axis("off")
    cells = [[s["label"], str(s["spp"]), f"{s['seconds']:.2f}",
              f"{s['relmse']:.4g}", f"{s['efficiency']:.4g}"] for s in summary]
    if cells:
        tab = ax_tab.table(cellText=cells, colLabels=["estimator", "spp", "seconds", "relMSE",
                                                      "efficiency 1/(relMSE·s)"],
                           loc="center", cellLoc="center")
        tab.auto_set_font_size(False)
        tab.set_fontsize(9)
        tab.scale(1, 1.3)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


# -- the Mitsuba 3 peer ----------------------------------------------------------------------
def mitsuba_available() -> bool:
    import importlib.util
    return importlib.util.find_spec("mitsuba") is not None


def _check_mitsuba():
    if not mitsuba_available():
        raise BatchError("--peer mitsuba needs Mitsuba 3, which is not installed "
                         "(pip install 'pathlab[mitsuba]')")


def mitsuba_xml(path: Path, sc, st: Settings) -> str:
    """The scene file as Mitsuba should render it to match our render: the film size and
    the integrator values overridden the way our settings override them."""
    import xml.etree.ElementTree as ET
    tree = ET.parse(path)
    root = tree.getroot()
    w, h = _film_size(sc, st)
    integ = _integrator(sc, st)

    def set_child(parent, tag, name, value):
        for c in parent.findall(tag):
            if c.get("name") == name:
                c.set("value", value)
                return
        ET.SubElement(parent, tag, {"name": name, "value": value})

    for sensor in root.iter("sensor"):
        film = sensor.find("film")
        if film is None:
            film = ET.SubElement(sensor, "film", {"type": "hdrfilm"})
        set_child(film, "integer", "width", str(w))
        set_child(film, "integer", "height", str(h))
    integrators = root.findall("integrator")
    if not integrators:
        integrators = [ET.SubElement(root, "integrator", {"type": "path"})]
    rr = integ["rr_depth"] if integ["russian_roulette"] else 1 << 30
    for node in integrators:
        set_child(node, "integer", "max_depth", str(integ["max_depth"]))
        set_child(node, "integer", "rr_depth", str(rr))
        set_child(node, "boolean", "hide_emitters", "true" if integ["hide_emitters"] else "false")
    return ET.tostring(root, encoding="unicode")


_MITSUBA_WORKER = r"""
import json, os, sys, time
import numpy as np
cfg = json.load(sys.stdin)
def say(**kw):
    print(json.dumps(kw), flush=True)
try:
    import mitsuba as mi
except Exception as e:
    say(error=f"cannot import mitsuba: {e}"); sys.exit(1)
variants = ["llvm_ad_rgb", "scalar_rgb"] if cfg["variant"] == "auto" else [cfg["variant"]]
errors = []
for v in variants:
    try:
        mi.set_variant(v)
        mi.ScalarTransform4f()  # touch the variant
        if v.startswith("llvm"):
            import drjit as dr
            dr.eval(dr.arange(mi.Float, 4))
        break
    except Exception as e:
        errors.append(f"{v}: {e}")
else:
    say(error="no usable Mitsuba variant (" + "; ".join(errors) + ")"); sys.exit(1)
try:
    mi.Thread.thread().file_resolver().prepend(cfg["scene_dir"])
    scene = mi.load_file(cfg["xml"], **cfg["defines"])
    say(variant=mi.variant(), version=mi.__version__)
    t0 = time.perf_counter()
    np.array(mi.render(scene, spp=1, seed=cfg["seed"] + 1))   # warm-up: JIT, caches; not timed
    say(warmup=time.perf_counter() - t0)
    spp, budget, max_spp = 1, cfg["budget"], cfg["max_spp"]
    while True:
        t0 = time.perf_counter()
        img = np.array(mi.render(scene, spp=spp, seed=cfg["seed"]))
        dt = time.perf_counter() - t0
        f = os.path.join(cfg["out_dir"], f"mitsuba_{spp}.npy")
        np.save(f, np.ascontiguousarray(img[..., :3], np.float32))
        say(spp=spp, seconds=dt, file=f)
        if (max_spp and spp >= max_spp) or 2 * dt > budget:
            break
        spp = min(2 * spp, max_spp) if max_spp else 2 * spp
except Exception as e:
    say(error=f"{type(e).__name__}: {e}".splitlines()[0]); sys.exit(1)
"""


def run_mitsuba_peer(path: Path, sc, st: Settings, ref, budget: float, max_spp=None,
                     variant: str = "auto", defaults: dict | None = None) -> dict:
    """Mitsuba 3 on the same scene file in a subprocess: after an untimed warm-up render,
    independent renders at 1, 2, 4, ... spp while one fits in the budget, each timed.
    Returns {"variant", "version", "warmup_seconds", "records"}."""
    _check_mitsuba()
    with tempfile.TemporaryDirectory(prefix="pathlab-mitsuba-") as tmp:
        xml = Path(tmp) / path.name
        xml.write_text(mitsuba_xml(path, sc, st))
        cfg = {"xml": str(xml), "scene_dir": str(path.resolve().parent), "variant": variant,
               "seed": st.seed % (1 << 31), "budget": budget, "max_spp": max_spp, "out_dir": tmp,
               "defines": {k: str(v) for k, v in (defaults or {}).items()}}
        try:
            proc = subprocess.run([sys.executable, "-c", _MITSUBA_WORKER], input=json.dumps(cfg),
                                  capture_output=True, text=True, timeout=60 + 8 * budget)
        except subprocess.TimeoutExpired:
            raise BatchError("Mitsuba 3 did not finish in time") from None
        msgs = []
        for line in proc.stdout.splitlines():
            try:
                msgs.append(json.loads(line))
            except ValueError:
                pass
        err = next((m["error"] for m in msgs if "error" in m), None)
        if err or proc.returncode != 0:
            tail = (proc.stderr.strip().splitlines() or ["no output"])[-1]
            raise BatchError(f"Mitsuba 3 failed: {err or tail}")
        info = next((m for m in msgs if "variant" in m), {})
        warm = next((m["warmup"] for m in msgs if "warmup" in m), None)
        label = f"Mitsuba 3 ({info.get('variant', '?')})"
        records = []
        for m in msgs:
            if "spp" in m:
                img = np.load(m["file"])
                if img.shape != ref.shape:
                    raise BatchError(f"Mitsuba 3 rendered {img.shape[1]}x{img.shape[0]}, "
                                     f"not the reference's {ref.shape[1]}x{ref.shape[0]}")
                e = relmse(img, ref)
                rate = img.shape[0] * img.shape[1] * m["spp"] / m["seconds"] if m["seconds"] else 0.0
                records.append(_record("mitsuba", f"mitsuba-{info.get('variant', '?')}", label,
                                       m["spp"], m["seconds"], e, rate))
    return {"variant": info.get("variant"), "version": info.get("version"),
            "warmup_seconds": warm, "records": records}


# -- sweep: scenes x settings x spp in seeded chunks --------------------------------------------
SPEC_KEYS = {"scenes", "spp", "seed", "chunk", "resolution", "formats", "exposure", "settings",
             "buffers", "defines", "references", "downsample_reference"}
SWEEP_SETTINGS = {f.name for f in fields(Settings)} - {"seed", "width", "height", "threads", "buffers"}


def chunk_seed(seed: int, index: int) -> int:
    """The seed of chunk `index` of a sweep with seed `seed` (63 bits, from SHA-256)."""
    digest = hashlib.sha256(f"pathlab-sweep:{int(seed)}:{int(index)}".encode()).digest()
    return int.from_bytes(digest[:8], "little") >> 1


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
    spps = _positive_list(_as_list(spec["spp"]), "sweep: spp", int)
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
            size = _film_size(s["scene"], st)
            ref = None
            if s["name"] in refs:
                rp = Path(refs[s["name"]])
                rp = rp if rp.is_absolute() else base / rp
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
    `passes` passes of the scene with the chunk's own seed. Returns the film's sums."""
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
    with Render(sc, st) as r:
        done = r.step(task["passes"])
        if done != task["passes"]:
            raise BatchError("chunk cancelled")
        return {"key": task["key"], "sum": r.film.sum.copy(), "sumsq": r.film.sumsq.copy(),
                "buffers": {k: v.copy() for k, v in r.film.buffers.items()}, "spp": r.spp,
                "seconds": time.perf_counter() - t0, "counters": r.stats,
                "width": r.width, "height": r.height}


def merge_chunks(chunks: list[dict]) -> dict:
    """Sums of chunks added in the given (chunk) order: mean, variance (of one sample),
    stderr and the buffer means, as (H, W, 3) float32 — the same formulas as the film's."""
    w, h = chunks[0]["width"], chunks[0]["height"]
    S = np.zeros_like(chunks[0]["sum"])
    Q = np.zeros_like(chunks[0]["sumsq"])
    B = {k: np.zeros_like(v) for k, v in chunks[0]["buffers"].items()}
    n = 0
    for c in chunks:
        S += c["sum"]
        Q += c["sumsq"]
        for k in B:
            B[k] += c["buffers"][k]
        n += c["spp"]

    def image(flat):
        return flat.T.reshape(h, w, 3).astype(np.float32)

    if n >= 2:
        var = image(np.maximum(Q - S * S / n, 0) / (n - 1))
    else:
        var = np.zeros((h, w, 3), np.float32)
    return {"mean": image(S / n), "variance": var,
            "stderr": np.sqrt(var / n).astype(np.float32),
            "buffers": {k: image(v / n) for k, v in B.items()}, "spp": n}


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
                              "seed": chunk_seed(plan["seed"], j), "passes": passes,
                              "threads": None if (client is None and workers == 1) else 1}
    results, remaining = {}, {job["index"]: len(job["chunks"]) for job in jobs}
    finished: dict[int, dict] = {}
    t_start = time.perf_counter()
    bar = _Bar("sweep", progress)
    interrupted = False
    counts = {"done": 0}

    def on_result(res):
        key = tuple(res["key"])
        results[key] = res
        counts["done"] += 1
        elapsed = time.perf_counter() - t_start
        left = elapsed / counts["done"] * (len(tasks) - counts["done"])
        bar.update(counts["done"] / len(tasks), f"{counts['done']}/{len(tasks)} chunks, "
                   f"{len(finished)}/{len(jobs)} images, {_duration(left)} left")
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
    integ = _integrator(s["scene"], st)
    layers = derived_layers(m["buffers"], st.estimator, integ["max_depth"])
    seconds = sum(c["seconds"] for c in chunks)
    e = relmse(m["mean"], job["reference"]) if job["reference"] is not None else None
    name = job["name"]
    meta = {**_stamp(), "operation": "sweep", "name": name, "scene": str(s["path"]),
            "scene_sha256": s["sha256"], "defines": plan["defines"],
            "settings": {k: v for k, v in st.to_dict().items() if k not in ("seed", "threads")},
            "integrator": integ, "sweep_seed": plan["seed"], "spp": m["spp"],
            "chunk": plan["chunk"],
            "chunks": [{"index": j, "passes": n, "seed": chunk_seed(plan["seed"], j)} for j, n in job["chunks"]],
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
    index = {**_stamp(), "operation": "sweep", "spec": spec,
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
