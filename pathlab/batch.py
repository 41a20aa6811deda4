"""Scripted rendering from Python: the operations behind `pathlab render | compare | bench | sweep`.

    from pathlab import batch
    res = batch.render("cbox", spp=16, estimator="nee", buffers=("direct",), out="cbox.exr")
    res.image, res.stderr, res.layers["direct"]           # (H, W, 3) float32 arrays, res.meta
    grid = batch.compare("veach_mis", estimators=("bsdf", "nee", "mis"), spp=(1, 4, 16))
    grid.figure                                           # a PIL image: rows estimators, columns spp
    b = batch.bench("cbox", "scenes/references/cbox.npy", budget=10)
    b.figure, b.records, b.summary                        # relMSE against spp and seconds
    s = batch.sweep("sweep.toml", out="runs/")            # scenes x settings x spp, in chunks

Each operation lives in a module of its own (pathlab.render, .compare, .bench, .sweep, with
.common, .progress and .mitsuba beneath them); this module gathers their public names.
Everything uses only the renderer's public interface and writes every file atomically.
"""
from __future__ import annotations

from renderer.metrics import relmse

from .bench import PEERS, BenchResult, bench, bench_figure, efficiency, series
from .common import (BatchError, check_output, estimator_label, file_sha256, load_reference,
                     make_output_dir, parse_resolution, resolve_scene)
from .compare import CompareResult, compare, grid_figure
from .mitsuba import available as mitsuba_available
from .mitsuba import mitsuba_xml
from .render import RenderResult, derived_layers, render, write_render
from .sweep import (SweepResult, chunk_plan, load_spec, merge_chunks, plan_sweep,
                    render_chunk, sweep)

__all__ = ["BatchError", "BenchResult", "CompareResult", "PEERS", "RenderResult", "SweepResult",
           "bench", "bench_figure", "check_output", "chunk_plan", "compare",
           "derived_layers", "efficiency", "estimator_label", "file_sha256", "grid_figure",
           "load_reference", "load_spec", "make_output_dir", "merge_chunks", "mitsuba_available",
           "mitsuba_xml", "parse_resolution", "plan_sweep", "relmse", "render", "render_chunk",
           "resolve_scene", "series", "sweep", "write_render"]
