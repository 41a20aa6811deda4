"""Mitsuba's serialized mesh format (the `serialized` shape): zlib-compressed binary meshes,
several in one file.

A file is a sequence of meshes, each a little-endian uint16 0x041C (the format), uint16
version (3 or 4), then a zlib stream of

    uint32 flags    0x0001 vertex normals, 0x0002 texture coordinates, 0x0008 vertex
                    colours, 0x0010 face normals (documented as face_normals=true, but
                    Mitsuba 3 ignores it, and so does PathLab), 0x2000 double precision
                    (else single, 0x1000)
    (version 4) the shape's name, UTF-8, NUL-terminated
    uint64 vertex count, uint64 triangle count
    positions (V × 3), [normals (V × 3)], [uv (V × 2)], [colours (V × 3)] in float32 or
    float64; the triangles (F × 3) as uint32 (uint64 past 2³² vertices)

and the file ends with the offset of every mesh (uint64; uint32 in version 3) and their
count (uint32). `shape_index` picks one.

A serialized file is compressed binary from anybody: the compressed size is capped
(meshfile.MAX_FILE_BYTES), so are the counts (MAX_VERTICES, MAX_FACES), and nothing is
decompressed beyond what the header's counts need, which may be at most MAX_EXPANSION times
the compressed stream and MAX_MESH_BYTES in all: a decompression bomb is refused before it
is inflated. The arrays are read with numpy over the whole buffer, nothing per face in
Python. `write_serialized` writes the format (the test meshes are made with it).
"""
from __future__ import annotations

import os
import struct
import zlib

import numpy as np

from .description import MeshData, Source
from .meshfile import MeshReader, read_mesh_file

FORMAT = 0x041C
VERSIONS = (3, 4)
HAS_NORMALS, HAS_UV, HAS_COLORS, FACE_NORMALS = 0x0001, 0x0002, 0x0008, 0x0010
SINGLE, DOUBLE = 0x1000, 0x2000
MAX_VERTICES = 1 << 26
MAX_FACES = 1 << 26
MAX_NAME_BYTES = 4096
#: what a mesh's data may take once decompressed: in all, and per byte of its zlib stream
#: (mesh data compresses 1.5–4×; zlib can reach about 1000× on constant bytes)
MAX_MESH_BYTES = 1 << 30
MAX_EXPANSION = 64


class _Reader(MeshReader):
    def __init__(self, path: str, source: Source | None, data: bytes):
        super().__init__(path, source)
        self.data = data

    # -- where the mesh starts ------------------------------------------------------------
    def header(self, offset: int) -> int:
        """The version of the mesh whose header is at `offset`."""
        if offset + 4 > len(self.data):
            self.fail(f"no mesh at byte {offset}: the file has {len(self.data)} bytes")
        fmt, version = struct.unpack_from("<HH", self.data, offset)
        if fmt != FORMAT:
            self.fail(f"not a Mitsuba serialized mesh (bytes {offset}..{offset + 1} are "
                      f"0x{fmt:04X}, not the format identifier 0x041C)")
        if version not in VERSIONS:
            self.fail(f"serialized format version {version} is not supported (3 or 4)")
        return version

    def start(self, shape_index: int) -> tuple[int, int, int]:
        """(offset of its zlib stream, end of it, version) of mesh `shape_index`, from the
        table of offsets at the end of the file (version 3: uint32 offsets, 4: uint64)."""
        version = self.header(0)
        size = len(self.data)
        if size < 8:
            self.fail("the file ends inside its first mesh's header")
        count = struct.unpack_from("<I", self.data, size - 4)[0]
        width = 8 if version == 4 else 4
        table = size - 4 - width * count
        if count == 0 or table < 4:
            if shape_index == 0:                 # no usable table: one mesh, to the end
                return 4, size, version
            self.fail("the file's table of meshes is missing or damaged")
        if shape_index >= count:
            self.fail(f"shape_index {shape_index} is out of range: the file holds {count} "
                      f"mesh{'es' if count != 1 else ''} (0 to {count - 1})")
        offsets = np.frombuffer(self.data, "<u8" if width == 8 else "<u4", count, table)
        offset = int(offsets[shape_index])
        end = int(offsets[shape_index + 1]) if shape_index + 1 < count else table
        if not 0 <= offset < end <= table:
            self.fail(f"the file's table of meshes points outside the file (mesh "
                      f"{shape_index} at byte {offset})")
        if self.header(offset) != version:
            self.fail("the meshes of the file have different format versions")
        return offset + 4, end, version

    # -- the compressed stream ------------------------------------------------------------
    def inflate(self, begin: int, end: int, version: int) -> tuple[int, int, int, bytes]:
        """(flags, vertex count, face count, the mesh's arrays as bytes)."""
        stream = zlib.decompressobj()
        compressed = memoryview(self.data)[begin:end]
        out = bytearray()

        def need(n: int):
            """Inflate until `out` holds n bytes (never more than asked for)."""
            nonlocal compressed
            try:
                while len(out) < n:
                    chunk = stream.decompress(compressed, n - len(out))
                    compressed = stream.unconsumed_tail
                    out.extend(chunk)
                    if not chunk:
                        if not stream.eof and len(compressed):
                            continue
                        self.fail(f"the file is truncated: its compressed data ends after "
                                  f"{len(out)} of the {n} bytes that its header announces")
            except zlib.error as e:
                self.fail(f"the compressed data is damaged ({e})")

        need(4)
        flags = struct.unpack_from("<I", out, 0)[0]
        pos = 4
        if version == 4:                      # the name, NUL-terminated
            while True:
                need(pos + 1)
                if out[pos] == 0:
                    pos += 1
                    break
                pos += 1
                if pos > 4 + MAX_NAME_BYTES:
                    self.fail(f"the mesh's name is longer than {MAX_NAME_BYTES} bytes")
        need(pos + 16)
        n_vertices, n_faces = struct.unpack_from("<QQ", out, pos)
        pos += 16
        if n_vertices > MAX_VERTICES or n_faces > MAX_FACES:
            self.fail(f"the mesh declares {n_vertices} vertices and {n_faces} triangles; "
                      f"PathLab reads at most {MAX_VERTICES} of each")
        payload = self.payload_bytes(flags, n_vertices, n_faces)
        limit = min(MAX_MESH_BYTES, MAX_EXPANSION * (end - begin) + 4096)
        if payload > limit:
            self.fail(f"the mesh's header announces {payload} bytes of data from "
                      f"{end - begin} compressed bytes: more than PathLab inflates "
                      f"({limit} bytes; a decompression bomb, or a damaged file)")
        need(pos + payload)
        return flags, n_vertices, n_faces, bytes(out[pos:pos + payload])

    @staticmethod
    def payload_bytes(flags: int, n_vertices: int, n_faces: int) -> int:
        real = 8 if flags & DOUBLE else 4
        channels = 3 + 3 * bool(flags & HAS_NORMALS) + 2 * bool(flags & HAS_UV) \
            + 3 * bool(flags & HAS_COLORS)
        index = 8 if n_vertices > 0xFFFFFFFF else 4
        return n_vertices * channels * real + n_faces * 3 * index

    # -- the arrays -----------------------------------------------------------------------
    def build(self, shape_index: int) -> MeshData:
        begin, end, version = self.start(shape_index)
        flags, nv, nf, buf = self.inflate(begin, end, version)
        if nv == 0 or nf == 0:
            self.fail(f"mesh {shape_index} has no vertices or no triangles")
        real = np.dtype("<f8" if flags & DOUBLE else "<f4")
        pos = 0

        def take(k: int, dtype=real, count=nv) -> np.ndarray:
            nonlocal pos
            a = np.frombuffer(buf, dtype, count * k, pos)
            pos += a.nbytes
            return a.reshape(-1, k)

        vertices = self.finite(take(3), "position")
        normals = self.finite(take(3), "normal") if flags & HAS_NORMALS else None
        uv = self.finite(take(2), "texture coordinate") if flags & HAS_UV else None
        colors = self.finite(take(3), "colour", np.float32) if flags & HAS_COLORS else None
        faces = take(3, np.dtype("<u8" if nv > 0xFFFFFFFF else "<u4"), nf)
        bad = faces >= nv                     # (unsigned: no index can be negative)
        if bad.any():
            k = int(np.flatnonzero(bad.any(axis=1))[0])
            self.fail(f"triangle {k} of mesh {shape_index} refers to vertex "
                      f"{int(faces[k][bad[k]][0])}; the mesh has {nv} vertices")
        faces = faces.astype(np.int64)
        if normals is not None:
            length = np.linalg.norm(normals, axis=1)
            zero = length == 0
            if zero.any():
                self.fail(f"vertex {int(np.flatnonzero(zero)[0])} of mesh {shape_index} has a "
                          f"zero-length normal")
            normals = normals / length[:, None]
        attributes = {} if colors is None else {"vertex_color": colors}
        return MeshData(vertices=vertices, faces=faces, normals=normals, uv=uv,
                        attributes=attributes)

    def finite(self, a: np.ndarray, what: str, dtype=np.float64) -> np.ndarray:
        with np.errstate(invalid="ignore", over="ignore"):    # (NaNs and overflow: below)
            a = a.astype(dtype)
        bad = ~np.isfinite(a).all(axis=1)
        if bad.any():
            self.fail(f"vertex {int(np.flatnonzero(bad)[0])} has a non-finite {what}; NaN and "
                      f"infinity are not allowed")
        return a


def read_serialized(path: str | os.PathLike, shape_index: int = 0,
                    source: Source | None = None) -> MeshData:
    """Mesh `shape_index` of a serialized file (object space). `source` is the <shape> that
    references the file."""
    path = os.fspath(path)
    return _Reader(path, source, read_mesh_file(path, source, "serialized")).build(shape_index)


def write_serialized(path: str | os.PathLike, meshes, version: int = 4,
                     double: bool = False, names=None):
    """Write MeshData records as one serialized file (vertex colours from
    attributes['vertex_color']); the inverse of read_serialized."""
    parts, offsets, at = [], [], 0
    for k, m in enumerate(meshes):
        colors = m.attributes.get("vertex_color")
        flags = (DOUBLE if double else SINGLE) | (HAS_NORMALS if m.normals is not None else 0) \
            | (HAS_UV if m.uv is not None else 0) | (HAS_COLORS if colors is not None else 0)
        real = "<f8" if double else "<f4"
        body = struct.pack("<I", flags)
        if version == 4:
            body += (names[k] if names else f"mesh{k}").encode() + b"\0"
        body += struct.pack("<QQ", len(m.vertices), len(m.faces))
        for a in (m.vertices, m.normals, m.uv, colors):
            if a is not None:
                body += np.ascontiguousarray(a, real).tobytes()
        body += np.ascontiguousarray(m.faces, "<u4").tobytes()
        chunk = struct.pack("<HH", FORMAT, version) + zlib.compress(body)
        offsets.append(at)
        parts.append(chunk)
        at += len(chunk)
    table = np.array(offsets, "<u8" if version == 4 else "<u4").tobytes()
    with open(path, "wb") as fh:
        fh.write(b"".join(parts) + table + struct.pack("<I", len(offsets)))
