"""The XML reader: a scene file becomes a small tree of `Node`s that remember their line.

The file is read size-capped and must be UTF-8; DOCTYPE and entity declarations are refused
(Mitsuba scenes never need them, and that also rules out entity-expansion bombs). expat
builds the tree. Every problem is a SceneError naming the file and the line (`fail`).
`read_include` reads the file an <include> names (the loader splices it in place), under the
same caps and a few more for the whole scene: at most MAX_INCLUDE_DEPTH files deep, no file
including itself, MAX_INCLUDED_FILES files and MAX_FILE_BYTES in all, MAX_DEPTH levels of
elements counted through the includes.
The value parsers (`parse_float`, `parse_int`, `parse_bool`, `parse_floats`) and the
attribute checks of one element (`check_attrs`, `no_children`) work on these nodes.
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from typing import NoReturn
from xml.parsers import expat

from ..errors import SceneError

MAX_FILE_BYTES = 64 * 1024 * 1024       # a scene file larger than this is not a scene
MAX_DEPTH = 32                          # element nesting; real scenes use < 8
MAX_INT = 2**63 - 1
MAX_INCLUDE_DEPTH = 16                  # files including files (Mitsuba stops at about 16)
MAX_INCLUDED_FILES = 1024               # in all, counting a file included twice twice


@dataclass
class Node:
    tag: str
    attrs: dict[str, str]
    line: int
    file: str
    children: list["Node"] = field(default_factory=list)


def fail(node: Node, message: str) -> NoReturn:
    raise SceneError(message, node.file, node.line, node.tag)


def read_scene_bytes(path: str) -> bytes:
    if not os.path.exists(path):
        raise SceneError("scene file not found", path)
    if os.path.isdir(path):
        raise SceneError("is a directory, not a scene file", path)
    try:
        size = os.path.getsize(path)
        if size > MAX_FILE_BYTES:
            raise SceneError(f"file is {size / 2**20:.0f} MiB; scene files are limited to "
                             f"{MAX_FILE_BYTES // 2**20} MiB (put meshes in OBJ files)", path)
        with open(path, "rb") as fh:
            data = fh.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        raise SceneError(f"cannot read the file: {e.strerror or e}", path) from None
    if not data.strip():
        raise SceneError("file is empty; expected a Mitsuba 3 <scene version=\"3.0.0\">", path)
    if b"\0" in data:
        line = data.count(b"\n", 0, data.index(b"\0")) + 1
        raise SceneError("file is binary (it contains NUL bytes), not XML text "
                         "(UTF-16 files are not supported either)", path, line)
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise SceneError(f"file is not UTF-8 text (invalid byte 0x{data[e.start]:02x}); scene "
                         f"files must be UTF-8 encoded", path, line) from None
    return data


class TreeBuilder:
    """expat callbacks -> Node tree. DOCTYPE and entity declarations are refused outright
    (Mitsuba scenes never need them, and entity expansion is a denial-of-service vector)."""

    def __init__(self, file: str, any_root: bool = False):
        self.file = file
        self.any_root = any_root            # an included file may hold one plugin element
        self.stack: list[Node] = []
        self.root: Node | None = None
        # the bytes were checked to be UTF-8; this also overrides any encoding="..." declared
        p = self.parser = expat.ParserCreate(encoding="utf-8")
        p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
        p.StartElementHandler = self.start
        p.EndElementHandler = self.end
        p.CharacterDataHandler = self.text
        p.StartDoctypeDeclHandler = self.doctype
        p.EntityDeclHandler = self.entity

    def error(self, message: str):
        raise SceneError(message, self.file, self.parser.CurrentLineNumber)

    def start(self, tag: str, attrs: dict[str, str]):
        if len(self.stack) >= MAX_DEPTH:
            self.error(f"elements are nested more than {MAX_DEPTH} levels deep")
        node = Node(tag, dict(attrs), self.parser.CurrentLineNumber, self.file)
        if self.stack:
            self.stack[-1].children.append(node)
        elif tag != "scene" and not self.any_root:
            self.error(f"the root element is <{tag}>, expected <scene version=\"3.0.0\"> "
                       f"(is this a Mitsuba 3 scene file?)")
        else:
            self.root = node
        self.stack.append(node)

    def end(self, tag: str):
        self.stack.pop()

    def text(self, data: str):
        if data.strip():
            where = f"inside <{self.stack[-1].tag}>" if self.stack else "outside the elements"
            self.error(f"unexpected text '{data.strip()[:40]}' {where}; Mitsuba scenes put "
                       f"every value in an attribute")

    def doctype(self, name, *args):
        self.error(f"DOCTYPE declarations are not allowed in scene files (<!DOCTYPE {name}>): "
                   f"entity definitions are refused for safety")

    def entity(self, name, *args):
        self.error(f"entity declarations are not allowed in scene files (entity '{name}')")

    def parse(self, data: bytes) -> Node:
        try:
            self.parser.Parse(data, True)
        except expat.ExpatError as e:
            raise SceneError(f"malformed XML: {expat.ErrorString(e.code)} (column "
                             f"{e.offset + 1})", self.file, e.lineno) from None
        assert self.root is not None
        return self.root


def parse_xml(path: str) -> Node:
    """The element tree of the scene file at `path`."""
    return TreeBuilder(path).parse(read_scene_bytes(path))


@dataclass
class Includes:
    """What the includes of one scene have read so far (their caps are for the scene)."""
    files: int = 0
    bytes: int = 0


def tree_depth(node: Node) -> int:
    """The levels of elements of a subtree (1 for an element without children)."""
    depth, level = 0, [node]
    while level:
        depth += 1
        level = [c for n in level for c in n.children]
    return depth


def read_include(node: Node, path: str, chain: tuple[str, ...], at_depth: int,
                 seen: Includes) -> Node:
    """The root of the file that <include> `node` names (its `path` resolved), read after
    the files in `chain` (the main file first) included one another, `node` being at
    element depth `at_depth`. The root is a <scene version=...> whose children the loader
    splices in place of the include, or one plugin element with a version (as Mitsuba 3)."""
    if not os.path.isfile(path):
        what = "is a directory, not a scene file" if os.path.isdir(path) else "not found"
        fail(node, f"included file '{node.attrs['filename']}' {what} (looked for {path})")
    real = os.path.realpath(path)
    if real in (os.path.realpath(f) for f in chain):
        cycle = " -> ".join(os.path.basename(f) for f in (*chain, path))
        fail(node, f"include cycle: {cycle} (a file may not include itself)")
    if len(chain) > MAX_INCLUDE_DEPTH:
        fail(node, f"includes are nested more than {MAX_INCLUDE_DEPTH} files deep")
    seen.files += 1
    if seen.files > MAX_INCLUDED_FILES:
        fail(node, f"the scene includes more than {MAX_INCLUDED_FILES} files in all")
    size = os.path.getsize(path)
    seen.bytes += size
    if seen.bytes > MAX_FILE_BYTES:
        fail(node, f"the scene and its included files exceed {MAX_FILE_BYTES // 2**20} MiB in "
                   f"all (put meshes in OBJ or PLY files)")
    root = TreeBuilder(path, any_root=True).parse(read_scene_bytes(path))
    if at_depth - 1 + tree_depth(root) - (root.tag == "scene") > MAX_DEPTH:
        fail(node, f"elements are nested more than {MAX_DEPTH} levels deep through this "
                   f"include")
    if "version" not in root.attrs:
        fail(root, f"the root element <{root.tag}> of an included file needs a version "
                   f"attribute, e.g. version=\"3.0.0\"")
    return root


# ====================================================================== values ==

_FLOAT_RE = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_NONFINITE_RE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_INT_RE = re.compile(r"[+-]?\d+")
_SPLIT_RE = re.compile(r"[,\s]+")


def parse_float(text: str, node: Node, what: str = "value") -> float:
    t = text.strip()
    if _FLOAT_RE.fullmatch(t):
        v = float(t)
        if math.isfinite(v):
            return v
        fail(node, f"{what} '{text}' is too large to be a finite number")
    if _NONFINITE_RE.fullmatch(t):
        fail(node, f"{what} '{text}' is not a finite number (NaN and infinity are not allowed)")
    fail(node, f"{what} '{text}' is not a number")


def parse_int(text: str, node: Node, what: str = "value") -> int:
    t = text.strip()
    if _INT_RE.fullmatch(t):
        v = int(t)
        if abs(v) <= MAX_INT:
            return v
        fail(node, f"{what} '{text}' is out of range")
    if _FLOAT_RE.fullmatch(t) or _NONFINITE_RE.fullmatch(t):
        fail(node, f"{what} '{text}' is not an integer")
    fail(node, f"{what} '{text}' is not a number")


def parse_bool(text: str, node: Node) -> bool:
    t = text.strip().lower()                # Mitsuba lower-cases boolean values
    if t in ("true", "false"):
        return t == "true"
    fail(node, f"boolean value '{text}' must be \"true\" or \"false\"")


def tokenize(text: str) -> list[str]:
    """Mitsuba's tokenize(): the numbers of a list separated by commas and/or blanks."""
    return [t for t in _SPLIT_RE.split(text.strip()) if t]


def parse_floats(text: str, node: Node, counts: tuple[int, ...], what: str) -> list[float]:
    tokens = tokenize(text)
    if len(tokens) not in counts:
        need = " or ".join(map(str, counts))
        fail(node, f"{what} needs {need} numbers, got {len(tokens)} ('{text}')")
    return [parse_float(t, node, what) for t in tokens]


# =========================================================== attributes of an element ==

def check_attrs(node: Node, allowed: set[str], required: set[str] = frozenset()):
    for name in node.attrs:
        if name not in allowed:
            fail(node, f"unexpected attribute '{name}' (<{node.tag}> accepts: "
                       f"{', '.join(sorted(allowed))})")
    for name in sorted(required):
        if name not in node.attrs:
            fail(node, f"missing attribute '{name}'")


def no_children(node: Node):
    if node.children:
        fail(node.children[0], f"<{node.tag}> cannot contain other elements")
