"""Wavefront OBJ reader: positions, normals, texture coordinates and (fan-triangulated) faces.

Supported statements: `v x y z [w | r g b]`, `vt u v [w]`, `vn x y z`, `f` with corners `i`,
`i/j`, `i//k` or `i/j/k` (1-based; negative indices count back from the last element defined
so far). Groups, objects, smoothing groups, materials, lines and points are read over and
ignored. Anything else is an error, as are out-of-range or zero indices, non-finite
coordinates, malformed numbers and a file without faces.

Like Mitsuba's OBJ loader, a mesh vertex is created per distinct (position, texture
coordinate, normal) index triple, in order of first use, and polygons become the triangle fan
(c0, ci, ci+1). Vertex normals (texture coordinates) are kept only if every face corner names
one; otherwise `normals` (`uv`) is None and the compiler computes smooth normals (or uses face
normals), as Mitsuba does. The (u, v) are as written: the loader applies Mitsuba's
flip_tex_coords (v' = 1 − v) when the scene asks for it, which it does by default.

Speed: the file is tokenized once (bytes.split) and every line is classified with numpy
from its first bytes, so no Python code runs per line except for rare statements (`o`, `g`,
`usemtl`, ...). Numbers are converted with map(float/int) over gathered token arrays. A
million-triangle file loads in a few seconds. Errors are located afterwards by a slow scan
over the offending statement kind only.
"""
from __future__ import annotations

import os
import re

import numpy as np

from .description import MeshData, Source
from .meshfile import MeshReader, read_mesh_file
from ..errors import SceneError

# Statements we read over (texture coordinates, grouping, materials, free-form geometry).
_IGNORED = frozenset("""vp o g s usemtl mtllib l p cstype deg bmat step curv curv2 surf
    parm trim hole scrv sp end con mg bevel c_interp d_interp lod maplib usemap shadow_obj
    trace_obj ctech stech""".split())

_SPACE = np.zeros(256, dtype=bool)
_SPACE[[9, 10, 11, 12, 32]] = True          # what bytes.split() splits on (\r is removed)
_LEADING_BLANKS = re.compile(rb"^[ \t]+", re.M)


def _show(token: bytes) -> str:
    return token[:40].decode("utf-8", errors="replace")


