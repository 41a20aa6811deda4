"""A scene file as Mitsuba 3's parser reads it, before any plugin is built: `$name`
substitution from the `<default>`s and the caller's values, `<path>` search folders,
`<include>` (the included file's elements spliced in place), the ids of the whole file,
`<alias>`, and the references (`<ref>`) that build a top-level object where it is first named.

A file named in the scene (a mesh, a texture, an include) is looked for as Mitsuba's file
resolver does: in the `<path>` folders of the file that names it (the last declared first),
then beside that file; PathLab then also tries the folders of the files that include it.

SceneDocument is the loader's part that holds this state (loader.py's _Loader is one).
"""
from __future__ import annotations

import os
import re
from typing import Any

from .description import Source
from .plugins import specs_of
from .specs import MEDIA_TAGS, OBJECT_TAGS
from .xml import Includes, Node, check_attrs, fail, no_children, read_include


class SceneDocument:
    """The file as a whole: its ids and what is built of them, the references being built
    (cycles), aliases, search folders, includes, defaults and the warnings."""

    def __init__(self, path: str, confine: str | None = None):
        self.file = path
        #: a folder that every file the scene names must lie in (a scene a page sent), or None
        self.confine = os.path.realpath(confine) if confine is not None else None
        self.objects: dict[str, tuple[str, Node, Any]] = {}   # id -> (category, node, obj)
        self.declared: dict[str, Node] = {}                   # every id in the file
        self.owner: dict[str, Node] = {}          # an id -> the top-level element holding it
        self.pending: dict[str, Node] = {}        # top-level objects built on first <ref>
        self.building: list[str] = []             # the ids being built (cycles)
        self.aliases: dict[str, str] = {}         # <alias id= as=>: as -> id
        self.attached: dict[str, Node] = {}       # an area emitter's id -> the shape's <ref>
        self.paths: dict[str, list[str]] = {}     # a file -> its <path> folders, last first
        self.warnings: list[str] = []
        self.includes = Includes()
        self.included_by: dict[str, str] = {}     # an included file -> the file including it
        self.default_nodes: dict[str, Node] = {}  # the <default> that set each parameter
        self.used: set[str] = set()               # the parameters substituted somewhere

    def source(self, node: Node) -> Source:
        return Source(node.file, node.line, node.tag)

    def warn(self, node: Node, message: str):
        self.warnings.append(f"{self.source(node)}: {message}")

    def search_folders(self, file: str) -> list[str]:
        """Where a relative file name in `file` is looked for, in order: the <path> folders
        of that file (the last declared first, as Mitsuba prepends them), its own folder,
        then those of the files that include it."""
        folders = []
        while file is not None:
            folders += self.paths.get(file, [])
            folders.append(os.path.dirname(os.path.abspath(file)))
            file = self.included_by.get(file)
        return folders

    def resolve(self, node: Node, name: str) -> str:
        """A file named in the scene: the first of search_folders that holds it (absolute
        names stay absolute); if none does, the name beside the naming file."""
        if os.path.isabs(name):
            return self.confined(node, name)
        candidates = [os.path.join(folder, name) for folder in self.search_folders(node.file)]
        return self.confined(node, next((c for c in candidates if os.path.exists(c)),
                                        os.path.join(os.path.dirname(os.path.abspath(node.file)), name)))

    def confined(self, node: Node, path: str) -> str:
        """`path`, if the scene may read it: anywhere, or inside the folder it is confined to
        (links followed)."""
        if self.confine is not None:
            real = os.path.realpath(path)
            if os.path.commonpath([real, self.confine]) != self.confine:
                fail(node, "names a file outside the scene's own folder; a scene opened from "
                           "a page may only read the files sent with it")
        return path

    def read_path(self, node: Node, top: bool):
        """<path value="folder"/>: one more search folder for the files named in this file
        (Mitsuba: a direct child of the root, resolved like any file name, must exist)."""
        check_attrs(node, {"value"}, {"value"})
        no_children(node)
        if not top:
            fail(node, "<path> may only appear directly inside the <scene> of a file")
        value = node.attrs["value"]
        if not value.strip():
            fail(node, "<path value> is empty")
        folder = self.resolve(node, value)
        if not os.path.isdir(folder):
            fail(node, f"<path>: folder '{value}' not found (looked in "
                       f"{', '.join(self.search_folders(node.file))})")
        self.paths.setdefault(node.file, []).insert(0, os.path.abspath(folder))

    @staticmethod
    def check_version(root: Node):
        text = root.attrs["version"]
        parts = [p for p in re.split(r"[ .]", text) if p]     # Mitsuba: "major.minor.patch"
        if len(parts) != 3 or not all(p.isdigit() for p in parts):
            fail(root, f"version '{text}' must be three period-separated numbers, e.g. "
                       f"\"3.0.0\"")
        if int(parts[0]) not in (2, 3):
            fail(root, f"scene version {text} is not supported: PathLab reads Mitsuba 3 "
                       f"(and 2) scenes; older files use camelCase parameter names")

    def expand(self, parent: Node, params: dict[str, str], overrides: dict[str, str],
               chain: tuple[str, ...], depth: int, top: bool):
        """Walk `parent`'s subtree in document order: substitute `$name` in every attribute,
        read the scene's <default>s (`top`: parent is the scene), and replace every
        <include> by the included file's elements, expanded in turn (`chain`: the files
        including it, the main one first; `depth`: parent's element depth)."""
        children = parent.children
        i = 0
        while i < len(children):
            child = children[i]
            _substitute(child, params, self.used)
            if child.tag == "include":
                root = self.read_include(child, chain, depth + 1)
                holder = root if root.tag == "scene" else Node("scene", {}, root.line,
                                                               root.file, [root])
                self.expand(holder, params, overrides, (*chain, root.file), depth, top)
                children[i:i + 1] = holder.children
                i += len(holder.children)
                continue
            if child.tag == "path":
                self.read_path(child, top)
                del children[i]
                continue
            if child.tag == "default" and top:
                self.read_default(child, params, overrides)
            self.expand(child, params, overrides, chain, depth + 1, top=False)
            i += 1

    def read_include(self, node: Node, chain: tuple[str, ...], depth: int) -> Node:
        """The checked root of the file an <include filename=...> names."""
        check_attrs(node, {"filename", "name"}, {"filename"})
        no_children(node)
        name = node.attrs["filename"]
        if not name.strip():
            fail(node, "filename is empty")
        root = read_include(node, self.resolve(node, name), chain, depth, self.includes)
        if root.tag != "scene" and root.tag not in OBJECT_TAGS:
            fail(root, f"the root element of an included file is <{root.tag}>; expected "
                       f"<scene version=\"3.0.0\"> or one plugin element "
                       f"({', '.join(OBJECT_TAGS)})")
        self.check_version(root)
        if root.tag == "scene":
            check_attrs(root, {"version"})
        else:
            # a plugin element at the root (Mitsuba 3); the include's name is its name
            del root.attrs["version"]
            if "name" in node.attrs:
                root.attrs["name"] = node.attrs["name"]
        self.included_by.setdefault(root.file, node.file)
        return root

    def read_default(self, node: Node, params: dict[str, str], overrides: dict[str, str]):
        check_attrs(node, {"name", "value"}, {"name", "value"})
        no_children(node)
        name = node.attrs["name"]
        if not name:
            fail(node, "<default> needs a non-empty name")
        first = self.default_nodes.get(name)
        if first is not None and first.file == node.file:
            fail(node, f"<default name=\"{name}\"> is given twice (first at line {first.line})")
        # the caller's values win, like mitsuba -D; so does the first <default> of a name,
        # as in Mitsuba, when an included file declares it again
        if first is None and name not in overrides:
            params[name] = node.attrs["value"]
        self.default_nodes.setdefault(name, node)

    def collect_ids(self, root: Node):
        """Where every id is defined and which top-level element holds it (a <ref> may name
        an object defined anywhere in the scene, before or after it); duplicates fail."""
        for top in root.children:
            stack = [top]
            while stack:
                node = stack.pop()
                ident = node.attrs.get("id")
                if ident is not None and node.tag not in ("ref", "alias"):
                    if not ident or ident.startswith("_"):
                        fail(node, f"invalid id '{ident}': ids must be non-empty and may not "
                                   f"start with '_' (reserved by Mitsuba)")
                    first = self.declared.get(ident)
                    if first is not None:            # (document order: first is earlier)
                        fail(node, f"duplicate id '{ident}' (first defined at "
                                   f"{place(first, node)})")
                    self.declared[ident] = node
                    self.owner[ident] = top
                stack.extend(reversed(node.children))

    def read_alias(self, node: Node):
        """<alias id="a" as="b"/>: `b` names the object `a` (Mitsuba 3)."""
        check_attrs(node, {"id", "as"}, {"id", "as"})
        no_children(node)
        source, target = node.attrs["id"], node.attrs["as"]
        if target in self.declared or target in self.aliases:
            fail(node, f"alias '{target}' is already an id")
        if source not in self.declared and source not in self.aliases:
            fail(node, f"alias of unknown id '{source}'")
        self.aliases[target] = self.aliases.get(source, source)

    @staticmethod
    def on_demand(node: Node) -> bool:
        """A top-level object built only when a <ref> names it (an area emitter belongs to
        the shape that names it; other emitters, shapes and the sensor are the scene)."""
        if node.tag == "emitter":
            return "id" in node.attrs and node.attrs.get("type") == "area"
        return node.tag in ON_DEMAND and "id" in node.attrs

    def never_used(self, node: Node):
        """A top-level object that nothing names: a warning (an error for an area emitter,
        which only a shape can hold)."""
        kind = node.attrs.get("type", "")
        if node.tag == "emitter":
            fail(node, f"the area emitter '{node.attrs['id']}' is not used by any shape; an "
                       f"area emitter must be nested inside (or referenced by) the <shape> "
                       f"that emits")
        supported = node.tag in OBJECT_TAGS and kind in specs_of(node.tag)
        why = "" if supported else (f" (PathLab does not support {node.tag} type '{kind}' "
                                    f"either)" if kind else "")
        self.warn(node, f"<{node.tag} id=\"{node.attrs['id']}\"> is never used; it is not "
                        f"built{why}")

    def category_of(self, ident: str | None) -> str | None:
        """The tag of the object an id (or an alias) names, built or not."""
        ident = self.aliases.get(ident, ident)
        node = self.declared.get(ident)
        return None if node is None else node.tag

    def attach(self, ref: Node):
        """An area emitter named by a shape's <ref>: it belongs to that shape alone."""
        ident = self.aliases.get(ref.attrs["id"], ref.attrs["id"])
        first = self.attached.setdefault(ident, ref)
        if first is not ref:
            fail(ref, f"the area emitter '{ident}' already belongs to the shape at "
                      f"{place(first, ref)}; an area emitter emits from one shape only")

    def resolve_ref(self, node: Node, parent: str = "scene") -> tuple[str, Any]:
        """The object a <ref id=...> inside a `parent` plugin names: built now if it is a
        top-level object that nothing named before (or holds the id), wherever it stands."""
        check_attrs(node, {"id", "name"}, {"id"})
        no_children(node)
        ident = self.aliases.get(node.attrs["id"], node.attrs["id"])
        if ident not in self.objects:
            holder = self.owner.get(ident)
            top = holder.attrs.get("id") if holder is not None else None
            if top in self.building:
                cycle = " -> ".join((*self.building[self.building.index(top):], ident))
                fail(node, f"circular reference: {cycle}")
            if top in self.pending:
                self.building.append(top)
                self.build(self.pending.pop(top), parent if top == ident else "scene")
                self.building.pop()
        if ident in self.objects:
            category, _, obj = self.objects[ident]
            return category, obj
        if ident in self.declared:
            first = self.declared[ident]
            fail(node, f"'{ident}' is defined inside the <{self.owner[ident].tag}> at "
                       f"{place(self.owner[ident], node)}, which is read after this "
                       f"reference; define <{first.tag} id=\"{ident}\"> at the top level of "
                       f"the scene to refer to it from anywhere")
        known = ", ".join(sorted(self.declared)) or "none"
        fail(node, f"reference to unknown id '{ident}' (defined ids: {known})")


