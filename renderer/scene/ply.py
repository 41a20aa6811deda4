"""Stanford PLY reader: positions, normals, texture coordinates and (fan-triangulated) faces.

A PLY file is a text header that declares elements (`element vertex 8`) and their
properties (`property float x`, `property list uchar int vertex_indices`), then the data,
in the header's order, as text (`format ascii 1.0`) or packed binary
(`binary_little_endian` / `binary_big_endian`). Read, as Mitsuba's ply shape does:

  vertex  x y z (required), nx ny nz (shading normals), and texture coordinates named
          u v, s t, texture_u texture_v or texture_s texture_t (as written: no v flip);
          other properties are kept as Mitsuba's mesh attributes (see `_attributes`:
          NAME_0 NAME_1 NAME_2 → vertex_NAME, r g b → vertex_color), for mesh_attribute
          textures;
  face    the list vertex_indices (or vertex_index), and attributes as the vertices'
          (face_NAME, face_color: one row per triangle). Mitsuba accepts triangles only;
          PathLab also splits polygons into the fan (c0, ci, ci+1), like its OBJ reader.

Other elements are read over. Errors (a bad header, a file shorter than its header says,
indices out of range, NaN or infinite numbers, zero-length normals, more than MAX_VERTICES
or MAX_FACES) name the PLY file, and the <shape> that references it.

Speed: binary elements of fixed-size records are one np.frombuffer; faces whose lists all
have the same length (the usual all-triangle mesh) too, and their lengths are checked
afterwards; only mixed polygon sizes walk the faces one by one.
"""
from __future__ import annotations

import os
import struct

import numpy as np

from .description import MeshData, Source
from .meshfile import MeshReader, read_mesh_file

MAX_HEADER_BYTES = 1 << 16
MAX_VERTICES = 1 << 26
MAX_FACES = 1 << 26
#: polygons of more corners than this are not meshes
MAX_CORNERS = 255

TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2",
         "int16": "i2", "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4",
         "uint": "u4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
         "float64": "f8"}
FORMATS = {"ascii": None, "binary_little_endian": "<", "binary_big_endian": ">"}
UV_NAMES = (("u", "v"), ("s", "t"), ("texture_u", "texture_v"), ("texture_s", "texture_t"))


class _Element:
    def __init__(self, name: str, count: int, line: int):
        self.name, self.count, self.line = name, count, line
        self.props: list[tuple[str, str, str | None]] = []    # (name, type, list item type)

    @property
    def fixed(self) -> bool:
        return all(item is None for _, _, item in self.props)


