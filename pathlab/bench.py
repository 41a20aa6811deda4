"""`pathlab bench`: relMSE against samples and against seconds, the efficiency
1 / (relMSE × seconds), beside Mitsuba 3 on the same scene file if asked.

`series` is the measurement itself (one progressive render, relMSE at 1, 2, 4, ... spp or
at the spp of a schedule); `bench` runs it per estimator, and the benchmark scripts in
bench/ run it too.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field

import numpy as np

from renderer import Render, Settings
from renderer.imageio import atomic_path, save_json
from renderer.metrics import relmse

from . import mitsuba
from .common import (BatchError, estimator_label, estimator_list, file_sha256, film_size,
                     integrator_values, load_reference, make_output_dir, mistake, prepare, stamp)
from .progress import Progress, Progressive, progress_text

PEERS = ("mitsuba",)


def doubling(n: int) -> list[int]:
    """The spp schedule 1, 2, 4, ... up to n (n itself last)."""
    out, s = [], 1
    while s < n:
        out.append(s)
        s *= 2
    return out + [n]


def efficiency(e: float, seconds: float) -> float:
    """1 / (relMSE × seconds): halving the error at equal time doubles it (∞ when exact)."""
    return 1.0 / (e * seconds) if e > 0 and seconds > 0 else float("inf")


def slope(xs, errors) -> float | None:
    """The slope of log relMSE against log x (spp or seconds), least squares over the points
    after the first (one pass: where the estimator starts, not how its error falls): −1 for
    an error ∝ 1/N, steeper where stratified or Sobol samples help. None with fewer than
    three such points or less than a factor of 4 in x."""
    p = [(math.log(x), math.log(e)) for x, e in zip(xs, errors) if x > 0 and e and e > 0][1:]
    if len(p) < 3 or p[-1][0] - p[0][0] < math.log(4):
        return None
    x, y = np.array(p).T
    return float(np.polyfit(x, y, 1)[0])


def series(r: Render, reference=None, *, budget: float | None = None, schedule=None,
           max_spp: int | None = None, extra=None, on_point=None) -> list[dict]:
    """Render `r` on progressively and stop at each spp of `schedule`, or at 1, 2, 4, ...
    spp while `budget` seconds of rendering last (and where the budget ends), up to max_spp.
    Each stop gives a point {spp, seconds (spent rendering), samples_per_second, relmse
    against `reference` (None without one)}, updated with extra() when given;
    on_point(point, progressive) is called after each. Raises KeyboardInterrupt after a
    clean cancel (the points so far are in the render's film)."""
    prog = Progressive(r)
    targets = list(schedule) if schedule is not None else None
    target = targets[0] if targets else 1
    points = []
    while True:
        prog.advance(spp=target, seconds=budget)
        point = {"spp": r.spp, "seconds": prog.seconds, **(extra() if extra else {}),
                 "samples_per_second": r.stats["samples_per_second"],
                 "relmse": relmse(r.mean(), reference) if reference is not None else None}
        points.append(point)
        if on_point is not None:
            on_point(point, prog)
        if r.spp < target or (max_spp and r.spp >= max_spp):
            break
        if budget is not None and (prog.seconds >= budget or (
                prog.pass_seconds and prog.seconds + 0.5 * prog.pass_seconds > budget)):
            break
        if targets is not None:
            if len(points) == len(targets):
                break
            target = targets[len(points)]
        else:
            target = min(2 * target, max_spp) if max_spp else 2 * target
    return points


def record(renderer_name, estimator, label, spp, seconds, e, rate) -> dict:
    """One row of bench.csv."""
    return {"renderer": renderer_name, "estimator": estimator, "label": label, "spp": int(spp),
            "seconds": float(seconds), "relmse": float(e), "efficiency": efficiency(e, seconds),
            "samples_per_second": float(rate)}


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
    path, sc, st = prepare(scene, settings, defaults, resolution, setting_values)
    rows = estimator_list(estimators)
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
        mitsuba.check_available()
    outdir = make_output_dir(out) if out is not None else None
    size = film_size(sc, st)
    if reference is None:
        raise BatchError("bench needs a reference image")
    ref = load_reference(reference, size, downsample_reference)
    records, interrupted = [], False
    bar = Progress(f"{path.stem} bench", progress)
    try:
        for i, est in enumerate(rows):
            s = st.replace(estimator=est)

            def on_point(p, prog, i=i, est=est, s=s):
                records.append(record("pathlab", est, estimator_label(est, s), p["spp"],
                                      p["seconds"], p["relmse"], p["samples_per_second"]))
                bar.update((i + min(1.0, prog.seconds / budget)) / len(rows),
                           f"{est}: " + progress_text(p["spp"], p["samples_per_second"],
                                                      (len(rows) - i) * budget - prog.seconds))

            with Render(sc, s) as r:
                series(r, ref, budget=budget, max_spp=max_spp, on_point=on_point)
        peer_info = None
        if peer == "mitsuba":
            m = mitsuba.peer_series(path, sc, st, ref, budget, max_spp, peer_variant, defaults)
            label = f"Mitsuba 3 ({m['variant']})"
            records.extend(record("mitsuba", f"mitsuba-{m['variant']}", label, p["spp"],
                                  p["seconds"], p["relmse"], p["samples_per_second"])
                           for p in m["points"])
            peer_info = {"variant": m["variant"], "version": m["version"],
                         "warmup_seconds": m["warmup_seconds"]}
    except KeyboardInterrupt:
        interrupted = True
        peer_info = None
    finally:
        bar.close()
    if not records:
        raise KeyboardInterrupt
    summary = bench_summary(records)
    meta = {**stamp(), "operation": "bench", "scene": str(path),
            "scene_sha256": file_sha256(path), "defines": dict(defaults or {}),
            "settings": st.to_dict(), "mistake": mistake(st),
            "integrator": integrator_values(sc, st), "seed": st.seed,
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


def bench_summary(records) -> list:
    """The last point of each series: the efficiency table."""
    runs = {}
    for rec in records:
        runs.setdefault((rec["renderer"], rec["estimator"]), []).append(rec)
    out = []
    for (renderer_name, est), pts in runs.items():
        v = pts[-1]
        out.append({"renderer": renderer_name, "estimator": est, "label": v["label"], "spp": v["spp"],
                    "seconds": v["seconds"], "relmse": v["relmse"], "efficiency": v["efficiency"],
                    "slope": slope([p["spp"] for p in pts], [p["relmse"] for p in pts])})
    return out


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
    slopes = {(x["renderer"], x["estimator"]): x["slope"] for x in summary}
    for (rend, est), pts in series.items():
        k = slopes.get((rend, est))
        label = pts[0]["label"] + ("" if k is None else f" (slope {k:.2f})")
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
    cells = [[s["label"], str(s["spp"]), f"{s['seconds']:.2f}", f"{s['relmse']:.4g}",
              "–" if s["slope"] is None else f"{s['slope']:.2f}", f"{s['efficiency']:.4g}"] for s in summary]
    if cells:
        tab = ax_tab.table(cellText=cells, colLabels=["estimator", "spp", "seconds", "relMSE",
                                                      "slope vs spp", "efficiency 1/(relMSE·s)"],
                           loc="center", cellLoc="center")
        tab.auto_set_font_size(False)
        tab.set_fontsize(9)
        tab.scale(1, 1.3)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig
