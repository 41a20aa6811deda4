"""Bit-identity of two versions of the renderer: render every built-in and test scene small
(64 × 48, 4 spp, seed 1) with each estimator and light selection, save the images, and compare
two such folders bit for bit.

A change that is not meant to alter images (a refactoring, a faster path) must leave every one
of them the same to the last bit. Render with the checkout under test, and with the commit
before it (a second worktree on PYTHONPATH), then compare:

    PYTHONPATH=/tmp/base python bench/identity.py render /tmp/ident-base
    python bench/identity.py render /tmp/ident-new
    python bench/identity.py compare /tmp/ident-base /tmp/ident-new

`render` imports `renderer` from wherever Python finds it first, and writes one .npy a case
plus `version.txt` (the renderer's file it used). `compare` prints, case by case, whether the
images are identical, or how many pixels differ and by how much."""
from __future__ import annotations

import argparse
import importlib.util
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENES = sorted(ROOT.glob("scenes/*.xml")) + sorted(ROOT.glob("scenes/tests/*.xml"))
CASES = ([("bsdf", "power")]
         + [(est, sel) for est in ("nee", "mis") for sel in ("uniform", "power", "tree")])


def case_name(scene: pathlib.Path, estimator: str, selection: str) -> str:
    return f"{scene.parent.name}-{scene.stem}-{estimator}-{selection}"


def render(out: pathlib.Path, width: int, height: int, spp: int, seed: int, only: list[str]):
    from renderer import Render, Settings, load_scene
    where = importlib.util.find_spec("renderer").origin     # which checkout renders
    out.mkdir(parents=True, exist_ok=True)
    (out / "version.txt").write_text(where + "\n")
    print("renderer from", where, flush=True)
    for path in SCENES:
        if only and path.stem not in only:
            continue
        t0 = time.perf_counter()
        scene = load_scene(path)
        for estimator, selection in CASES:
            settings = Settings(estimator=estimator, light_selection=selection, seed=seed,
                                width=width, height=height, threads=1)
            r = Render(scene, settings, parallel="threads")
            r.step(spp)
            np.save(out / (case_name(path, estimator, selection) + ".npy"), r.mean())
        print(f"{path.parent.name}/{path.name}: {time.perf_counter() - t0:.1f} s", flush=True)


def compare(a: pathlib.Path, b: pathlib.Path) -> int:
    names = sorted({p.name for p in a.glob("*.npy")} | {p.name for p in b.glob("*.npy")})
    differ = 0
    for name in names:
        pa, pb = a / name, b / name
        if not (pa.exists() and pb.exists()):
            print(f"{name[:-4]:50s} missing in {'first' if not pa.exists() else 'second'}")
            differ += 1
            continue
        x, y = np.load(pa), np.load(pb)
        if x.shape == y.shape and x.tobytes() == y.tobytes():
            print(f"{name[:-4]:50s} identical")
            continue
        differ += 1
        if x.shape != y.shape:
            print(f"{name[:-4]:50s} shapes {x.shape} and {y.shape}")
            continue
        bad = np.any(x.view(np.uint32) != y.view(np.uint32), axis=-1)
        d = np.abs(x.astype(np.float64) - y)
        rel = d / np.maximum(np.abs(x.astype(np.float64)), 1e-12)
        print(f"{name[:-4]:50s} {bad.sum()} of {bad.size} pixels differ, max |Δ| {d.max():.3g}, "
              f"max rel {rel[np.isfinite(rel)].max():.3g}, means {x.mean():.6g} {y.mean():.6g}")
    print(f"{len(names) - differ} of {len(names)} identical")
    return 1 if differ else 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("render")
    r.add_argument("out", type=pathlib.Path)
    r.add_argument("--width", type=int, default=64)
    r.add_argument("--height", type=int, default=48)
    r.add_argument("--spp", type=int, default=4)
    r.add_argument("--seed", type=int, default=1)
    r.add_argument("--only", nargs="*", default=[], help="scene stems to render (default: all)")
    c = sub.add_parser("compare")
    c.add_argument("a", type=pathlib.Path)
    c.add_argument("b", type=pathlib.Path)
    args = ap.parse_args(argv)
    if args.cmd == "render":
        render(args.out, args.width, args.height, args.spp, args.seed, args.only)
        return 0
    return compare(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
