"""Equal-error efficiency on Mitsuba's own scenes: PathLab against Mitsuba 3 scalar_rgb, per
scene of a folder, at N spp (64) on one reduced film for both.

    python bench/gallery_efficiency.py FOLDER --names-file FOLDER/IN.txt > gallery_efficiency.md
    python bench/gallery_efficiency.py FOLDER --quick          # QUICK_SCENES, one round
    python bench/run.py --only gallery --gallery FOLDER        # the same, as a section

FOLDER and the scene names are bench/gallery.py's (FOLDER/docs/scenes/NAME.xml). Per scene,
in rounds (two; one with --quick), PathLab and Mitsuba alternate so that both see the same
load on a shared machine:

  PathLab      a subprocess (bench/pathlab_job.py, kind `gallery`) renders the file as
               `pathlab render FILE --resolution WxH -D spp=N` does: its defaults, all cores
               (Settings.threads), seed = the round
  Mitsuba 3    the same file, loaded once in this process (scalar_rgb; all cores, which is
               its default), its sensor rebuilt at the same film (bench/gallery.py's
               film_sensor), mi.render(spp=N, seed=the round)

Seconds are the render's wall time without the scene's load: Mitsuba's mi.render call;
PathLab's Render.step(N) once its worker processes hold the scene (their start, a cost paid
once per render, is given apart). CPU seconds (user + system, all threads and workers) of the
same spans. relMSE = mean((x − r)² / (r² + 0.01)) against a converged Mitsuba reference
(--ref-spp in --passes independent passes, cached outside the repository), minus the
reference's own noise floor mean(se_ref² / (r² + 0.01)) (se_ref from the passes' spread), the
mean over the rounds. Efficiency ratio = (relMSE_M × s_M) / (relMSE_P × s_P), on the medians
of the rounds' seconds; > 1 means PathLab reaches equal error sooner.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if __package__ in (None, ""):
    sys.path.insert(0, str(ROOT))

from bench.common import (children_cpu_seconds, loadavg, machine_busy_seconds,  # noqa: E402
                          reference_floor, run_worker)
from bench.gallery import (DEFAULT_CACHE, film_sensor, load_mitsuba, masked_mean_error,  # noqa: E402
                           mitsuba, mitsuba_reference, rel_mse, scene_file)

#: --quick's scenes: one or two of each family of the gallery (materials, emitters, the
#: integrators, samplers, sensors, shapes, textures), a run of about ten minutes
QUICK_SCENES = ("bsdf_diffuse_plain", "bsdf_dielectric_glass", "bsdf_roughconductor_copper",
                "bsdf_roughplastic_ggx", "bsdf_blendbsdf", "bsdf_twosided_cbox",
                "emitter_spot_texture", "emitter_projector_textured", "integrator_depth_inf",
                "integrator_direct_lum", "sampler_independent_16spp", "sensor_thinlens",
                "shape_ply_bunny", "shape_sphere_light_analytic", "texture_checkerboard",
                "variants_cbox_rgb")

RESOLUTION = (64, 48)
SPP = 64


def process_cpu() -> float:
    t = os.times()
    return t.user + t.system


def render_mitsuba(mi, scene, sensor, spp: int, seed: int):
    """(image, seconds, CPU seconds) of one mi.render of the loaded scene."""
    c0, t0 = process_cpu(), time.perf_counter()
    image = np.array(mi.render(scene, sensor=sensor, spp=spp, seed=seed), np.float64)[..., :3]
    return image, time.perf_counter() - t0, process_cpu() - c0


def render_pathlab(path: Path, width: int, height: int, spp: int, seed: int, out: Path,
                   timeout: float) -> dict:
    job = {"kind": "gallery", "scene": str(path), "spp": spp, "resolution": f"{width}x{height}",
           "seed": seed, "save_image": str(out)}
    try:
        r = run_worker("pathlab_job", job, timeout=timeout)
    except Exception as e:                      # a timeout
        return {"error": f"{type(e).__name__}: {e}"}
    if "error" not in r:
        r["image"] = np.load(out)
    return r


def measure(folder: Path, name: str, a, mi, tmp: Path, log=print) -> dict:
    """One scene's row: PathLab and Mitsuba alternating for a.rounds rounds."""
    path = scene_file(folder, name)
    width, height = a.resolution
    row = {"scene": name, "load_before": loadavg()[0]}
    t0 = time.perf_counter()
    try:
        scene = load_mitsuba(mi, path, a.spp)
        sensor, _ = film_sensor(mi, scene, path, width, height, a.spp)
        ref, se, ref_seconds = mitsuba_reference(mi, path, width, height, a.spp, a.ref_spp, a.passes,
                                                 a.cache, a.variant, scene)
    except Exception as e:                      # Mitsuba itself refuses the scene
        row["error"] = f"Mitsuba 3: {str(e).strip().splitlines()[-1][:200]}"
        return row
    floor = reference_floor(ref, se)
    row.update(reference_seconds=ref_seconds, floor=floor)
    runs = {"PathLab": [], "Mitsuba": []}
    t_measure = time.perf_counter()
    b1, c1, own1 = machine_busy_seconds(), children_cpu_seconds(), process_cpu()
    for k in range(a.rounds):
        seed = k + 1
        order = ("PathLab", "Mitsuba") if k % 2 == 0 else ("Mitsuba", "PathLab")
        for who in order:
            if who == "Mitsuba":
                image, seconds, cpu = render_mitsuba(mi, scene, sensor, a.spp, seed)
                res = {"seconds": seconds, "cpu_seconds": cpu}
            else:
                res = render_pathlab(path, width, height, a.spp, seed, tmp / f"{name}-{seed}.npy", a.timeout)
                if "error" in res:
                    row["error"] = "PathLab: " + res["error"].strip().splitlines()[-1][:200]
                    return row
                image = res.pop("image")
            res["relmse"] = rel_mse(image, ref)
            res["mean"] = masked_mean_error(image, ref).tolist()
            runs[who].append(res)
    dt = time.perf_counter() - t_measure
    b2, c2, own2 = machine_busy_seconds(), children_cpu_seconds(), process_cpu()
    # the cores other processes kept busy while this scene's renders ran
    row["other_cores"] = max(0.0, ((b2 - b1) - (c2 - c1) - (own2 - own1)) / dt) if dt > 0 else None
    row["load_after"] = loadavg()[0]
    row["runs"] = runs
    for who, rs in runs.items():
        rel = float(np.mean([r["relmse"] for r in rs]))
        row[who] = {"relmse": rel, "relmse_net": rel - floor,
                    "seconds": float(np.median([r["seconds"] for r in rs])),
                    "cpu_seconds": float(np.median([r["cpu_seconds"] for r in rs])),
                    "mean": float(np.mean([max(r["mean"], key=abs) for r in rs]))}
    p = runs["PathLab"][0]
    row["PathLab"].update(startup_seconds=float(np.median([r["startup_seconds"] for r in runs["PathLab"]])),
                          load_seconds=p["load_seconds"], estimator=p["estimator"],
                          rays_per_sample=p["rays_per_sample"], samples=p["samples"])
    P, M = row["PathLab"], row["Mitsuba"]
    if P["relmse_net"] > 0 and M["relmse_net"] > 0:
        row["ratio"] = (M["relmse_net"] * M["seconds"]) / (P["relmse_net"] * P["seconds"])
        row["ratio_cpu"] = (M["relmse_net"] * M["cpu_seconds"]) / (P["relmse_net"] * P["cpu_seconds"])
    row["relmse_ratio"] = P["relmse_net"] / M["relmse_net"] if M["relmse_net"] > 0 else None
    row["time_ratio"] = P["seconds"] / M["seconds"]
    row["wall_seconds"] = time.perf_counter() - t0
    return row


