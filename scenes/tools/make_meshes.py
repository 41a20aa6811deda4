"""Write the meshes of scenes/tests/shapes.xml (the reference test of the serialized, cylinder
and PLY-attribute shapes) and the hostile serialized files of the corpus.

    python scenes/tools/make_meshes.py

  scenes/tests/meshes/turned.serialized  version 4, two meshes: 0 a vase turned about +z
                                         (float32, normals, uv), 1 a twisted hexagonal
                                         prism (float64, no normals: Mitsuba's smooth ones)
  scenes/tests/meshes/prism_v3.serialized  version 3, one mesh: the prism again, with the
                                         face-normals flag (which Mitsuba 3 ignores)
  scenes/tests/meshes/blob.ply           a bumpy ball, binary little endian, with vertex
                                         colours (color_0..2) and face colours (r g b)
  scenes/tests/meshes/painted.ply        a lumpy ball, binary little endian, painted for
                                         the mesh_attribute textures: vertex colours
                                         (color_0..2), a vertex scalar (gloss_0) and face
                                         colours (color_0..2), all floats in [0.05, 0.95]
  tests/corpus/meshes/*.serialized       broken files (see tests/corpus/README.md)

Deterministic: the output is the same on every run.
"""
from __future__ import annotations

import struct
import sys
import zlib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent.parent
sys.path.insert(0, str(ROOT))

from renderer.scene import serialized  # noqa: E402
from renderer.scene.description import MeshData  # noqa: E402
from renderer.scene.shapes import icosphere  # noqa: E402


def vase(n_phi=48, n_z=24) -> MeshData:
    """A surface of revolution r(z) = 0.35 + 0.15 sin(2πz·1.3) for z in [0, 1]."""
    z = np.linspace(0, 1, n_z)
    phi = np.linspace(0, 2 * np.pi, n_phi + 1)
    r = 0.35 + 0.15 * np.sin(2 * np.pi * 1.3 * z)
    dr = 0.15 * 2 * np.pi * 1.3 * np.cos(2 * np.pi * 1.3 * z)
    P, Z = np.meshgrid(phi, z)
    R, DR = np.meshgrid(phi * 0, r)[1], np.meshgrid(phi * 0, dr)[1]
    v = np.stack((R * np.cos(P), R * np.sin(P), Z), -1).reshape(-1, 3)
    n = np.stack((np.cos(P), np.sin(P), -DR), -1).reshape(-1, 3)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    uv = np.stack((P / (2 * np.pi), Z), -1).reshape(-1, 2)
    w = n_phi + 1
    i, j = np.meshgrid(np.arange(n_phi), np.arange(n_z - 1))
    a = (j * w + i).ravel()
    f = np.concatenate((np.stack((a, a + 1, a + w + 1), 1), np.stack((a, a + w + 1, a + w), 1)))
    return MeshData(vertices=v, faces=f, normals=n, uv=uv)


def prism(levels=6) -> MeshData:
    """A hexagonal prism of radius 0.3, height 0.8, twisted by 60° from bottom to top."""
    z = np.linspace(0, 0.8, levels)
    ang = np.arange(6)[None, :] * np.pi / 3 + z[:, None] * (np.pi / 3) / 0.8
    v = np.stack((0.3 * np.cos(ang), 0.3 * np.sin(ang), np.repeat(z[:, None], 6, 1)), -1)
    v = v.reshape(-1, 3)
    faces = []
    for k in range(levels - 1):
        for i in range(6):
            a, b = k * 6 + i, k * 6 + (i + 1) % 6
            faces += [[a, b, b + 6], [a, b + 6, a + 6]]
    top = len(v)
    v = np.vstack((v, [[0, 0, 0.8]]))
    faces += [[(levels - 1) * 6 + i, (levels - 1) * 6 + (i + 1) % 6, top] for i in range(6)]
    return MeshData(vertices=v, faces=np.array(faces))


def blob_ply(path: Path):
    v, f = icosphere(2)
    rng = np.random.default_rng(3)
    v = v * (1 + 0.08 * np.sin(5 * v[:, :1]) * np.cos(4 * v[:, 1:2]))
    vc = (0.5 + 0.5 * v).astype(np.float32)
    fc = rng.integers(0, 256, (len(f), 3)).astype(np.uint8)
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(v)}\n"
              "property float x\nproperty float y\nproperty float z\n"
              "property float color_0\nproperty float color_1\nproperty float color_2\n"
              f"element face {len(f)}\nproperty list uchar int vertex_indices\n"
              "property uchar r\nproperty uchar g\nproperty uchar b\nend_header\n").encode()
    vert = np.hstack((v.astype(np.float32), vc)).astype("<f4").tobytes()
    face = b"".join(struct.pack("<B3i3B", 3, *tri, *c) for tri, c in zip(f.tolist(), fc.tolist()))
    path.write_bytes(header + vert + face)


