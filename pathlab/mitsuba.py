"""Mitsuba 3 as a peer renderer: the same scene file, rendered in a subprocess
(`python -m pathlab.mitsuba_worker`), timed render by render.

    python -m pathlab.mitsuba                     # the libLLVM found, which variants render
    mitsuba.variant_status()                      # {'llvm_ad_rgb': 'ok' or why not, ...}
    mitsuba.choose_variant("auto")                # the first variant that really renders
    mitsuba.render_series(xml, variant="scalar_rgb", schedule=[1, 4, 16], reference=ref)

llvm_ad_rgb is the fast variant but needs a libLLVM ≥ 16 (`apt-get install libllvm19`;
DRJIT_LIBLLVM_PATH names it, else it is looked for in the usual places). With an unusable
LLVM it can set and then abort while compiling its first kernel, so every variant is
probed with a tiny render in a process of its own before it is chosen.
"""
from __future__ import annotations

import functools
import glob
import importlib.util
import json
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from renderer import Settings
from renderer.metrics import relmse

from .common import BatchError, film_size, integrator_values

VARIANTS = ("llvm_ad_rgb", "scalar_rgb")       # in the order "auto" tries them
PROBE_TIMEOUT = 120


def available() -> bool:
    """Mitsuba 3 is installed (whether a variant renders is `choose_variant`'s question)."""
    return importlib.util.find_spec("mitsuba") is not None


def check_available():
    if not available():
        raise BatchError("--peer mitsuba needs Mitsuba 3, which is not installed "
                         "(pip install 'pathlab[mitsuba]')")


# -- the scene as Mitsuba should render it ----------------------------------------------------
def mitsuba_xml(path: Path, sc, st: Settings) -> str:
    """The scene file as Mitsuba should render it to match our render: the film size and
    the integrator values overridden the way our settings override them."""
    tree = ET.parse(path)
    root = tree.getroot()
    w, h = film_size(sc, st)
    integ = integrator_values(sc, st)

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


# -- which variant renders here ---------------------------------------------------------------
def find_libllvm() -> str | None:
    """A libLLVM ≥ 16 for llvm_ad_rgb: DRJIT_LIBLLVM_PATH, else the newest found."""
    p = os.environ.get("DRJIT_LIBLLVM_PATH")
    if p and os.path.exists(p):
        return p
    found = []
    for pkg in ("libllvm20", "libllvm19", "libllvm18", "libllvm17", "libllvm16"):
        try:
            out = subprocess.run(["dpkg", "-L", pkg], capture_output=True, text=True, timeout=10).stdout
        except (OSError, subprocess.SubprocessError):
            break
        found += [line for line in out.splitlines()
                  if re.search(r"/libLLVM[-.][0-9.]*so[0-9.]*$|/libLLVM-[0-9]+\.so", line)]
    for pat in ("/usr/lib/x86_64-linux-gnu/libLLVM-*.so*", "/usr/lib/x86_64-linux-gnu/libLLVM.so.*",
                "/usr/lib/llvm-*/lib/libLLVM*.so*", "/usr/local/lib/libLLVM*.so*"):
        found += glob.glob(pat)

    def version(path):
        m = re.search(r"LLVM[-.]?(?:so\.)?(\d+)", os.path.basename(path))
        return int(m.group(1)) if m else 0
    found = [f for f in set(found) if os.path.exists(f) and version(f) >= 16]
    return max(found, key=lambda f: (version(f), -len(f))) if found else None


@functools.cache
def environment() -> dict:
    """The environment variables the worker needs (DRJIT_LIBLLVM_PATH when one is found)."""
    lib = find_libllvm()
    return {"DRJIT_LIBLLVM_PATH": lib} if lib else {}


def _worker(args, stdin=None, timeout=None):
    env = {**os.environ, **environment()}
    return subprocess.run([sys.executable, "-m", "pathlab.mitsuba_worker", *args], input=stdin,
                          capture_output=True, text=True, timeout=timeout, env=env)


def _messages(stdout: str) -> list[dict]:
    out = []
    for line in stdout.splitlines():
        try:
            out.append(json.loads(line))
        except ValueError:
            pass
    return out


def _failure(proc, msgs) -> str:
    err = next((m["error"] for m in msgs if "error" in m), None)
    if err:
        return err
    lines = [line for line in proc.stderr.strip().splitlines() if line.strip()]
    first = next((line for line in lines if "ERROR" in line or "rror:" in line), None)
    text = first or (lines[-1] if lines else f"exit status {proc.returncode}")
    return re.sub(r"\b0x[0-9a-f]+:? ?", "", text).strip()[:200]    # LLVM prints node addresses


@functools.cache
def probe(variant: str) -> str:
    """'ok' when `variant` renders a tiny image here, else why not."""
    if not available():
        return "not installed (pip install mitsuba)"
    try:
        proc = _worker(["--probe", variant], timeout=PROBE_TIMEOUT)
    except subprocess.TimeoutExpired:
        return "not usable: the probe timed out"
    msgs = _messages(proc.stdout)
    if proc.returncode == 0 and any(m.get("ok") for m in msgs):
        return "ok"
    reason = _failure(proc, msgs)
    if variant.startswith("llvm") and "DRJIT_LIBLLVM_PATH" not in environment():
        reason += " (no libLLVM ≥ 16 found: apt-get install libllvm19, or set DRJIT_LIBLLVM_PATH)"
    return "not usable: " + reason