class _Reader(MeshReader):
    def __init__(self, path: str, source: Source | None, data: bytes):
        super().__init__(path, source)
        self.data = data

    # -- header -------------------------------------------------------------------------
    def header(self):
        data = self.data
        if not data.startswith(b"ply"):
            self.fail("not a PLY file (it does not start with 'ply')", 1)
        end = data.find(b"end_header", 0, MAX_HEADER_BYTES)
        if end < 0:
            self.fail(f"no 'end_header' line in the first {MAX_HEADER_BYTES // 1024} KiB")
        stop = data.find(b"\n", end)
        if stop < 0:
            self.fail("the file ends right after 'end_header' (no data)")
        try:
            text = data[:end].decode("ascii")
        except UnicodeDecodeError:
            self.fail("the header is not ASCII text")
        fmt, elements = None, []
        for number, line in enumerate(text.replace("\r", "").split("\n"), start=1):
            words = line.split()
            if not words or words[0] in ("comment", "obj_info") or number == 1:
                continue
            key = words[0]
            if key == "format":
                if len(words) != 3 or words[1] not in FORMATS:
                    self.fail(f"unknown format line '{line.strip()[:60]}' (expected ascii, "
                              f"binary_little_endian or binary_big_endian, version 1.0)", number)
                fmt = words[1]
            elif key == "element":
                if len(words) != 3 or not words[2].isdigit():
                    self.fail(f"malformed element line '{line.strip()[:60]}' (expected "
                              f"'element NAME COUNT')", number)
                elements.append(_Element(words[1], int(words[2]), number))
            elif key == "property":
                if not elements:
                    self.fail("a property before any element", number)
                if len(words) == 3 and words[1] in TYPES:
                    elements[-1].props.append((words[2], TYPES[words[1]], None))
                elif (len(words) == 5 and words[1] == "list" and words[2] in TYPES
                      and words[3] in TYPES):
                    if TYPES[words[2]][0] == "f":
                        self.fail("a list's length must have an integer type", number)
                    elements[-1].props.append((words[4], TYPES[words[2]], TYPES[words[3]]))
                else:
                    self.fail(f"malformed property line '{line.strip()[:60]}' (types: "
                              f"{', '.join(TYPES)})", number)
            else:
                self.fail(f"unknown header line '{line.strip()[:60]}'", number)
        if fmt is None:
            self.fail("the header has no 'format' line", 1)
        return fmt, elements, stop + 1

    # -- binary data --------------------------------------------------------------------
    def binary(self, elements, offset: int, endian: str) -> dict:
        out = {}
        data = self.data
        for el in elements:
            self.check_count(el)
            if el.fixed:
                dtype = np.dtype([(f"p{i}", endian + t) for i, (_, t, _) in enumerate(el.props)])
                if offset + el.count * dtype.itemsize > len(data):
                    self.truncated(el)
                rec = np.frombuffer(data, dtype, el.count, offset)
                offset += el.count * dtype.itemsize
                out[el.name] = {name: rec[f"p{i}"] for i, (name, _, _) in enumerate(el.props)}
                continue
            values, offset = self.binary_lists(el, offset, endian)
            out[el.name] = values
        return out

    def binary_lists(self, el: _Element, offset: int, endian: str):
        """An element with list properties: uniform list lengths in one frombuffer (those
        of the first record, checked for all), else record by record."""
        data = self.data
        if el.count == 0:
            return {name: np.zeros((0, 0)) for name, _, _ in el.props}, offset
        lengths, pos = [], offset
        for name, t, item in el.props:                     # the first record's layout
            if pos + np.dtype(t).itemsize > len(data):
                self.truncated(el)
            if item is None:
                pos += np.dtype(t).itemsize
                lengths.append(None)
            else:
                n = int(np.frombuffer(data, endian + t, 1, pos)[0])
                if not 0 <= n <= MAX_CORNERS:
                    return self.binary_records(el, offset, endian)     # which says why
                pos += np.dtype(t).itemsize + n * np.dtype(item).itemsize
                lengths.append(n)
        fields = []
        for i, ((name, t, item), n) in enumerate(zip(el.props, lengths)):
            if item is None:
                fields.append((f"p{i}", endian + t))
            else:
                fields += [(f"n{i}", endian + t), (f"p{i}", endian + item, (n,))]
        dtype = np.dtype(fields)
        if offset + el.count * dtype.itemsize <= len(data):
            rec = np.frombuffer(data, dtype, el.count, offset)
            if all(n is None or np.all(rec[f"n{i}"] == n) for i, n in enumerate(lengths)):
                values = {name: rec[f"p{i}"] for i, (name, _, _) in enumerate(el.props)}
                return values, offset + el.count * dtype.itemsize
        return self.binary_records(el, offset, endian)

    def binary_records(self, el: _Element, offset: int, endian: str):
        """Record by record (lists of differing lengths): lists become (count, longest)
        arrays padded with −1, and their lengths go to NAME + '#'."""
        data = self.data
        cols: dict[str, list] = {name: [] for name, _, _ in el.props}
        codes = {"i1": "b", "u1": "B", "i2": "h", "u2": "H", "i4": "i", "u4": "I", "f4": "f",
                 "f8": "d"}
        fmt = {t: struct.Struct(endian + codes[t]) for t in codes}
        try:
            for _ in range(el.count):
                for name, t, item in el.props:
                    s = fmt[t]
                    value = s.unpack_from(data, offset)[0]
                    offset += s.size
                    if item is None:
                        cols[name].append(value)
                        continue
                    if not 0 <= value <= MAX_CORNERS:
                        self.fail(f"a {el.name} list of {value} entries (at most "
                                  f"{MAX_CORNERS})")
                    items = struct.unpack_from(endian + codes[item] * value, data, offset)
                    offset += fmt[item].size * value
                    cols[name].append(items)
        except struct.error:
            self.truncated(el)
        return _columns(cols), offset

    # -- text data ----------------------------------------------------------------------
    def ascii(self, elements, offset: int) -> dict:
        tokens = self.data[offset:].split()
        out, pos = {}, 0
        for el in elements:
            self.check_count(el)
            width = len(el.props)
            if el.fixed:
                if pos + el.count * width > len(tokens):
                    self.truncated(el)
                block = self.numbers(tokens[pos:pos + el.count * width], el)
                pos += el.count * width
                block = block.reshape(el.count, width)
                out[el.name] = {name: block[:, i] for i, (name, _, _) in enumerate(el.props)}
                continue
            values, pos = self.ascii_uniform(el, tokens, pos)
            out[el.name] = values
        return out

    def ascii_uniform(self, el: _Element, tokens, pos: int):
        """An element with lists: if every record has the first record's list lengths, one
        reshape of the numbers, else record by record."""
        width, lengths, at = 0, [], pos
        try:
            for _, _, item in el.props:
                n = None if item is None else int(tokens[at])
                if n is not None and not 0 <= n <= MAX_CORNERS:
                    return self.ascii_lists(el, tokens, pos)           # which says why
                lengths.append(n)
                width += 1 if n is None else 1 + n
                at += 1 if n is None else 1 + n
        except (IndexError, ValueError):
            return self.ascii_lists(el, tokens, pos)
        if el.count and pos + el.count * width <= len(tokens):
            try:
                block = np.array(tokens[pos:pos + el.count * width], dtype=np.float64)
            except ValueError:
                return self.ascii_lists(el, tokens, pos)
            block = block.reshape(el.count, width)
            values, col = {}, 0
            uniform = True
            for (name, _, item), n in zip(el.props, lengths):
                if n is None:
                    values[name] = block[:, col]
                    col += 1
                else:
                    uniform &= bool(np.all(block[:, col] == n))
                    values[name] = block[:, col + 1:col + 1 + n]
                    col += 1 + n
            if uniform:
                return values, pos + el.count * width
        return self.ascii_lists(el, tokens, pos)

    def numbers(self, toks, el: _Element) -> np.ndarray:
        try:
            return np.array(toks, dtype=np.float64) if toks else np.zeros(0)
        except ValueError:
            for tok in toks:
                try:
                    float(tok)
                except ValueError:
                    self.fail(f"malformed number '{tok[:40].decode('utf-8', 'replace')}' in "
                              f"the {el.name} data")
            raise

    def ascii_lists(self, el: _Element, tokens, pos: int):
        cols: dict[str, list] = {name: [] for name, _, _ in el.props}
        try:
            for _ in range(el.count):
                for name, _, item in el.props:
                    if item is None:
                        cols[name].append(float(tokens[pos]))
                        pos += 1
                        continue
                    n = int(tokens[pos])
                    if not 0 <= n <= MAX_CORNERS:
                        self.fail(f"a {el.name} list of {n} entries (at most {MAX_CORNERS})")
                    cols[name].append(tuple(float(x) for x in tokens[pos + 1:pos + 1 + n]))
                    if len(cols[name][-1]) < n:
                        raise IndexError
                    pos += 1 + n
        except IndexError:
            self.truncated(el)
        except ValueError:
            self.fail(f"malformed number near token {pos + 1} of the data, in the {el.name} "
                      f"element")
        return _columns(cols), pos

    # -- checks -------------------------------------------------------------------------
    def check_count(self, el: _Element):
        cap = MAX_VERTICES if el.name == "vertex" else MAX_FACES
        if el.count > cap:
            self.fail(f"{el.count} {el.name} elements; PathLab reads at most {cap}", el.line)

    def truncated(self, el: _Element):
        self.fail(f"the file is truncated: it ends inside the {el.count} '{el.name}' elements "
                  f"that its header declares", el.line)

    # -- assembly -----------------------------------------------------------------------
    def build(self) -> MeshData:
        fmt, elements, offset = self.header()
        by_name = {el.name: el for el in elements}
        vertex, face = by_name.get("vertex"), by_name.get("face")
        if vertex is None or face is None:
            self.fail("a mesh needs a 'vertex' and a 'face' element")
        names = [p[0] for p in vertex.props]
        for axis in "xyz":
            if axis not in names:
                self.fail(f"the vertex element has no '{axis}' property", vertex.line)
        lists = [p[0] for p in face.props if p[2] is not None]
        index_name = next((n for n in ("vertex_indices", "vertex_index") if n in lists), None)
        if index_name is None:
            self.fail("the face element has no 'vertex_indices' (or 'vertex_index') list",
                      face.line)
        if FORMATS[fmt] is None:
            values = self.ascii(elements, offset)
        else:
            values = self.binary(elements, offset, FORMATS[fmt])
        v = values["vertex"]
        if vertex.count == 0 or face.count == 0:
            self.fail("the mesh has no vertices or no faces")
        positions = self.finite(np.stack([v[a] for a in "xyz"], 1), "position", vertex)
        normals = None
        if all(a in v for a in ("nx", "ny", "nz")):
            normals = self.finite(np.stack([v[a] for a in ("nx", "ny", "nz")], 1), "normal",
                                  vertex)
            length = np.linalg.norm(normals, axis=1)
            if np.any(length == 0):
                self.fail(f"vertex {int(np.flatnonzero(length == 0)[0])} has a zero-length "
                          f"normal", vertex.line)
            normals = normals / length[:, None]
        uv = None
        for a, b in UV_NAMES:
            if a in v and b in v:
                uv = self.finite(np.stack([v[a], v[b]], 1), "texture coordinate", vertex)
                break
        faces, of_face = self.triangles(values["face"], index_name, len(positions), face)
        attributes = _attributes("vertex", v, VERTEX_PROPERTIES)
        for name, a in _attributes("face", values["face"], (index_name,)).items():
            attributes[name] = a[of_face]          # each triangle of a polygon has its values
        for name, a in attributes.items():
            self.finite(a, f"'{name}' value", vertex if name.startswith("vertex") else face,
                        what_row=name.split("_")[0])
        return MeshData(vertices=positions, faces=faces, normals=normals, uv=uv,
                        attributes=attributes)

    def finite(self, a, what: str, el: _Element, what_row: str = "vertex") -> np.ndarray:
        a = np.asarray(a, np.float64)
        bad = ~np.isfinite(a).all(axis=1)
        if bad.any():
            self.fail(f"{what_row} {int(np.flatnonzero(bad)[0])} has a non-finite {what}; NaN "
                      f"and infinity are not allowed", el.line)
        return a

    def triangles(self, f: dict, index_name: str, n_vertices: int, el: _Element):
        """(T, 3) int64 corner indices, each polygon as the fan (c0, ci, ci+1), and the face
        of each triangle."""
        idx = np.asarray(f[index_name])
        counts = f.get(index_name + "#")
        if counts is None:
            counts = np.full(len(idx), idx.shape[1] if idx.ndim == 2 else 0)
        if idx.ndim != 2 or counts.min() < 3:
            k = int(np.argmin(counts)) if len(counts) else 0
            self.fail(f"face {k} has {int(counts[k]) if len(counts) else 0} corners; a face "
                      f"needs at least 3", el.line)
        if idx.dtype.kind == "f":
            whole = np.isfinite(idx) & (idx == np.floor(idx)) & (np.abs(idx) < 2.0**62)
            if not whole.all():
                k = int(np.flatnonzero(~whole.all(axis=1))[0])
                self.fail(f"face {k} has a vertex index that is not an integer", el.line)
        idx = idx.astype(np.int64)
        corner = np.arange(idx.shape[1])[None, :] < counts[:, None]
        bad = corner & ((idx < 0) | (idx >= n_vertices))
        if bad.any():
            k = int(np.flatnonzero(bad.any(axis=1))[0])
            value = int(idx[k][bad[k]][0])
            self.fail(f"face {k} refers to vertex {value}; the file has {n_vertices} vertices "
                      f"(indices 0 to {n_vertices - 1})", el.line)
        if idx.shape[1] == 3:
            return idx, np.arange(len(idx))
        ntri = counts - 2
        face = np.repeat(np.arange(len(idx)), ntri)
        i = np.arange(int(ntri.sum())) - np.repeat(np.cumsum(ntri) - ntri, ntri) + 1
        return np.stack((idx[face, 0], idx[face, i], idx[face, i + 1]), axis=1), face