def spread(names) -> list[str]:
    """The names in an order whose every prefix is spread evenly over the list (the
    positions of the van der Corput sequence, 1/2, 1/4, 3/4, ...): a run stopped early has
    measured scenes of every family of the gallery in proportion, not the first ones alone."""
    n, order, seen = len(names), [], set()
    bits = max(1, (n - 1).bit_length())
    for m in range(1 << bits):
        i = int(int(f"{m:0{bits}b}"[::-1], 2) / (1 << bits) * n)
        if i not in seen:
            seen.add(i)
            order.append(names[i])
    return order + [x for i, x in enumerate(names) if i not in seen]


def run(folder: Path, names, a, log=print) -> dict:
    """Every scene's row (in `spread` order), written to a.json after each scene; with
    a.resume, the rows a.json holds already are kept and their scenes not measured again."""
    mi = mitsuba(a.variant)
    previous = {}
    if getattr(a, "resume", False) and a.json and a.json.is_file():
        old = json.loads(a.json.read_text())
        previous = {r["scene"]: r for r in old.get("rows", []) if "error" not in r}
    out = {"resolution": list(a.resolution), "spp": a.spp, "ref_spp": a.ref_spp, "passes": a.passes,
           "rounds": a.rounds, "variant": a.variant, "mitsuba": mi.__version__, "rows": [],
           "load_start": loadavg(), "resumed": sorted(previous)}
    t0 = time.perf_counter()
    measured = dict(previous)

    def write():
        out["rows"] = [measured[n] for n in names if n in measured]
        out["not_measured"] = [n for n in names if n not in measured]
        out["duration_s"] = time.perf_counter() - t0 + sum(
            r.get("wall_seconds", 0) for r in previous.values())
        out["load_end"] = loadavg()
        out["median"] = median_ratio(out["rows"])
        out["median_cpu"] = median_ratio(out["rows"], "ratio_cpu")
        if a.json:
            a.json.write_text(json.dumps(out, indent=1) + "\n")

    with tempfile.TemporaryDirectory() as tmp:
        for name in spread([n for n in names if n not in previous]):
            row = measure(folder, name, a, mi, Path(tmp))
            measured[name] = row
            if "error" in row:
                log(f"{name}: {row['error']}")
            else:
                log(f"{name}: ratio {fmt(row.get('ratio'))} (relMSE {fmt(row['relmse_ratio'])}x, "
                    f"time {fmt(row['time_ratio'])}x Mitsuba's), load {row['load_after']:.1f}, "
                    f"{row['wall_seconds']:.0f} s")
            write()
    write()
    return out


