"""Scenes of a folder rendered unchanged by PathLab and by Mitsuba 3 at the same film: which
load, and which match.

    python bench/gallery.py FOLDER NAME [NAME ...] [--resolution 64x48] [--spp 64]
    python bench/gallery.py FOLDER --names-file LIST.txt [--refused-file OTHERS.txt] ...

FOLDER is the folder the scenes are rendered from (e.g. a copy of Mitsuba's documentation
gallery, whose scenes live in docs/scenes/); each NAME is FOLDER/docs/scenes/NAME.xml (or
FOLDER/NAME.xml). For every scene:

  PathLab      `pathlab render docs/scenes/NAME.xml --resolution WxH -D spp=N` from FOLDER, in
               a subprocess (the command line's semantics exactly: its default estimator,
               the scene's own spp, its warnings); the image as .npy
  Mitsuba 3    the same file with the same `spp` parameter, its sensor rebuilt at the same
               film (type, to_world and clipping as Mitsuba read them; fov, lens and filter
               as the scene gives them): a converged reference (--ref-spp in --passes
               passes, cached in --cache, outside the repository) and one render at N spp
               with another seed, Mitsuba's own error at equal spp
  judged       as tools' refcheck does: per channel, the mean over the pixels whose
               reference stays ≤ 1 (emitters seen directly left out) within --mean-tol of
               the reference's; relMSE = mean((x − r)² / (r² + 0.01)) at most --ratio-tol ×
               Mitsuba's at equal spp

The table says for each scene whether it loads, the masked mean error (the worst channel)
beside Mitsuba's own at equal spp (the noise of that measure: where it is near the bar, a
DIFFERS may be noise), the relMSE ratio, the verdict and why (the error a scene fails with). Scenes of
--refused-file must be refused: the table says so, with PathLab's one-line message.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

DEFAULT_CACHE = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "pathlab-gallery"


def masked_mean_error(x, r):
    """Per channel, (mean(x) − mean(r)) / mean(r) over the pixels whose reference is ≤ 1."""
    keep = r.max(axis=-1) <= 1.0
    if not keep.any():
        keep = np.ones(r.shape[:2], bool)
    mx, mr = x[keep].mean(0), r[keep].mean(0)
    return (mx - mr) / np.maximum(np.abs(mr), 1e-12)


def rel_mse(x, r):
    return float(np.mean((x - r) ** 2 / (r * r + 1e-2)))


def scene_file(folder: Path, name: str) -> Path:
    for candidate in (folder / "docs" / "scenes" / f"{name}.xml", folder / f"{name}.xml"):
        if candidate.is_file():
            return candidate
    raise SystemExit(f"no scene {name} in {folder} (looked for docs/scenes/{name}.xml)")


# ==================================================================== PathLab ==

def render_pathlab(folder: Path, path: Path, width: int, height: int, spp: int, out: Path,
                   timeout: float):
    """(image or None, seconds, message): the CLI run from FOLDER, as a user would."""
    cmd = [sys.executable, "-m", "pathlab.cli", "render", str(path.relative_to(folder)),
           "--resolution", f"{width}x{height}", "-D", f"spp={spp}", "--out", str(out)]
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, cwd=folder, capture_output=True, text=True, timeout=timeout,
                           env={**os.environ, "PYTHONPATH": str(ROOT)})
    except subprocess.TimeoutExpired:
        return None, timeout, f"timed out after {timeout:.0f} s"
    seconds = time.perf_counter() - t0
    lines = [line for line in p.stderr.strip().splitlines() if line.strip()]
    if p.returncode != 0 or not out.exists():
        return None, seconds, (lines[-1] if lines else f"exit status {p.returncode}")
    warnings = [line for line in lines if "warning" in line.lower()]
    return np.load(out).astype(np.float64), seconds, "; ".join(warnings)


# =================================================================== Mitsuba 3 ==

def mitsuba(variant: str):
    if variant.startswith("llvm"):
        from pathlab.mitsuba import environment
        os.environ.update(environment())
    import mitsuba as mi
    mi.set_variant(variant)
    return mi


def film_sensor(mi, scene, path: Path, width: int, height: int, spp: int):
    """Mitsuba's sensor of the scene at the film width x height: what Mitsuba read of its
    frame and clipping; fov, lens, sampler and filter as the scene (read by PathLab) gives
    them, the aspect being the new film's."""
    from renderer.scene.loader import load_description
    d = load_description(path, {"spp": str(spp)}).sensor
    theirs = mi.traverse(scene.sensors()[0])
    to_world = (np.array(theirs["to_world"].matrix, np.float64).reshape(4, 4)
                if "to_world" in theirs.keys() else d.to_world)
    rfilter = {"type": d.rfilter}
    if d.rfilter == "gaussian":
        rfilter["stddev"] = d.rfilter_stddev
    rfilter.update(d.rfilter_params)
    sensor = {"type": d.type, "to_world": mi.ScalarTransform4f(to_world),
              "near_clip": d.near_clip, "far_clip": d.far_clip,
              "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": rfilter,
                       "sample_border": d.sample_border, "pixel_format": "rgb"},
              "sampler": {"type": d.sampler.type, "sample_count": d.spp}}
    if d.type != "orthographic":
        sensor.update(fov=d.fov, fov_axis=d.fov_axis, focus_distance=d.focus_distance)
    if d.type == "thinlens":
        sensor["aperture_radius"] = d.aperture_radius
    return mi.load_dict(sensor), d.spp