#: the top-level objects built when a <ref> first names them (see SceneDocument.on_demand)
ON_DEMAND = ("bsdf", "texture", "sampler", "film", "rfilter", *MEDIA_TAGS)


def place(first: Node, node: Node) -> str:
    """Where `first` is, as seen from `node`: its line, and its file if another one."""
    return f"line {first.line}" if first.file == node.file else f"{first.file}:{first.line}"


def _substitute(node: Node, params: dict[str, str], used: set[str]):
    """Replace `$name` in the element's attributes, longest names first, as Mitsuba's
    parser; `\\$` stays a literal `$`. Any other `$` left over is an undefined parameter.
    The names substituted are added to `used`."""
    for key, value in node.attrs.items():
        if "$" not in value:
            continue
        names = sorted(params, key=len, reverse=True)
        new = value
        for name in names:
            new, count = re.subn(r"(?<!\\)" + re.escape("$" + name), lambda _: params[name],
                                 new)
            if count:
                used.add(name)
        m = re.search(r"(?<!\\)\$(\w*)", new)
        if m:
            defined = ", ".join(sorted(params)) or "none"
            fail(node, f"undefined parameter '${m.group(1)}' in {key}=\"{value}\" (defined: "
                       f"{defined}); declare it with <default name=\"{m.group(1)}\" "
                       f"value=\"...\"/> before its first use, or give -D {m.group(1)}=...")
        node.attrs[key] = new.replace("\\$", "$")
