"""Render the converged Mitsuba 3 reference of a test scene (scalar_rgb, independent passes).

    python scenes/tools/mitsuba_reference.py scenes/tests/materials.xml [--spp 8192] [--passes 16]
    python scenes/tools/mitsuba_reference.py scenes/tests/filters.xml -D rfilter=tent --name filters_tent

Writes, beside the scene in references/: NAME.npy (the mean of the passes), NAME.stderr.npy
(the per-pixel standard error of that mean, from the spread of the passes) and NAME.json
(what was rendered, how long it took, and Mitsuba's own relMSE at 64 spp: an independent
64-spp render with another seed against the reference, measured with renderer.metrics).
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from renderer import metrics

SEED0 = 1000


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    ap.add_argument("--spp", type=int, default=8192)
    ap.add_argument("--passes", type=int, default=16)
    ap.add_argument("-D", dest="defines", action="append", default=[],
                    help="scene parameter NAME=VALUE (for $NAME)")
    ap.add_argument("--name", help="the references' name (default: the scene's)")
    a = ap.parse_args(argv)
    params = dict(d.split("=", 1) for d in a.defines)
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    scene_path = Path(a.scene)
    scene = mi.load_file(str(scene_path), **params)
    per_pass = a.spp // a.passes
    start = time.perf_counter()
    passes = [np.array(mi.render(scene, spp=per_pass, seed=SEED0 + i), np.float64)[..., :3]
              for i in range(a.passes)]
    seconds = time.perf_counter() - start
    stack = np.stack(passes)
    mean = stack.mean(0)
    stderr = stack.std(0, ddof=1) / np.sqrt(a.passes)
    out = scene_path.parent / "references"
    out.mkdir(exist_ok=True)
    name = a.name or scene_path.stem
    np.save(out / f"{name}.npy", mean.astype(np.float32))
    np.save(out / f"{name}.stderr.npy", stderr.astype(np.float32))
    relmse = {}
    for spp in (64,):
        img = np.array(mi.render(scene, spp=spp, seed=7), np.float64)[..., :3]
        relmse[str(spp)] = metrics.relmse(img, mean.astype(np.float32))
    meta = {"scene": scene_path.name, "renderer": f"Mitsuba {mi.__version__} scalar_rgb",
            "spp": per_pass * a.passes, "passes": a.passes, "seeds": f"{SEED0}..{SEED0 + a.passes - 1}",
            "seconds": round(seconds, 1),
            "mean_rgb": mean.astype(np.float32).reshape(-1, 3).mean(0, dtype=np.float64).tolist(),
            "median_relative_stderr": float(np.median(stderr / np.maximum(mean, 1e-6))),
            "mitsuba_relmse": relmse,
            "command": f"python scenes/tools/mitsuba_reference.py {a.scene} --spp {a.spp} "
                       f"--passes {a.passes}" + "".join(f" -D {d}" for d in a.defines)
                       + (f" --name {a.name}" if a.name else "")}
    (out / f"{name}.json").write_text(json.dumps(meta, indent=1) + "\n")
    print(json.dumps(meta, indent=1))


if __name__ == "__main__":
    main()
