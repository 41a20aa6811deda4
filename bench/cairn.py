"""The benchmark's heavy scene, generated: a cairn of 440 pebbles under an open HDR sky.

    python -m bench.cairn [--cache DIR]      # writes DIR/cairn-<version>/cairn.xml, prints it

The shape of a real published scene, built in code (nothing of it is in git): 440 binary PLY
meshes (1.97 M triangles and 1.48 M vertices; nine in ten smooth, with vertex normals
and texture coordinates, one in ten faceted, with its vertices split per face and no
normals), each placed by its own to_world, seven materials (diffuse, rough plastic, rough
conductors), a 1024×512 OpenEXR sky as the only light, a 512² film with the gaussian
filter, 16 spp, path tracing to depth 8. The cairn fills the middle of the frame; most camera
rays see only the sky.

Deterministic (a fixed seed): the same files on every run. The folder is made once per
VERSION and reused (a file `complete` is written last; an interrupted build is redone).
"""
from __future__ import annotations

import argparse
import importlib.util
import os
import shutil
from pathlib import Path

import numpy as np

from bench.common import ROOT

VERSION = 1
SEED = 27
MESHES = 440
FACETED_EVERY = 10         # every tenth pebble is faceted (split vertices, no normals)
RINGS = 34                 # a pebble: RINGS − 1 rings of 2·RINGS vertices and two poles
SIZE = 512
SPP = 16
MAX_DEPTH = 8
SKY = (1024, 512)
MATERIALS = (
    '<bsdf type="diffuse" id="m0"><rgb name="reflectance" value="0.55, 0.52, 0.48"/></bsdf>',
    '<bsdf type="diffuse" id="m1"><rgb name="reflectance" value="0.35, 0.33, 0.31"/></bsdf>',
    '<bsdf type="diffuse" id="m2"><rgb name="reflectance" value="0.62, 0.45, 0.30"/></bsdf>',
    '<bsdf type="roughplastic" id="m3"><float name="alpha" value="0.15"/>'
    '<rgb name="diffuse_reflectance" value="0.20, 0.30, 0.45"/></bsdf>',
    '<bsdf type="roughplastic" id="m4"><float name="alpha" value="0.3"/>'
    '<rgb name="diffuse_reflectance" value="0.50, 0.18, 0.12"/></bsdf>',
    '<bsdf type="roughconductor" id="m5"><string name="material" value="Al"/>'
    '<float name="alpha" value="0.2"/></bsdf>',
    '<bsdf type="roughconductor" id="m6"><string name="material" value="Au"/>'
    '<float name="alpha" value="0.1"/></bsdf>',
)


def default_cache() -> Path:
    """$PATHLAB_BENCH_CACHE, else bench/cache in the repository (ignored by git)."""
    return Path(os.environ.get("PATHLAB_BENCH_CACHE") or ROOT / "bench" / "cache")


def pebble(rng, faceted: bool):
    """A unit pebble in object space: a sphere of RINGS rings whose radius is displaced by a
    few random low-frequency waves. Returns (vertices, normals or None, uv or None, faces);
    a faceted one has three vertices of its own per face."""
    n, m = RINGS, 2 * RINGS
    th = np.pi * np.arange(1, n) / n
    ph = 2 * np.pi * np.arange(m) / m
    T, Ph = np.meshgrid(th, ph, indexing="ij")
    T = np.concatenate([[[0.0] * m], T, [[np.pi] * m]])         # (n + 1, m): poles repeated
    Ph = np.concatenate([ph[None], Ph, ph[None]])
    r = np.ones_like(T)
    for _ in range(5):
        a, b, c = rng.uniform(1, 6), rng.integers(1, 5), rng.uniform(0, 2 * np.pi)
        r += 0.05 * np.sin(a * T + c) * np.cos(b * Ph + c)
    p = np.stack([r * np.sin(T) * np.cos(Ph), r * np.cos(T), r * np.sin(T) * np.sin(Ph)], -1)
    ring = 1 + (np.arange(n - 1)[:, None] * m + np.arange(m)[None, :])   # ring i ≥ 1, column j
    v = np.concatenate([p[0, :1], p[1:n].reshape(-1, 3), p[n, :1]])
    south = len(v) - 1
    j1 = (np.arange(m) + 1) % m
    caps_n = np.stack([np.zeros(m, int), ring[0, j1], ring[0]], -1)
    caps_s = np.stack([np.full(m, south), ring[-1], ring[-1, j1]], -1)
    a, b = ring[:-1], ring[:-1][:, j1]
    c, d = ring[1:], ring[1:][:, j1]
    quads = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                            np.stack([b, d, c], -1).reshape(-1, 3)])
    f = np.concatenate([caps_n, quads, caps_s])
    if faceted:
        return v[f].reshape(-1, 3), None, None, np.arange(3 * len(f)).reshape(-1, 3)
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    vn = np.zeros_like(v)
    for k in range(3):
        np.add.at(vn, f[:, k], fn)
    vn /= np.linalg.norm(vn, axis=1, keepdims=True)
    uv = np.stack([np.concatenate([[0.0], (np.arange((n - 1) * m) % m) / m, [0.0]]),
                   np.concatenate([[0.0], np.repeat(np.arange(1, n) / n, m), [1.0]])], -1)
    return v, vn, uv, f


