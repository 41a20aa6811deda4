"""Scenes built in code for the scaling runs: the Cornell box of scenes/cbox.xml with

  build("mesh", triangles=N)  a displaced sphere of about N triangles (smooth vertex normals)
                              added inside the box (its boxes and light kept);
  build("lights", lights=N)   the box's own light replaced by N small square lamps under the
                              ceiling, in a grid, whose total power equals the original light.

Both are renderer.scene.description records compiled by renderer.scene.Scene, like a loaded file.
"""
from __future__ import annotations

import numpy as np

from bench.common import SCENE_FILES

CEILING_Y = 0.99          # the height of the Cornell box light, just below the ceiling


def _cbox():
    from renderer.scene.loader import load_description
    return load_description(str(SCENE_FILES["cbox"]))


def displaced_sphere(triangles: int, center=(0.35, 0.25, 0.15), radius=0.3, seed=1):
    """A UV sphere of 2·n·2n ≈ `triangles` triangles whose radius is displaced by a smooth
    bumpy function (so that the BVH cannot treat it as a sphere). Returns vertices, faces."""
    n = max(3, int(round(np.sqrt(triangles / 4))))
    m = 2 * n
    th = np.linspace(0, np.pi, n + 1)
    ph = np.linspace(0, 2 * np.pi, m + 1)[:-1]
    T, Ph = np.meshgrid(th, ph, indexing="ij")
    rng = np.random.default_rng(seed)
    r = np.ones_like(T)
    for _ in range(6):           # a few random low-frequency waves
        a, b, c = rng.uniform(2, 12), rng.uniform(2, 12), rng.uniform(0, 2 * np.pi)
        r += 0.03 * np.sin(a * T + c) * np.cos(b * Ph)
    r *= radius
    x = r * np.sin(T) * np.cos(Ph)
    y = r * np.cos(T)
    z = r * np.sin(T) * np.sin(Ph)
    v = np.stack([x, y, z], -1).reshape(-1, 3) + np.asarray(center)
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    a = i * m + j
    b = i * m + (j + 1) % m
    c = (i + 1) * m + j
    d = (i + 1) * m + (j + 1) % m
    f = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([b, d, c], -1).reshape(-1, 3)])
    return v, f


def build(kind: str, triangles: int = 0, lights: int = 0):
    from renderer.scene.description import EmitterDesc, MeshData, ShapeDesc, Source
    from renderer.scene.compile import Scene
    from renderer.scene import transform as tf

    desc = _cbox()
    src = Source("bench/gen.py", 0, "shape")
    white = next(s.bsdf for s in desc.shapes if s.id == "floor")
    if kind == "mesh":
        v, f = displaced_sphere(triangles)
        desc.shapes.append(ShapeDesc("obj", np.eye(4), src, bsdf=white, id="mesh",
                                     mesh=MeshData(v, f), smooth_normals=True))
    elif kind == "lights":
        light = next(s for s in desc.shapes if s.id == "light")
        desc.shapes.remove(light)
        L0 = np.asarray(light.emitter.radiance, np.float64)
        area0 = 4 * 0.23 * 0.19                     # the rectangle [-1,1]² scaled by 0.23 × 0.19
        k = int(np.ceil(np.sqrt(lights)))
        pitch = 1.6 / k                              # lamps spread over [-0.8, 0.8]² of the ceiling
        half = 0.25 * pitch
        radiance = L0 * area0 / (lights * (2 * half) ** 2)
        cells = [(ix, iz) for ix in range(k) for iz in range(k)][:lights]
        for n, (ix, iz) in enumerate(cells):
            x = -0.8 + (ix + 0.5) * pitch
            z = -0.8 + (iz + 0.5) * pitch
            m = tf.translate([x, CEILING_Y, z]) @ tf.rotate([1, 0, 0], 90) @ tf.scale([half, half, 1])
            em = EmitterDesc("area", src, radiance=radiance.copy())
            desc.shapes.append(ShapeDesc("rectangle", m, src, bsdf=white, emitter=em, id=f"lamp{n}"))
    else:
        raise ValueError(f"unknown generated scene {kind!r}")
    return Scene(desc)