#: the vertex properties that are the mesh itself (not attributes)
VERTEX_PROPERTIES = ("x", "y", "z", "nx", "ny", "nz", *(n for pair in UV_NAMES for n in pair))
#: single-channel properties that Mitsuba groups into a colour
COLOR_NAMES = (("r", "g", "b"), ("red", "green", "blue"))


def _attributes(element: str, values: dict, skip) -> dict[str, np.ndarray]:
    """Mitsuba's mesh attributes of an element: the properties NAME_0, NAME_1, ... (one or
    three of them) become the attribute ELEMENT_NAME, (n, channels) float32, and r g b (or
    red green blue) ELEMENT_color, both as written (Mitsuba does not rescale integers);
    other properties are not kept (Mitsuba ignores them too)."""
    groups: dict[str, list] = {}
    for rgb in COLOR_NAMES:
        if all(c in values for c in rgb):
            groups["color"] = [values[c] for c in rgb]
            break
    names = [n for n in values if not n.endswith("#") and n not in skip]
    for name in names:
        head, _, index = name.rpartition("_")
        if head and index == "0":
            channels = []
            while f"{head}_{len(channels)}" in values:
                channels.append(values[f"{head}_{len(channels)}"])
            if len(channels) in (1, 3):
                groups.setdefault(head, channels)
    return {f"{element}_{name}": np.stack([np.asarray(c, np.float64) for c in channels],
                                          axis=1).astype(np.float32)
            for name, channels in groups.items()
            if all(np.ndim(c) == 1 for c in channels)}


def _columns(cols: dict[str, list]) -> dict:
    """Record-by-record values -> arrays: scalars (n,); lists (n, longest) padded with −1,
    their lengths under NAME + '#'."""
    out = {}
    for name, col in cols.items():
        if not col or not isinstance(col[0], tuple):
            out[name] = np.asarray(col, np.float64)
            continue
        lengths = np.array([len(c) for c in col])
        padded = np.full((len(col), max(lengths.max(), 1)), -1.0)
        for r, c in enumerate(col):
            padded[r, :len(c)] = c
        out[name], out[name + "#"] = padded, lengths
    return out


def read_ply(path: str | os.PathLike, source: Source | None = None) -> MeshData:
    """Read a PLY file into a MeshData (object space). `source` is the scene element that
    references the file: errors about the file as a whole point at it."""
    path = os.fspath(path)
    return _Reader(path, source, read_mesh_file(path, source, "PLY")).build()