def median_ratio(rows, key="ratio"):
    values = [r[key] for r in rows if r.get(key) is not None]
    return float(np.median(values)) if values else None


def fmt(x, digits=2):
    return "–" if x is None else f"{x:.{digits}f}"


def sci(x):
    return "–" if x is None else f"{x:.2e}"


# ==================================================================== the report ==

def report_lines(data) -> list[str]:
    """The section of RESULTS.md (and the whole of gallery_efficiency.md)."""
    g = data.get("gallery")
    if not g:
        return []
    if "error" in g:
        return ["## Mitsuba's gallery: equal-error efficiency\n", f"not measured: {g['error']}\n"]
    w, h = g["resolution"]
    rows = g["rows"]
    ok = [r for r in rows if r.get("ratio") is not None]
    L = ["## Mitsuba's gallery: equal-error efficiency\n",
         f"{len(rows)} scenes of Mitsuba's documentation gallery, unchanged, at {w} × {h} and "
         f"{g['spp']} spp for both: PathLab's command line with its defaults on all cores "
         f"against Mitsuba {g['mitsuba']} {g['variant']} on all cores, {g['rounds']} round(s) "
         f"alternating PathLab and Mitsuba per scene (bench/gallery_efficiency.py). Seconds: the "
         f"render without the scene's load (PathLab: Render.step once its workers hold the scene; "
         f"their start-up is the column apart). relMSE against a {g['ref_spp']}-spp Mitsuba "
         f"reference ({g['passes']} passes) minus its noise floor; ratio = (relMSE_M × s_M) / "
         f"(relMSE_P × s_P), > 1 is PathLab ahead. Load average {g['load_start'][0]:.1f} at the "
         f"start, {g['load_end'][0]:.1f} at the end; {g['duration_s'] / 60:.0f} min.\n",
         f"**Median efficiency ratio over {len(ok)} scenes: {fmt(g['median'])}× on wall seconds, "
         f"{fmt(g['median_cpu'])}× on CPU seconds** (target ≥ 1.0×).\n",
         "| scene | ratio (wall) | ratio (CPU) | relMSE P / M | seconds P / M | PathLab s (CPU s) | "
         "Mitsuba s (CPU s) | PathLab start-up s | relMSE P | relMSE M | floor | mean P, M | "
         "load | others' cores |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            L.append(f"| {r['scene']} | – | – | – | – | – | – | – | – | – | – | – | – | {r['error']} |")
            continue
        P, M = r["PathLab"], r["Mitsuba"]
        L.append(f"| {r['scene']} | {fmt(r.get('ratio'))} | {fmt(r.get('ratio_cpu'))} | "
                 f"{fmt(r['relmse_ratio'])} | {fmt(r['time_ratio'])} | "
                 f"{P['seconds']:.2f} ({P['cpu_seconds']:.2f}) | {M['seconds']:.2f} ({M['cpu_seconds']:.2f}) | "
                 f"{P['startup_seconds']:.2f} | {sci(P['relmse_net'])} | {sci(M['relmse_net'])} | "
                 f"{sci(r['floor'])} | {100 * P['mean']:+.1f} %, {100 * M['mean']:+.1f} % | "
                 f"{r['load_after']:.1f} | {fmt(r['other_cores'])} |")
    L.append("")
    worst = sorted(ok, key=lambda r: r["ratio"])[:5]
    if worst:
        L.append("Least efficient: " + ", ".join(
            f"{r['scene']} ({fmt(r['ratio'])}×: relMSE {fmt(r['relmse_ratio'])}×, time "
            f"{fmt(r['time_ratio'])}× Mitsuba's)" for r in worst) + ".\n")
    return L


def targets(data):
    g = data.get("gallery")
    if not g or "error" in g or g.get("median") is None:
        return []
    return [("Mitsuba's gallery: median equal-error efficiency ≥ 1.0× Mitsuba 3 scalar_rgb "
             f"({g['resolution'][0]}×{g['resolution'][1]}, {g['spp']} spp, all cores both)",
             f"{g['median']:.2f}× over {sum(r.get('ratio') is not None for r in g['rows'])} scenes "
             f"(CPU seconds: {fmt(g['median_cpu'])}×)", g["median"] >= 1.0)]


def section(bench, folder, quick: bool, cache=None):
    """bench/run.py's `gallery` section: QUICK_SCENES in one round with --quick, else the
    folder's IN.txt (or every scene of docs/scenes) in two."""
    if folder is None:
        return {"error": "no --gallery FOLDER given"}
    folder = Path(folder).resolve()
    a = arguments([str(folder)] + (["--quick"] if quick else [])
                  + (["--cache", str(cache)] if cache else []))
    names = scene_names(folder, a)
    bench.log(f"gallery: {len(names)} scenes of {folder.name}")
    return run(folder, names, a, log=lambda s: bench.log("  " + s))


def scene_names(folder: Path, a) -> list[str]:
    if a.names:
        return list(a.names)
    if a.quick:
        return list(QUICK_SCENES)
    listed = a.names_file or (folder / "IN.txt")
    if listed.is_file():
        return [n for n in listed.read_text().split() if n.strip()]
    return sorted(p.stem for p in (folder / "docs" / "scenes").glob("*.xml"))


def arguments(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", type=Path)
    ap.add_argument("names", nargs="*")
    ap.add_argument("--names-file", type=Path, help="scene names, one a line (default FOLDER/IN.txt)")
    ap.add_argument("--quick", action="store_true", help="QUICK_SCENES, one round")
    ap.add_argument("--resolution", default=f"{RESOLUTION[0]}x{RESOLUTION[1]}",
                    type=lambda s: tuple(int(v) for v in s.lower().replace("×", "x").split("x")))
    ap.add_argument("--spp", type=int, default=SPP)
    ap.add_argument("--rounds", type=int, default=None, help="default 2 (1 with --quick)")
    ap.add_argument("--ref-spp", type=int, default=512)
    ap.add_argument("--passes", type=int, default=8)
    ap.add_argument("--variant", default="scalar_rgb")
    ap.add_argument("--cache", type=Path, default=DEFAULT_CACHE)
    ap.add_argument("--timeout", type=float, default=900)
    ap.add_argument("--json", type=Path, help="also write the measurements here (after every scene)")
    ap.add_argument("--resume", action="store_true",
                    help="keep the rows that --json holds already and measure only the other scenes")
    a = ap.parse_args(argv)
    if a.rounds is None:
        a.rounds = 1 if a.quick else 2
    return a


def main(argv=None):
    a = arguments(argv)
    folder = a.folder.resolve()
    g = run(folder, scene_names(folder, a), a, log=lambda s: print(s, file=sys.stderr, flush=True))
    print("\n".join(report_lines({"gallery": g})))


if __name__ == "__main__":
    main()
