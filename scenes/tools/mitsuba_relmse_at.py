"""Add Mitsuba 3's own relMSE at a smaller film size to a reference's JSON, for tests that
render a built-in scene small against its reference box-filtered down (exact for the box
pixel filter): one independent Mitsuba render of WxH at SPP (seed 7) against the reference
downsampled to WxH, measured with renderer.metrics.

    python scenes/tools/mitsuba_relmse_at.py scenes/textured_room.xml 64x64 --spp 64

Writes "mitsuba_relmse_WxH": {"SPP": value} into references/NAME.json beside the scene.
"""
from __future__ import annotations

import argparse
import json
import re
import tempfile
from pathlib import Path

import numpy as np

from renderer import metrics


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    ap.add_argument("size", help="WxH, dividing the reference's size")
    ap.add_argument("--spp", type=int, default=64)
    a = ap.parse_args(argv)
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    scene_path = Path(a.scene)
    w, h = (int(x) for x in a.size.split("x"))
    refs = scene_path.parent / "references"
    ref = np.load(refs / f"{scene_path.stem}.npy")
    fy, fx = ref.shape[0] // h, ref.shape[1] // w
    if (fy * h, fx * w) != ref.shape[:2]:
        raise SystemExit(f"{a.size} does not divide the reference's {ref.shape[1]}x{ref.shape[0]}")
    small = ref.reshape(h, fy, w, fx, 3).mean(axis=(1, 3))
    text = scene_path.read_text()
    text = re.sub(r'(<integer name="width" value=")\d+', rf"\g<1>{w}", text)
    text = re.sub(r'(<integer name="height" value=")\d+', rf"\g<1>{h}", text)
    # beside the scene, so that its relative file names resolve
    with tempfile.NamedTemporaryFile("w", suffix=".xml", dir=scene_path.parent) as tmp:
        tmp.write(text)
        tmp.flush()
        scene = mi.load_file(tmp.name)
        img = np.array(mi.render(scene, spp=a.spp, seed=7), np.float64)[..., :3]
    value = metrics.relmse(img, small.astype(np.float32))
    meta_path = refs / f"{scene_path.stem}.json"
    meta = json.loads(meta_path.read_text())
    meta.setdefault(f"mitsuba_relmse_{w}x{h}", {})[str(a.spp)] = value
    meta_path.write_text(json.dumps(meta, indent=1) + "\n")
    print(f"mitsuba_relmse_{w}x{h}[{a.spp}] = {value}")


if __name__ == "__main__":
    main()
