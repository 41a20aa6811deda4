"""`pathlab compare`: a labelled grid of renders of one scene with one seed, rows estimators
and columns spp (or equal time), with relMSE and HDR-FLIP under each cell against a reference
(renderer.metrics: FLIP's exposures c_start .. c_stop come from the reference, ACES tone
mapping, 67 pixels per degree), and optionally each cell's FLIP error map as a PNG."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from renderer import Render, Settings
from renderer.imageio import atomic_path, save_json, tonemap
from renderer.metrics import flip_evaluate, relmse

from .common import (check_output, column_label, estimator_label, estimator_list, file_sha256,
                     film_size, integrator_values, load_reference, mistake, positive_list, prepare,
                     stamp)
from .progress import Progress, Progressive, progress_text


@dataclass
class CompareResult:
    """A grid of renders: rows estimators, columns spp (or seconds)."""
    rows: list
    columns: list
    mode: str                       # "spp" or "time"
    cells: list                     # dicts: estimator, column, spp, seconds, relmse, flip, image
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
            resolution=None, progress: bool | None = None, flip_maps: bool = False,
            **setting_values) -> CompareResult:
    """Render `scene` once per estimator with the same seed, keeping the image at each spp of
    `spp` (or, with equal_time=[seconds, ...], after each time budget): a labelled grid,
    rows estimators and columns spp or time, with relMSE and mean HDR-FLIP under each cell
    when a reference is given (and the reference as a last column). `out` (.png) gets the
    grid, and out.json the figures; with flip_maps, each cell's FLIP error map (magma,
    0 black .. 1 white) goes beside it as OUT_flip_<estimator>_<column>.png."""
    path, sc, st = prepare(scene, settings, defaults, resolution, setting_values)
    rows = estimator_list(estimators)
    if equal_time is not None:
        columns = positive_list(equal_time, "equal_time", float)
        mode = "time"
    else:
        columns = positive_list(spp, "spp", int)
        mode = "spp"
    columns = sorted(set(columns))
    outp = check_output(out, (".png",)) if out is not None else None
    if flip_maps and (outp is None or reference is None):
        raise ValueError("flip_maps needs a reference and an out path")
    size = film_size(sc, st)
    ref = load_reference(reference, size, downsample_reference) if reference is not None else None
    cells = []
    flip_parameters = None
    bar = Progress(f"{path.stem} grid", progress)
    try:
        for i, est in enumerate(rows):
            r = Render(sc, st.replace(estimator=est))
            prog = Progressive(r)
            try:
                for k, col in enumerate(columns):
                    if mode == "spp":
                        prog.advance(spp=col)
                    else:
                        prog.advance(seconds=col)
                    img = r.mean()
                    fmap = None
                    if ref is not None:
                        fmap, flip_parameters = flip_evaluate(img, ref)
                    cells.append({"estimator": est, "label": estimator_label(est, st),
                                  "column": col, "spp": r.spp, "seconds": prog.seconds,
                                  "samples_per_second": r.stats["samples_per_second"],
                                  "relmse": relmse(img, ref) if ref is not None else None,
                                  "flip": float(fmap.mean(dtype=np.float64)) if fmap is not None else None,
                                  "flip_map": fmap, "image": img})
                    bar.update((i + (k + 1) / len(columns)) / len(rows),
                               f"{est}: " + progress_text(r.spp, r.stats["samples_per_second"]))
            finally:
                r.close()
    finally:
        bar.close()
    fig = grid_figure(rows, columns, mode, cells, ref, exposure,
                      title=f"{path.name}  {size[0]}x{size[1]}  seed {st.seed}"
                            + (f"  WRONG ESTIMATOR: mistake {st.mistake}" if st.mistake else ""),
                      labels={e: estimator_label(e, st) for e in rows})
    meta = {**stamp(), "operation": "compare", "scene": str(path),
            "scene_sha256": file_sha256(path), "defines": dict(defaults or {}),
            "settings": st.to_dict(), "mistake": mistake(st),
            "integrator": integrator_values(sc, st), "seed": st.seed,
            "width": size[0], "height": size[1], "mode": mode, "rows": rows, "columns": columns,
            "exposure": exposure, "reference": str(reference) if reference is not None else None,
            "flip": ({"mode": "HDR", **flip_parameters} if flip_parameters is not None else None),
            "cells": [{k: v for k, v in c.items() if k not in ("image", "flip_map")} for c in cells]}
    res = CompareResult(rows=rows, columns=columns, mode=mode, cells=cells, figure=fig,
                        meta=meta, reference=ref)
    if outp is not None:
        with atomic_path(outp) as tmp:
            fig.save(tmp, format="PNG")
        js = outp.with_suffix(".json")
        meta["files"] = [str(outp), str(js)]
        if flip_maps:
            for c, cell in zip(cells, meta["cells"]):
                mp = outp.with_name(f"{outp.stem}_flip_{c['estimator']}_{c['column']:g}.png")
                with atomic_path(mp) as tmp:
                    save_flip_map(tmp, c["flip_map"])
                cell["flip_map"] = str(mp)
                meta["files"].append(str(mp))
        save_json(js, meta)
        res.files = meta["files"]
    return res


def save_flip_map(path, error):
    """An (H, W) FLIP map in 0..1 as a PNG, magma colour map (as FLIP's own tool shows it)."""
    from matplotlib import colormaps
    from PIL import Image
    rgb = colormaps["magma"](np.clip(error, 0.0, 1.0))[..., :3]
    Image.fromarray((rgb * 255 + 0.5).astype(np.uint8), "RGB").save(path, format="PNG")


def _font(size: int):
    from PIL import ImageFont
    try:
        return ImageFont.load_default(size=size)
    except TypeError:           # Pillow < 10.1: the bitmap font of one size
        return ImageFont.load_default()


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
        if c.get("flip") is not None:
            lines.append(f"FLIP {c['flip']:.4f}")
        lines.append(f"{c['spp']} spp, {c['seconds']:.2f} s")
        return lines

    captions = {k: caption(c) for k, c in by.items()}
    n_lines = max((len(v) for v in captions.values()), default=1)
    col_w = max([cw] + [text_size(t, small)[0] for v in captions.values() for t in v]
                + [text_size(column_label(mode, c), font)[0] for c in columns]) + pad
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
    heads = [column_label(mode, c) for c in columns] + (["reference"] if reference is not None else [])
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