def painted_ply(path: Path):
    v, f = icosphere(3)
    rng = np.random.default_rng(8)
    v = v * (1 + 0.1 * np.sin(3 * v[:, :1] + 1) * np.cos(2 * v[:, 2:3]))
    x, y, z = v.T
    vc = np.stack((0.5 + 0.45 * np.sin(3 * x), 0.5 + 0.45 * np.cos(2 * y + z), 0.5 + 0.45 * z), 1)
    gloss = 0.5 + 0.45 * np.sin(4 * y)
    fc = rng.uniform(0.05, 0.95, (len(f), 3))
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(v)}\n"
              "property float x\nproperty float y\nproperty float z\n"
              "property float color_0\nproperty float color_1\nproperty float color_2\n"
              f"property float gloss_0\nelement face {len(f)}\n"
              "property list uchar int vertex_indices\n"
              "property float color_0\nproperty float color_1\nproperty float color_2\n"
              "end_header\n").encode()
    vert = np.hstack((v, vc, gloss[:, None])).astype("<f4").tobytes()
    face = b"".join(struct.pack("<B3i3f", 3, *tri, *c) for tri, c in zip(f.tolist(), fc.tolist()))
    path.write_bytes(header + vert + face)


def corpus(folder: Path):
    """Broken serialized files: each fails with one clear SceneError."""
    good = folder / "_good.serialized"
    serialized.write_serialized(good, [prism()])
    data = good.read_bytes()
    good.unlink()
    (folder / "truncated.serialized").write_bytes(data[:len(data) // 2])
    (folder / "not_serialized.serialized").write_bytes(b"PK\x03\x04" + data[4:])
    (folder / "version9.serialized").write_bytes(struct.pack("<HH", 0x041C, 9) + data[4:])
    # a header announcing 16 million vertices over 64 KiB of zeros (a zlib bomb)
    body = struct.pack("<I", serialized.SINGLE) + b"bomb\0" + struct.pack("<QQ", 1 << 24, 1)
    bomb = struct.pack("<HH", 0x041C, 4) + zlib.compress(body + bytes(1 << 16), 9)
    (folder / "bomb.serialized").write_bytes(bomb + struct.pack("<QI", 0, 1))
    serialized.write_serialized(folder / "two.serialized", [prism(), prism()])
    bad = MeshData(vertices=prism().vertices, faces=np.array([[0, 1, 99]]))
    serialized.write_serialized(folder / "bad_index.serialized", [bad])


def main():
    meshes = ROOT / "scenes" / "tests" / "meshes"
    serialized.write_serialized(meshes / "turned.serialized", [vase(), prism()],
                                names=["vase", "prism"])
    # the second mesh in double precision: write it alone, then join the two files' parts
    serialized.write_serialized(meshes / "_prism64.serialized", [prism()], double=True,
                                names=["prism"])
    first = (meshes / "turned.serialized").read_bytes()
    count = struct.unpack("<I", first[-4:])[0]
    offsets = np.frombuffer(first[-4 - 8 * count:-4], "<u8")
    second = (meshes / "_prism64.serialized").read_bytes()[:-12]
    (meshes / "_prism64.serialized").unlink()
    joined = first[:offsets[1]] + second
    table = np.array([0, offsets[1]], "<u8").tobytes() + struct.pack("<I", 2)
    (meshes / "turned.serialized").write_bytes(joined + table)
    p = prism()
    serialized.write_serialized(meshes / "prism_v3.serialized", [p], version=3)
    raw = bytearray((meshes / "prism_v3.serialized").read_bytes())
    body = zlib.decompress(bytes(raw[4:-8]))
    flags = struct.unpack_from("<I", body)[0] | serialized.FACE_NORMALS
    packed = struct.pack("<HH", 0x041C, 3) + zlib.compress(struct.pack("<I", flags) + body[4:])
    (meshes / "prism_v3.serialized").write_bytes(packed + struct.pack("<II", 0, 1))
    blob_ply(meshes / "blob.ply")
    painted_ply(meshes / "painted.ply")
    corpus(ROOT / "tests" / "corpus" / "meshes")


if __name__ == "__main__":
    main()