def write_ply(path: Path, v, vn, uv, f):
    """Binary little-endian PLY: float32 x y z [nx ny nz u v], faces as uchar + int32 × 3."""
    names = ["x", "y", "z"] + (["nx", "ny", "nz", "u", "v"] if vn is not None else [])
    cols = [v] + ([vn, uv] if vn is not None else [])
    rec = np.concatenate(cols, axis=1).astype("<f4")
    faces = np.empty(len(f), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    faces["n"], faces["i"] = 3, f
    head = ["ply", "format binary_little_endian 1.0", f"element vertex {len(v)}"]
    head += [f"property float {name}" for name in names]
    head += [f"element face {len(f)}", "property list uchar int vertex_indices", "end_header"]
    with open(path, "wb") as out:
        out.write(("\n".join(head) + "\n").encode("ascii"))
        out.write(rec.tobytes())
        out.write(faces.tobytes())


def placements(rng):
    """Where each pebble goes: a cairn, large flat stones at the bottom, smaller rounder ones
    towards the top, each tilted a little; (scale xyz, rotation axis, angle, position)."""
    out, y = [], 0.0
    layers = 40
    per = MESHES // layers
    for layer in range(layers):
        t = layer / (layers - 1)
        size = 0.55 - 0.4 * t
        for k in range(per):
            ang = 2 * np.pi * (k + 0.5 * layer) / per
            spread = size * (1.3 - 0.6 * t) * rng.uniform(0.4, 1.0)
            pos = (spread * np.cos(ang), y + rng.uniform(-0.05, 0.05) * size, spread * np.sin(ang))
            scale = size * np.array([rng.uniform(0.8, 1.1), rng.uniform(0.3, 0.5), rng.uniform(0.7, 1.0)])
            axis = rng.normal(size=3)
            out.append((scale, axis / np.linalg.norm(axis), rng.uniform(-25, 25), pos))
        y += 0.8 * size * 0.45
    return out, y


def _sky():
    """scenes/tools/make_sky.py's sky function, loaded from its file."""
    spec = importlib.util.spec_from_file_location("make_sky", ROOT / "scenes" / "tools" / "make_sky.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.sky


def write_scene(folder: Path) -> Path:
    from renderer.imageio import save_image
    rng = np.random.default_rng(SEED)
    (folder / "meshes").mkdir(parents=True, exist_ok=True)
    save_image(folder / "sky.exr", _sky()(*SKY, 30.0, 50.0, 2.0, 800.0))
    shapes = []
    where, height = placements(rng)
    for i, (scale, axis, angle, pos) in enumerate(where):
        v, vn, uv, f = pebble(rng, faceted=i % FACETED_EVERY == FACETED_EVERY - 1)
        write_ply(folder / "meshes" / f"pebble{i:03d}.ply", v, vn, uv, f)
        mat = int(rng.integers(len(MATERIALS)))
        shapes.append(
            f'    <shape type="ply"><string name="filename" value="meshes/pebble{i:03d}.ply"/>\n'
            f'        <transform name="to_world"><scale x="{scale[0]:.5f}" y="{scale[1]:.5f}" '
            f'z="{scale[2]:.5f}"/><rotate x="{axis[0]:.5f}" y="{axis[1]:.5f}" z="{axis[2]:.5f}" '
            f'angle="{angle:.3f}"/><translate x="{pos[0]:.5f}" y="{pos[1]:.5f}" z="{pos[2]:.5f}"/>'
            f'</transform>\n        <ref id="m{mat}"/></shape>')
    mid = 0.5 * height
    xml = f"""<?xml version="1.0" encoding="utf-8"?>
<!-- Generated by bench/cairn.py (version {VERSION}): do not edit. -->
<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="{MAX_DEPTH}"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0.8, {mid + 0.6:.3f}, {5.2 + height:.3f}" target="0, {mid:.3f}, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="{SPP}"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="{SIZE}"/>
            <integer name="height" value="{SIZE}"/>
            <rfilter type="gaussian"/>
        </film>
    </sensor>
    <emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>
""" + "\n".join("    " + m for m in MATERIALS) + "\n" + "\n".join(shapes) + "\n</scene>\n"
    path = folder / "cairn.xml"
    path.write_text(xml)
    return path


def ensure(cache: Path | None = None) -> Path:
    """The scene file, generated into the cache folder if it is not there yet."""
    folder = (cache or default_cache()) / f"cairn-{VERSION}"
    if (folder / "complete").is_file():
        return folder / "cairn.xml"
    tmp = folder.with_name(folder.name + f".tmp{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    write_scene(tmp)
    (tmp / "complete").write_text("")
    shutil.rmtree(folder, ignore_errors=True)
    os.replace(tmp, folder)
    return folder / "cairn.xml"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cache", default=None, help="folder of generated scenes (default: bench/cache)")
    a = ap.parse_args(argv)
    print(ensure(Path(a.cache) if a.cache else None))


if __name__ == "__main__":
    main()
