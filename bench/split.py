"""MIS's split of the samples on the Veach plates: which n_l : n_b is best for which plate?

Renders the plates with MIS at the splits 1:3, 1:1, 3:1 (light : BSDF samples; and 1:0,
0:1, the strategies alone) at the same spp and seeds, one render thread, interleaved (each
round renders every split in turn, so that a change in the machine's load falls on all
alike), and reports relMSE against the Mitsuba 3 reference, over the whole image and over
each plate (the pixels whose camera ray finds it), the CPU seconds of the render, and the
efficiency 1 / (relMSE × seconds). Writes bench/split.md.

    python3 bench/split.py [--rounds 2] [--spp 64] [--scale 2] [--selection uniform]
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from pathlab import resources
from renderer import Render, Settings, load_scene
from renderer.metrics import relmse

BENCH = Path(__file__).resolve().parent
SPLITS = ((1, 3), (1, 1), (3, 1), (1, 0), (0, 1))


def downsample(a, k):
    h, w = a.shape[0] // k, a.shape[1] // k
    return a.reshape(h, k, w, k, 3).mean(axis=(1, 3))


def plate_masks(scene, width, height):
    """{name: (H, W) bool}: the pixels whose centre's camera ray finds each plate the camera
    sees (the scene's rough conductors, roughest first, named by their α), in each quarter of
    the image's width: where the plate reflects light 0 (the smallest) .. 3 (the largest)."""
    cam = scene.camera(width, height)
    pixel = np.arange(width * height)
    half = np.full(len(pixel), 0.5, np.float32)
    o, d, tfar = cam.generate_rays(pixel, half, half)
    prim, u, v, t = scene.intersect(o, d, tfar)
    hit = prim >= 0
    material = np.full(len(pixel), -1)
    surf = scene.surface(prim[hit], u[hit], v[hit], t[hit], o[:, hit], d[:, hit])
    material[hit] = surf.material
    plates = sorted((i for i, m in enumerate(scene.materials) if m.type == "roughconductor"),
                    key=lambda i: -scene.materials[i].params["alpha"])
    masks = {}
    quarter = np.arange(width) * 4 // width             # the lights stand over the quarters
    for i in plates:
        plate = (material == i).reshape(height, width)
        for q in range(4):
            if plate.any():
                masks[f"α {scene.materials[i].params['alpha']:g}, light {q}"] = plate & (quarter == q)[None]
    return masks


def masked_relmse(image, ref, mask):
    return relmse(image[mask][None], ref[mask][None])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--scale", type=int, default=2, help="the reference's box-filter factor")
    ap.add_argument("--selection", default="uniform")
    ap.add_argument("--out", default=str(BENCH / "split.md"))
    a = ap.parse_args(argv)
    scene = load_scene(str(resources.scenes_dir() / "veach_mis.xml"))
    ref = downsample(np.load(resources.references_dir() / "veach_mis.npy").astype(np.float64), a.scale)
    H, W = ref.shape[:2]
    masks = plate_masks(scene, W, H)
    rows = {s: {"relmse": [], "plates": [], "seconds": []} for s in SPLITS}
    for k in range(a.rounds):
        for split in SPLITS:
            settings = Settings(estimator="mis", light_samples=split[0], bsdf_samples=split[1],
                                light_selection=a.selection, seed=100 + k, width=W, height=H, threads=1)
            t0 = time.process_time()
            with Render(scene, settings, parallel="threads") as r:
                r.step(a.spp)
                image = r.mean().astype(np.float64)
            rows[split]["seconds"].append(time.process_time() - t0)
            rows[split]["relmse"].append(relmse(image, ref))
            rows[split]["plates"].append([masked_relmse(image, ref, m) for m in masks.values()])
            print(split, k, f"{rows[split]['relmse'][-1]:.4g}", f"{rows[split]['seconds'][-1]:.1f} s", flush=True)
    write(a, rows, masks)


def write(a, rows, masks):
    base = (1, 1)
    regions = list(masks)
    mean = {s: (float(np.mean(r["relmse"])), np.mean(r["plates"], axis=0), float(np.mean(r["seconds"])))
            for s, r in rows.items()}
    names = [f"{s[0]}:{s[1]}" for s in SPLITS]
    lines = ["# MIS's split on the Veach plates", "",
             f"`python3 bench/split.py --rounds {a.rounds} --spp {a.spp} --scale {a.scale} --selection {a.selection}`: "
             f"MIS, balance heuristic, {a.selection} light selection, {a.spp} spp at 1/{a.scale} of the "
             f"reference's size, mean of {a.rounds} seeds; relMSE against the Mitsuba 3 reference over the "
             "image, CPU seconds on one render thread, the efficiency 1 / (relMSE × seconds) relative to "
             "1:1's; then relMSE over the pixels of each plate the camera sees (roughest, nearest first) "
             "in each quarter of the image, where it reflects light 0 (the smallest) .. light 3 (the largest).", "",
             "| light : BSDF | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    e_base = 1 / (mean[base][0] * mean[base][2])
    lines.append("| relMSE | " + " | ".join(f"{mean[s][0]:.4g}" for s in SPLITS) + " |")
    lines.append("| seconds | " + " | ".join(f"{mean[s][2]:.1f}" for s in SPLITS) + " |")
    lines.append("| efficiency vs 1:1 | " + " | ".join(f"{1 / (mean[s][0] * mean[s][2]) / e_base:.2f}"
                                                       for s in SPLITS) + " |")
    mixed = ((1, 3), (1, 1), (3, 1))
    for i, region in enumerate(regions):
        best = min(mixed, key=lambda s: mean[s][1][i])
        lines.append(f"| {region} ({int(masks[region].sum())} px) | "
                     + " | ".join((f"**{mean[s][1][i]:.3g}**" if s == best else f"{mean[s][1][i]:.3g}")
                                  for s in SPLITS) + " |")
    lines += ["", "Bold: the lowest relMSE at equal spp among 1:3, 1:1 and 3:1.", ""]
    Path(a.out).write_text("\n".join(lines))
    Path(a.out).with_suffix(".json").write_text(json.dumps(
        {"regions": regions, **{f"{s[0]}:{s[1]}": r for s, r in rows.items()}}, indent=1) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