def load_mitsuba(mi, path: Path, spp: int):
    """Mitsuba's scene of the file with its `spp` parameter (if the scene has one)."""
    try:
        return mi.load_file(str(path), spp=str(spp))
    except RuntimeError as e:              # Mitsuba refuses a parameter the scene never uses
        if "unused parameters" not in str(e):
            raise
        return mi.load_file(str(path))


def cache_key(mi, path: Path, width: int, height: int, spp: int, ref_spp: int, passes: int,
              variant: str) -> str:
    return hashlib.sha256(f"{path.resolve()}|{path.read_bytes().hex()}|{width}x{height}|{spp}|"
                          f"{ref_spp}|{passes}|{variant}|{mi.__version__}".encode()).hexdigest()[:20]


def mitsuba_reference(mi, path: Path, width: int, height: int, spp: int, ref_spp: int,
                      passes: int, cache: Path, variant: str, scene=None):
    """(reference, its standard error, seconds spent making it): the mean of `passes`
    independent Mitsuba renders (seeds 1000…) of ref_spp / passes spp each at the film, and
    the standard error of that mean from their spread; cached in `cache` (0 seconds when the
    cache had it)."""
    key = cache_key(mi, path, width, height, spp, ref_spp, passes, variant)
    ref_file, se_file = cache / f"{path.stem}-{key}.npy", cache / f"{path.stem}-{key}-stderr.npy"
    if ref_file.exists() and se_file.exists():
        return np.load(ref_file), np.load(se_file), 0.0
    scene = scene if scene is not None else load_mitsuba(mi, path, spp)
    sensor, _ = film_sensor(mi, scene, path, width, height, spp)
    t0 = time.perf_counter()
    per_pass = max(1, ref_spp // passes)
    images = np.array([np.array(mi.render(scene, sensor=sensor, spp=per_pass, seed=1000 + k),
                                np.float64)[..., :3] for k in range(passes)])
    seconds = time.perf_counter() - t0
    ref = images.mean(0)
    se = images.std(0, ddof=1) / np.sqrt(passes) if passes > 1 else np.zeros_like(ref)
    cache.mkdir(parents=True, exist_ok=True)
    np.save(ref_file, ref)
    np.save(se_file, se)
    return ref, se, seconds


def mitsuba_renders(mi, path: Path, width: int, height: int, spp: int, ref_spp: int,
                    passes: int, cache: Path, variant: str):
    """(reference, Mitsuba's render at spp, seconds of the reference), both cached."""
    key = cache_key(mi, path, width, height, spp, ref_spp, passes, variant)
    ref_file, own_file = cache / f"{path.stem}-{key}.npy", cache / f"{path.stem}-{key}-{spp}spp.npy"
    if ref_file.exists() and own_file.exists():
        return np.load(ref_file), np.load(own_file), 0.0
    scene = load_mitsuba(mi, path, spp)
    ref, _, seconds = mitsuba_reference(mi, path, width, height, spp, ref_spp, passes, cache,
                                        variant, scene)
    sensor, n = film_sensor(mi, scene, path, width, height, spp)
    own = np.array(mi.render(scene, sensor=sensor, spp=n, seed=7), np.float64)[..., :3]
    np.save(own_file, own)
    return ref, own, seconds


# ==================================================================== the table ==

def judge(folder, name, a, mi, tmp):
    path = scene_file(folder, name)
    width, height = a.resolution
    row = {"scene": name}
    image, seconds, message = render_pathlab(folder, path, width, height, a.spp,
                                             Path(tmp) / f"{name}.npy", a.timeout)
    row["pathlab_seconds"] = round(seconds, 1)
    if image is None:
        row.update(loads=False, verdict="FAIL", why=message.removeprefix("pathlab: error: "))
        return row
    row["loads"] = True
    try:
        ref, own, ref_seconds = mitsuba_renders(mi, path, width, height, a.spp, a.ref_spp,
                                                a.passes, a.cache, a.variant)
    except Exception as e:                        # Mitsuba itself refuses the scene
        row.update(verdict="NO REF", why=f"Mitsuba 3: {str(e).splitlines()[-1][:200]}")
        return row
    if image.shape != ref.shape:
        row.update(verdict="FAIL", why=f"image {image.shape} != reference {ref.shape}")
        return row
    mean = masked_mean_error(image, ref)
    own_mean = masked_mean_error(own, ref)        # the same measure's noise at equal spp
    ours, theirs = rel_mse(image, ref), rel_mse(own, ref)
    worst = float(mean[np.argmax(np.abs(mean))])
    ratio = ours / theirs if theirs > 0 else float("inf")
    mean_ok, ratio_ok = abs(worst) <= a.mean_tol, ratio <= a.ratio_tol
    why = []
    if not mean_ok:
        why.append(f"mean off by {100 * worst:+.2f} %")
    if not ratio_ok:
        why.append(f"relMSE {ratio:.2f}x Mitsuba's")
    if message:
        why.append(message[:160])
    row.update(mean=worst, mean_rgb=mean.tolist(), relmse=ours, mitsuba_relmse=theirs,
               mitsuba_mean=float(own_mean[np.argmax(np.abs(own_mean))]),
               ratio=ratio, verdict="MATCH" if mean_ok and ratio_ok else "DIFFERS",
               why="; ".join(why), reference_seconds=round(ref_seconds, 1),
               finite=bool(np.isfinite(image).all()))
    return row


def refused(folder, name, a, tmp):
    path = scene_file(folder, name)
    image, _, message = render_pathlab(folder, path, *a.resolution, a.spp,
                                       Path(tmp) / f"{name}.npy", a.timeout)
    clear = image is None and ":" in message and "Traceback" not in message
    return {"scene": name, "refused": image is None, "clear": clear,
            "why": message.removeprefix("pathlab: error: ")[:240]}


def table(rows, refusals) -> str:
    out = ["| scene | loads | mean (worst channel) | Mitsuba's own at equal spp | "
           "relMSE / Mitsuba's | verdict | why |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        mean = f"{100 * r['mean']:+.2f} %" if "mean" in r else ""
        own = f"{100 * r['mitsuba_mean']:+.2f} %" if "mitsuba_mean" in r else ""
        ratio = f"{r['ratio']:.2f}" if "ratio" in r else ""
        out.append(f"| {r['scene']} | {'yes' if r['loads'] else 'no'} | {mean} | {own} | "
                   f"{ratio} | {r['verdict']} | {r.get('why', '').replace('|', '/')} |")
    counts = {v: sum(r["verdict"] == v for r in rows) for v in ("MATCH", "DIFFERS", "FAIL", "NO REF")}
    out.append("")
    out.append(f"{len(rows)} scenes: {sum(r['loads'] for r in rows)} load, "
               + ", ".join(f"{n} {v}" for v, n in counts.items() if n))
    if refusals:
        out += ["", "| scene (must be refused) | refused | message |", "|---|---|---|"]
        for r in refusals:
            state = "yes" if r["refused"] and r["clear"] else ("unclear" if r["refused"] else "NO")
            out.append(f"| {r['scene']} | {state} | {r['why'].replace('|', '/')} |")
        out.append("")
        out.append(f"{len(refusals)} scenes to refuse: "
                   f"{sum(r['refused'] and r['clear'] for r in refusals)} refused clearly")
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", type=Path)
    ap.add_argument("names", nargs="*")
    ap.add_argument("--names-file", type=Path, help="scene names, one a line")
    ap.add_argument("--refused-file", type=Path,
                    help="scene names that must be refused (e.g. the complement of the list)")
    ap.add_argument("--resolution", default="64x48",
                    type=lambda s: tuple(int(v) for v in s.lower().replace("×", "x").split("x")))
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--ref-spp", type=int, default=4096)
    ap.add_argument("--passes", type=int, default=8)
    ap.add_argument("--variant", default="scalar_rgb")
    ap.add_argument("--cache", type=Path, default=DEFAULT_CACHE)
    ap.add_argument("--mean-tol", type=float, default=0.01)
    ap.add_argument("--ratio-tol", type=float, default=1.5)
    ap.add_argument("--timeout", type=float, default=900)
    ap.add_argument("--json", type=Path, help="also write the rows here")
    a = ap.parse_args(argv)
    folder = a.folder.resolve()
    names = list(a.names)
    if a.names_file:
        names += [n.strip() for n in a.names_file.read_text().split() if n.strip()]
    others = [n.strip() for n in a.refused_file.read_text().split()] if a.refused_file else []
    others = [n for n in others if n and n not in names]
    mi = mitsuba(a.variant)
    rows, refusals = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            rows.append(judge(folder, name, a, mi, tmp))
            print(f"{name}: {rows[-1]['verdict']} {rows[-1].get('why', '')[:120]}", file=sys.stderr,
                  flush=True)
        for name in others:
            refusals.append(refused(folder, name, a, tmp))
    print(table(rows, refusals))
    if a.json:
        a.json.write_text(json.dumps({"rows": rows, "refused": refusals}, indent=1) + "\n")


if __name__ == "__main__":
    main()
