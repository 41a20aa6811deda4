"""Peer renderers: Mitsuba 3 (scalar_rgb and llvm_ad_rgb) on the same XML, in a subprocess.

    python -m bench.peers            # prints which peers are usable here

Each measurement runs `python -m bench.peers --job` in a fresh process: set the variant and
the thread count (drjit's pool: the same 2 threads as PathLab), load the XML, render once
untimed (for llvm_ad_rgb this JIT-compiles the kernels; for both it touches every code path),
then render each spp of the schedule as an independent render (its own seed) and time
mi.render plus the copy of the image to numpy, which forces evaluation — scene loading and BVH
construction are not timed, as for PathLab.

llvm_ad_rgb needs an LLVM newer than Debian 12's default 14: `apt-get install libllvm19`, and
DRJIT_LIBLLVM_PATH pointing at libLLVM-19.so. When that variable is not set, the library is
looked for in the usual places (and `dpkg -L libllvm19`).
"""
from __future__ import annotations

import glob
import importlib.util
import json
import os
import re
import subprocess
import sys
import time

VARIANTS = ("scalar_rgb", "llvm_ad_rgb")


def find_libllvm() -> str | None:
    p = os.environ.get("DRJIT_LIBLLVM_PATH")
    if p and os.path.exists(p):
        return p
    found = []
    for pkg in ("libllvm20", "libllvm19", "libllvm18", "libllvm17", "libllvm16"):
        try:
            out = subprocess.run(["dpkg", "-L", pkg], capture_output=True, text=True, timeout=10).stdout
        except (OSError, subprocess.SubprocessError):
            break
        found += [l for l in out.splitlines() if re.search(r"/libLLVM[-.][0-9.]*so[0-9.]*$|/libLLVM-[0-9]+\.so", l)]
    for pat in ("/usr/lib/x86_64-linux-gnu/libLLVM-*.so*", "/usr/lib/x86_64-linux-gnu/libLLVM.so.*",
                "/usr/lib/llvm-*/lib/libLLVM*.so*", "/usr/local/lib/libLLVM*.so*"):
        found += glob.glob(pat)

    def version(path):
        m = re.search(r"LLVM[-.]?(?:so\.)?(\d+)", os.path.basename(path))
        return int(m.group(1)) if m else 0
    found = [f for f in set(found) if os.path.exists(f) and version(f) >= 16]
    return max(found, key=lambda f: (version(f), -len(f))) if found else None


def environment() -> dict:
    env = {}
    lib = find_libllvm()
    if lib:
        env["DRJIT_LIBLLVM_PATH"] = lib
    return env


def available() -> dict:
    """variant → 'ok' or why not, probed in a subprocess (a failed LLVM load can abort)."""
    if importlib.util.find_spec("mitsuba") is None:
        return {v: "not installed (pip install mitsuba)" for v in VARIANTS}
    status = {}
    env = dict(os.environ)
    env.update(environment())
    for v in VARIANTS:
        code = f"import mitsuba as mi; mi.set_variant('{v}'); print('OK', mi.__version__)"
        try:
            p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                               timeout=120, env=env)
            ok = p.returncode == 0 and "OK" in p.stdout
            if ok:
                status[v] = "ok"
            elif v.startswith("llvm") and "DRJIT_LIBLLVM_PATH" not in env:
                status[v] = "not usable: no LLVM ≥ 16 found (apt-get install libllvm19; DRJIT_LIBLLVM_PATH)"
            else:
                status[v] = "not usable: " + (p.stderr.strip().splitlines() or ["?"])[-1][:200]
        except subprocess.TimeoutExpired:
            status[v] = "not usable: probe timed out"
    return status


def job(j: dict) -> dict:
    import numpy as np
    import drjit as dr
    import mitsuba as mi
    from bench.common import cpu_seconds, find_reference, reference_floor, rel_mse

    mi.set_variant(j["variant"])
    dr.set_thread_count(int(j.get("threads", 2)))
    t0 = time.perf_counter()
    scene = mi.load_file(j["scene"])
    load_s = time.perf_counter() - t0
    ref = find_reference(j["reference"]) if j.get("reference") else None

    def render(spp, seed):
        c0 = cpu_seconds()
        t0 = time.perf_counter()
        img = np.array(mi.render(scene, spp=spp, seed=seed), copy=True)
        dr.sync_thread()
        return img, time.perf_counter() - t0, cpu_seconds() - c0

    warm = []
    for k in range(int(j.get("warmups", 1))):
        _, s, _ = render(j.get("warmup_spp", j["schedule"][0]), 10_000 + k)
        warm.append(s)
    points = []
    img = None
    for i, spp in enumerate(j["schedule"]):
        img, s, c = render(spp, int(j.get("seed", 1)) * 1000 + i)
        p = {"spp": spp, "seconds": s, "cpu_seconds": c,
             "samples_per_second": spp * img.shape[0] * img.shape[1] / s}
        if ref is not None:
            p["relmse"] = rel_mse(img[..., :3], ref[0])
        points.append(p)
    out = {"variant": j["variant"], "mitsuba": mi.__version__, "threads": dr.thread_count(),
           "load_seconds": load_s, "warmup_seconds": warm, "points": points,
           "width": int(img.shape[1]), "height": int(img.shape[0]),
           "mean_rgb": img[..., :3].reshape(-1, 3).mean(0).tolist()}
    if ref is not None:
        out["reference"] = str(ref[2])
        out["reference_floor"] = reference_floor(ref[0], ref[1])
    return out


if __name__ == "__main__":
    if "--job" in sys.argv:
        from bench.common import worker_main
        worker_main(job)
    else:
        print(json.dumps({"libllvm": find_libllvm(), "variants": available()}, indent=1))
