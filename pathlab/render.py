"""`pathlab render`: one progressive render to a number of passes or a time budget, its
image layers, and the files written for it (images, and NAME.json beside them)."""
from __future__ import annotations

import os
import time as clock
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from renderer import Render, Settings
from renderer.imageio import save_image, save_json
from renderer.metrics import relmse

from .common import (BatchError, check_output, file_sha256, film_size, integrator_values,
                     load_reference, mistake, prepare, stamp)
from .progress import Progress, Progressive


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
    path, sc, st = prepare(scene, settings, defaults, resolution, setting_values)
    outs = [check_output(o) for o in ([out] if isinstance(out, (str, os.PathLike)) else list(out or ()))]
    if spp is not None and time is not None:
        raise BatchError("give spp or time, not both")
    if spp is not None and (not isinstance(spp, (int, np.integer)) or spp < 1):
        raise BatchError(f"spp must be a whole number ≥ 1, not {spp!r}")
    if time is not None and not time > 0:
        raise BatchError(f"the time budget must be > 0 seconds, not {time!r}")
    target = int(spp) if spp is not None else (None if time is not None else sc.sensor.spp)
    size = film_size(sc, st)
    ref = load_reference(reference, size, downsample_reference) if reference is not None else None
    interrupted = False
    wall0 = clock.perf_counter()
    r = Render(sc, st)
    bar = Progress(path.stem, progress)
    prog = Progressive(r, bar)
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
    integ = integrator_values(sc, st)
    layers = derived_layers(buffers, st.estimator, integ["max_depth"])
    image = r.mean()
    res = RenderResult(image=image, variance=r.variance(), stderr=r.stderr(), layers=layers,
                       spp=r.spp, seconds=prog.seconds, interrupted=interrupted, settings=st,
                       meta={})
    if ref is not None:
        res.relmse = relmse(image, ref)
    res.meta = {
        **stamp(), "operation": "render",
        "scene": str(path), "scene_sha256": file_sha256(path), "defines": dict(defaults or {}),
        "settings": st.to_dict(), "mistake": mistake(st), "integrator": integ, "seed": st.seed,
        "sampler": r.tracer.sampler.name, "width": r.width, "height": r.height, "spp": r.spp, "requested_spp": target,
        "time_budget": time, "seconds": prog.seconds, "wall_seconds": clock.perf_counter() - wall0,
        "interrupted": interrupted, "counters": r.stats,
        "layers": ["variance", "stderr", *layers],
        "reference": str(reference) if reference is not None else None,
        "relmse": res.relmse,
    }
    if outs:
        res.files = write_render(res, outs, exposure)
    return res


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
