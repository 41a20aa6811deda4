"""What the mesh readers (obj.py, ply.py, serialized.py) share: reading the file a <shape>
names, and their errors.

Problems with the file as a whole (missing, a directory, too large, unreadable, binary where
text is expected) point at the <shape> that names it; problems inside the file name the mesh
file (and its line where it has lines) and mention the <shape> (`MeshReader.fail`).
"""
from __future__ import annotations

import os

from .description import Source
from ..errors import SceneError

#: a mesh file larger than this is refused before it is read
MAX_FILE_BYTES = 512 << 20


def read_mesh_file(path: str, source: Source | None, kind: str, text: bool = False) -> bytes:
    """The bytes of the `kind` ('OBJ', 'PLY', ...) file at `path`, at most MAX_FILE_BYTES;
    `text`: the format is text, so NUL bytes mean it is not that format."""
    where = {} if source is None else dict(file=source.file, line=source.line,
                                            element=source.element)
    if not os.path.exists(path):
        raise SceneError(f"{kind} file '{path}' not found", **where)
    if os.path.isdir(path):
        raise SceneError(f"{kind} file '{path}' is a directory, not a file", **where)
    try:
        size = os.path.getsize(path)
        if size > MAX_FILE_BYTES:
            raise SceneError(f"{kind} file '{path}' is {size / 2**20:.0f} MiB; meshes are "
                             f"limited to {MAX_FILE_BYTES // 2**20} MiB", **where)
        with open(path, "rb") as fh:
            data = fh.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        raise SceneError(f"cannot read {kind} file '{path}': {e.strerror or e}",
                         **where) from None
    if text and b"\0" in data:
        raise SceneError(f"{kind} file '{path}' is binary (it contains NUL bytes), not a "
                         f"{kind} text", **where)
    return data


class MeshReader:
    """The errors of one mesh file: `fail` names the file, the line if given, and the
    <shape> that references it."""

    def __init__(self, path: str, source: Source | None):
        self.path, self.source = path, source

    def fail(self, message: str, line: int | None = None):
        if self.source is not None:
            message += f" (mesh of the <shape> at {self.source.file}:{self.source.line})"
        raise SceneError(message, file=self.path, line=line)