class _Reader(MeshReader):
    """One OBJ file: tokens, per-line token ranges and statement kinds."""

    def __init__(self, path: str, source: Source | None, data: bytes):
        super().__init__(path, source)
        data = data.replace(b"\r\n", b"\n").replace(b"\r", b"\n")
        if data[:1] in (b" ", b"\t") or b"\n " in data or b"\n\t" in data:   # indented lines
            data = _LEADING_BLANKS.sub(b"", data)
        if not data.endswith(b"\n"):
            data += b"\n"
        buf = np.frombuffer(data, dtype=np.uint8)
        ends = np.flatnonzero(buf == 10)                       # one '\n' per line
        self.starts = np.concatenate(([0], ends[:-1] + 1))
        space = _SPACE[buf]
        tok_pos = np.flatnonzero(~space & np.concatenate(([True], space[:-1])))
        tok_line = np.searchsorted(self.starts, tok_pos, side="right") - 1
        self.count = np.bincount(tok_line, minlength=self.starts.size)   # tokens per line
        self.first = np.cumsum(self.count) - self.count                   # first token index
        tokens = data.split()
        if len(tokens) != tok_pos.size:                        # cannot happen: same blanks
            raise SceneError("internal error while tokenizing the OBJ file", file=path)
        self.tokens = np.empty(len(tokens), dtype=object)
        self.tokens[:] = tokens
        self.tok_pos = tok_pos
        # float() and int() accept "1_000"; OBJ numbers may not contain '_'
        self.underscore = self.per_token(buf == ord("_")) > 0
        self.buf = np.concatenate((buf, np.zeros(3, dtype=np.uint8)))
        self.lines = data                                      # for rare statements

    def per_token(self, byte_mask: np.ndarray) -> np.ndarray:
        """How many of the marked bytes fall inside each token."""
        tok = np.searchsorted(self.tok_pos, np.flatnonzero(byte_mask), side="right") - 1
        return np.bincount(tok, minlength=self.tokens.size)

    # -- errors -------------------------------------------------------------------------
    def fail(self, message: str, line_index: int | None = None):
        super().fail(message, None if line_index is None else int(line_index) + 1)

    def line_text(self, i: int) -> bytes:
        start = self.starts[i]
        return self.lines[start:self.lines.index(b"\n", start)]

    # -- statement kinds ----------------------------------------------------------------
    def classify(self):
        """Line indices of v, vn and f statements; checks every other line."""
        b0, b1, b2 = (self.buf[self.starts + k] for k in range(3))
        sp1, sp2 = _SPACE[b1] & (b1 != 10), _SPACE[b2] & (b2 != 10)
        is_v = (b0 == ord("v")) & sp1
        is_vn = (b0 == ord("v")) & (b1 == ord("n")) & sp2
        is_vt = (b0 == ord("v")) & (b1 == ord("t")) & sp2
        is_f = (b0 == ord("f")) & sp1
        known = is_v | is_vn | is_vt | is_f | (b0 == ord("#")) | (self.count == 0)
        for i in np.flatnonzero(~known):                 # o, g, s, usemtl, ... or junk
            kw = self.line_text(i).split(None, 1)[0]
            name = _show(kw)
            if name in ("v", "vt", "vn", "f"):
                self.fail(f"'{name}' statement without any numbers", i)
            if name not in _IGNORED:
                self.fail(f"unknown OBJ statement '{name}' (supported: v, vt, vn, f; ignored: "
                          f"o, g, s, usemtl, mtllib, l, comments)", i)
        return (np.flatnonzero(is_v), np.flatnonzero(is_vt), np.flatnonzero(is_vn),
                np.flatnonzero(is_f))

    def arguments(self, lines: np.ndarray, take: np.ndarray | int) -> np.ndarray:
        """Token indices of the first `take` arguments (after the keyword) of each line,
        flattened in order; `take` may differ per line."""
        take = np.broadcast_to(np.asarray(take, dtype=np.int64), lines.shape)
        offs = np.cumsum(take) - take
        within = np.arange(int(take.sum())) - np.repeat(offs, take)
        return np.repeat(self.first[lines] + 1, take) + within

    # -- numbers ------------------------------------------------------------------------
    def floats(self, lines: np.ndarray, what: str, k: int = 3) -> np.ndarray:
        """(N, k) float64 from the first k numbers of each line (like Mitsuba, extra
        numbers such as a w coordinate or a vertex colour are ignored); all finite."""
        nargs = self.count[lines] - 1
        bad = np.flatnonzero(nargs < k)
        if bad.size:
            self.fail(f"'{what}' needs {k} numbers, got {nargs[bad[0]]}", lines[bad[0]])
        idx = self.arguments(lines, k)
        toks = self.tokens[idx]
        try:
            if self.underscore[idx].any():
                raise ValueError
            arr = np.fromiter(map(float, toks), dtype=np.float64, count=toks.size)
        except ValueError:
            for j, tok in enumerate(toks):
                if not _is_float(tok):
                    self.fail(f"malformed number '{_show(tok)}' in '{what}' statement",
                              lines[j // k])
            raise
        arr = arr.reshape(-1, k)
        finite = np.isfinite(arr).all(axis=1)
        if not finite.all():
            j = int(np.flatnonzero(~finite)[0])
            self.fail(f"'{what}' has a non-finite coordinate "
                      f"({' '.join(map(_show, toks[k * j:k * j + k]))}); NaN and infinity are "
                      f"not allowed", lines[j])
        return arr

    def ints(self, fields, corner_line, what: str, suspect: bool) -> np.ndarray:
        """Index strings -> int64; names the line of the first malformed one. `suspect`:
        some field contains '_', which int() would accept."""
        try:
            if suspect:
                raise ValueError
            return np.fromiter(map(int, fields), dtype=np.int64, count=len(fields))
        except ValueError:
            for k, tok in enumerate(fields):
                if not re.fullmatch(rb"[+-]?\d+", tok):
                    shown = _show(tok) if tok else "(empty)"
                    self.fail(f"malformed {what} index '{shown}' in face", corner_line(k))
            # all plain integers: the '_' that made them suspect is in another field
            return np.fromiter(map(int, fields), dtype=np.int64, count=len(fields))

    # -- faces --------------------------------------------------------------------------
    def corners(self, f_lines: np.ndarray):
        """Per face corner the position index, the texture coordinate and normal indices
        (-1: none) and whether every corner has one of each; plus the number of corners of
        each face."""
        counts = self.count[f_lines] - 1
        if counts.min() < 3:
            k = int(np.argmin(counts))
            self.fail(f"a face needs at least 3 corners, got {counts[k]}", f_lines[k])
        tok_idx = self.arguments(f_lines, counts)
        corner_face = np.repeat(np.arange(f_lines.size), counts)

        def corner_line(c: int) -> int:
            return f_lines[corner_face[c]]

        slashes = self.per_token(self.buf[:-3] == ord("/"))[tok_idx]
        suspect = bool(self.underscore[tok_idx].any())
        toks = self.tokens[tok_idx]
        if slashes.max() > 2:
            c = int(np.argmax(slashes))
            self.fail(f"malformed face corner '{_show(toks[c])}' (expected i, i/j, i//k or "
                      f"i/j/k)", corner_line(c))
        if slashes.min() == slashes.max():           # the usual case: one layout throughout
            width = int(slashes[0]) + 1
            fields = b"/".join(toks).split(b"/")
            columns = [fields[j::width] for j in range(width)] + [None] * (3 - width)
        else:                                         # mixed layouts: pad to i/j/k
            fields = b"/".join(t + b"//"[:2 - s] for t, s in zip(toks, slashes)).split(b"/")
            columns = [fields[0::3], fields[1::3], fields[2::3]]
        v_col, t_col, n_col = columns

        nv_before = np.repeat(np.cumsum(self.is_kind("v"))[f_lines], counts)
        v_idx = self.resolve(self.ints(v_col, corner_line, "vertex", suspect), nv_before,
                             corner_line, "vertex")
        t_idx = np.full(tok_idx.size, -1, dtype=np.int64)
        has_t = np.zeros(tok_idx.size, dtype=bool)
        if t_col is not None:
            has_t = np.fromiter(map(len, t_col), np.int64, len(t_col)) > 0
            given = np.flatnonzero(has_t)
            if given.size:
                raw = self.ints([t_col[k] for k in given], lambda k: corner_line(given[k]),
                                "texture", suspect)
                nt_before = np.repeat(np.cumsum(self.is_kind("vt"))[f_lines], counts)[given]
                t_idx[given] = self.resolve(raw, nt_before, lambda k: corner_line(given[k]),
                                            "texture coordinate")
        n_idx = np.full(tok_idx.size, -1, dtype=np.int64)
        has_n = np.zeros(tok_idx.size, dtype=bool)
        if n_col is not None:
            has_n = np.fromiter(map(len, n_col), dtype=np.int64, count=len(n_col)) > 0
            given = np.flatnonzero(has_n)
            if given.size:
                def given_line(k: int) -> int:
                    return corner_line(given[k])
                fields = n_col if given.size == len(n_col) else [n_col[k] for k in given]
                raw = self.ints(fields, given_line, "normal", suspect)
                nn_before = np.repeat(np.cumsum(self.is_kind("vn"))[f_lines], counts)[given]
                n_idx[given] = self.resolve(raw, nn_before, given_line, "normal")
        return v_idx, t_idx, n_idx, bool(has_t.all()), bool(has_n.all()), counts

    def is_kind(self, kind: str) -> np.ndarray:
        mask = np.zeros(self.starts.size, dtype=bool)
        mask[self.kinds[kind]] = True
        return mask

    def resolve(self, raw: np.ndarray, defined: np.ndarray, corner_line, what: str):
        """1-based / negative OBJ indices -> 0-based, checked against the number of elements
        defined before the face line (Mitsuba also rejects references to later ones)."""
        idx = np.where(raw > 0, raw - 1, defined + raw)
        bad = (raw == 0) | (idx < 0) | (idx >= defined)
        if bad.any():
            c = int(np.flatnonzero(bad)[0])
            if raw[c] == 0:
                self.fail(f"{what} index 0 is invalid (OBJ indices start at 1; negative ones "
                          f"count back from the last {what})", corner_line(c))
            plural = "" if defined[c] == 1 else ("es" if what == "vertex" else "s")
            noun = "vertic" + plural if what == "vertex" and plural else what + plural
            self.fail(f"{what} index {raw[c]} is out of range: {defined[c]} {noun} "
                      f"defined before this line", corner_line(c))
        return idx

    # -- assembly -----------------------------------------------------------------------
    def build(self) -> MeshData:
        v_lines, t_lines, n_lines, f_lines = self.classify()
        self.kinds = {"v": v_lines, "vt": t_lines, "vn": n_lines}
        if f_lines.size == 0:
            self.fail("OBJ file contains no faces ('f' statements)")
        positions = self.floats(v_lines, "v")
        texcoords = self.floats(t_lines, "vt", 2) if t_lines.size else None
        normals = self.floats(n_lines, "vn") if n_lines.size else None
        v_idx, t_idx, n_idx, all_uv, all_normals, counts = self.corners(f_lines)
        key = v_idx
        if all_normals:
            key = key * (len(normals) + 1) + n_idx
        if all_uv:      # renumber the pairs densely first, so that the key cannot overflow
            key = np.unique(key, return_inverse=True)[1].reshape(-1) * (len(texcoords) + 1) + t_idx
        # One mesh vertex per distinct key, numbered in order of first use (like Mitsuba).
        _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
        order = np.argsort(first, kind="stable")
        rank = np.empty_like(order)
        rank[order] = np.arange(order.size)
        corner_vertex = rank[inverse.reshape(-1)]
        first_corner = first[order]
        vertices = positions[v_idx[first_corner]]
        vertex_normals = None
        if all_normals:
            used = n_idx[first_corner]
            vertex_normals = normals[used]
            length = np.linalg.norm(vertex_normals, axis=1)
            if np.any(length == 0.0):
                k = int(used[np.flatnonzero(length == 0.0)[0]])
                self.fail("'vn' is a zero-length normal", n_lines[k])
            vertex_normals = vertex_normals / length[:, None]
        starts = np.cumsum(counts) - counts
        faces = corner_vertex[_fan(counts, starts)]
        return MeshData(vertices=vertices, faces=faces.astype(np.int64, copy=False),
                        normals=vertex_normals,
                        uv=texcoords[t_idx[first_corner]] if all_uv else None)


def _is_float(tok: bytes) -> bool:
    if b"_" in tok:
        return False
    try:
        float(tok)
    except ValueError:
        return False
    return True


def _fan(counts: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """Corner indices (T, 3) of the fan triangulation (c0, ck, ck+1) of every polygon."""
    ntri = counts - 2
    base = np.repeat(starts, ntri)
    k = np.arange(int(ntri.sum())) - np.repeat(np.cumsum(ntri) - ntri, ntri) + 1
    return np.stack([base, base + k, base + k + 1], axis=1)


def read_obj(path: str | os.PathLike, source: Source | None = None) -> MeshData:
    """Read a Wavefront OBJ file into a MeshData (object space). `source` is the scene
    element that references the file: errors about the file as a whole (missing,
    unreadable) point at it; errors inside the file point at the OBJ line and mention it."""
    path = os.fspath(path)
    reader = _Reader(path, source, read_mesh_file(path, source, "OBJ", text=True))
    return reader.build()