def variant_status(variants=VARIANTS) -> dict:
    """variant → 'ok' or why it does not render here."""
    return {v: probe(v) for v in variants}


def choose_variant(preference: str = "auto") -> str:
    """`preference` itself, or for 'auto' the first of VARIANTS that renders here."""
    if preference != "auto":
        return preference
    status = variant_status()
    for v in VARIANTS:
        if status[v] == "ok":
            return v
    raise BatchError("Mitsuba 3 failed: no variant renders here ("
                     + "; ".join(f"{v}: {s}" for v, s in status.items()) + ")")


# -- a timed series of renders ----------------------------------------------------------------
def render_series(xml, *, variant: str = "auto", seed: int = 0, seed_step: int = 0,
                  schedule=None, budget: float | None = None, max_spp: int | None = None,
                  threads: int | None = None, warmup_spp: int = 1, warmup_seed: int | None = None,
                  defines: dict | None = None, scene_dir=None, reference=None,
                  timeout: float | None = None) -> dict:
    """Mitsuba 3 renders the scene file `xml` in a subprocess: one untimed warm-up render,
    then independent renders at each spp of `schedule`, or at 1, 2, 4, ... while one fits in
    `budget` seconds (up to max_spp); render i has seed `seed + i·seed_step`. Each point has
    spp, seconds, cpu_seconds, samples_per_second, and relmse when a reference (H, W, 3) is
    given. Returns {variant, version, threads, load_seconds, warmup_seconds, points, width,
    height, mean_rgb (of the last render), peak_rss_mb}."""
    check_available()
    if (schedule is None) == (budget is None):
        raise BatchError("render_series: give a schedule or a budget")
    variant = choose_variant(variant)
    xml = Path(xml)
    with tempfile.TemporaryDirectory(prefix="pathlab-mitsuba-") as tmp:
        job = {"xml": str(xml), "scene_dir": str(Path(scene_dir or xml.parent).resolve()),
               "variant": variant, "seed": int(seed), "seed_step": int(seed_step),
               "schedule": list(schedule) if schedule is not None else None, "budget": budget,
               "max_spp": max_spp, "threads": threads, "warmup_spp": int(warmup_spp),
               "warmup_seed": int(seed + 1 if warmup_seed is None else warmup_seed),
               "defines": {k: str(v) for k, v in (defines or {}).items()}, "out_dir": tmp}
        try:
            proc = _worker([], stdin=json.dumps(job), timeout=timeout)
        except subprocess.TimeoutExpired:
            raise BatchError("Mitsuba 3 did not finish in time") from None
        msgs = _messages(proc.stdout)
        if proc.returncode != 0 or any("error" in m for m in msgs):
            raise BatchError(f"Mitsuba 3 failed: {_failure(proc, msgs)}")
        info = next((m for m in msgs if "variant" in m), {})
        points, img = [], None
        for m in msgs:
            if "spp" not in m:
                continue
            img = np.load(m["file"])
            if reference is not None and img.shape != reference.shape:
                raise BatchError(f"Mitsuba 3 rendered {img.shape[1]}x{img.shape[0]}, "
                                 f"not the reference's {reference.shape[1]}x{reference.shape[0]}")
            p = {"spp": m["spp"], "seconds": m["seconds"], "cpu_seconds": m["cpu_seconds"],
                 "samples_per_second": (img.shape[0] * img.shape[1] * m["spp"] / m["seconds"]
                                        if m["seconds"] else 0.0)}
            if reference is not None:
                p["relmse"] = relmse(img, reference)
            points.append(p)
    done = next((m for m in msgs if m.get("done")), {})
    return {"variant": info.get("variant"), "version": info.get("version"),
            "threads": info.get("threads"), "load_seconds": info.get("load_seconds"),
            "warmup_seconds": next((m["warmup"] for m in msgs if "warmup" in m), None),
            "points": points, "width": int(img.shape[1]), "height": int(img.shape[0]),
            "mean_rgb": img.reshape(-1, 3).mean(0).tolist(), "peak_rss_mb": done.get("peak_rss_mb")}


def peer_series(path: Path, sc, st: Settings, reference, budget: float, max_spp=None,
                variant: str = "auto", defaults: dict | None = None) -> dict:
    """Mitsuba 3 beside `pathlab bench`: the scene file rewritten to our film size and
    integrator depths, rendered at 1, 2, 4, ... spp while one fits in the budget."""
    with tempfile.TemporaryDirectory(prefix="pathlab-mitsuba-xml-") as tmp:
        xml = Path(tmp) / Path(path).name
        xml.write_text(mitsuba_xml(path, sc, st))
        return render_series(xml, variant=variant, seed=st.seed % (1 << 31), budget=budget,
                             max_spp=max_spp, defines=defaults, reference=reference,
                             scene_dir=Path(path).parent, timeout=60 + 8 * budget)


if __name__ == "__main__":
    print(json.dumps({"libllvm": find_libllvm(), "variants": variant_status()}, indent=1, ensure_ascii=False))
