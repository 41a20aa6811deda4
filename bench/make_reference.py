"""Render the converged reference of the many-lights room with PathLab itself.

    python -m bench.make_reference [--scene many_lights] [--spp 4096] [--batch 64] [--threads 2]

Mitsuba 3 references of the Cornell box and the Veach plates ship in scenes/references; the
many-lights room has none, so the benchmark judges it against a long PathLab render:
estimator `mis`, power-proportional light selection, balance heuristic, the scene's own
resolution and max_depth, rendered as independent batches of `--batch` spp with seeds
1000000, 1000001, … (never the benchmark's seeds, so that reference and test renders are
independent). The batches' film sums are pooled (renderer.Film.add_sums) into
scenes/references/NAME.npy (the mean), NAME.stderr.npy (per-pixel standard error of that
mean) and NAME.json (how it was made).
A checkpoint after every batch makes the render resumable: run the same command again.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from bench.common import SCENE_FILES, loadavg, reference_floor
from pathlab import resources

SEED0 = 1_000_000


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", default="many_lights")
    ap.add_argument("--spp", type=int, default=4096)
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default=str(resources.references_dir()))
    a = ap.parse_args(argv)

    from renderer import Film, Render, Settings, load_scene
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    ckpt = out / f".{a.scene}.partial.npz"
    scene = load_scene(str(SCENE_FILES[a.scene]))
    film = None
    batches = 0
    seconds = 0.0
    if ckpt.exists():
        z = np.load(ckpt)
        film = Film(int(z["width"]), int(z["height"]))
        film.add_sums(z["S"], z["Q"], {}, int(z["spp"]))
        batches, seconds = int(z["batches"]), float(z["seconds"])
        print(f"resuming at {film.spp} spp")
    while film is None or film.spp < a.spp:
        b = min(a.batch, a.spp - (film.spp if film else 0))
        t0 = time.perf_counter()
        # independent samples: the film's standard error is then the reference's own
        with Render(scene, Settings(estimator="mis", light_selection="power", heuristic="balance",
                                    sampler="independent", seed=SEED0 + batches, threads=a.threads)) as r:
            r.step(b)
            total, total_sq, _, spp = r.sums()
            film = film or Film(r.width, r.height)
        seconds += time.perf_counter() - t0
        film.add_sums(total, total_sq, {}, spp)
        batches += 1
        np.savez(ckpt, S=film.sum, Q=film.sumsq, spp=film.spp, width=film.width, height=film.height,
                 batches=batches, seconds=seconds)
        print(f"{film.spp}/{a.spp} spp, {seconds:.0f} s, load {loadavg()[0]:.1f}", flush=True)
    spp = film.spp
    mean, stderr = film.mean(), film.stderr()
    np.save(out / f"{a.scene}.npy", mean)
    np.save(out / f"{a.scene}.stderr.npy", stderr)
    rel = stderr / np.maximum(mean, 1e-3)
    meta = {"scene": f"{a.scene}.xml", "renderer": "PathLab mis, power light selection, balance heuristic",
            "spp": spp, "batches": batches, "batch_spp": a.batch, "seeds": f"{SEED0}..{SEED0 + batches - 1}",
            "threads": a.threads, "seconds": round(seconds, 1),
            "mean_rgb": mean.reshape(-1, 3).mean(0, dtype=np.float64).tolist(),
            "median_relative_stderr": float(np.median(rel)),
            "relmse_floor": reference_floor(mean, stderr),
            "command": f"python -m bench.make_reference --scene {a.scene} --spp {a.spp} --batch {a.batch} --threads {a.threads}"}
    (out / f"{a.scene}.json").write_text(json.dumps(meta, indent=1) + "\n")
    ckpt.unlink(missing_ok=True)
    print(json.dumps(meta, indent=1))


if __name__ == "__main__":
    main()
