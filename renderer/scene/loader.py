"""Mitsuba 3 XML scene files -> SceneDescription (see description.py).

The supported subset, its defaults and its limits follow Mitsuba 3 (src/core/xml.cpp and the
plugins' constructors); where PathLab supports less, the error says so. Every problem with a
scene is a SceneError naming the file, the line and the element, never a traceback.

Structure:
  1. xml.py: the file becomes a small tree of `Node`s that remember their line.
  2. In document order, as Mitsuba's parser: `$name` substitution from `<default>`
     elements and the caller's overrides, `<path value=...>` search folders, and
     `<include filename=...>` (the included file's elements spliced in place, sharing the
     defaults; xml.read_include) (`expand`).
  3. Every plugin element is checked against its Spec (specs.py; a BSDF's Spec is the
     `params` of its class in renderer/bsdfs/) by `_Loader.read_plugin`, its property
     elements read by properties.py; one small builder per category turns the result into
     a record (a BSDF describes itself: `describe`).

Objects declared at the top level with an id (BSDFs, textures, samplers, films, filters, an
area emitter; media) are built when a `<ref>` first names them, wherever it stands in the
file (Mitsuba resolves references after reading the whole scene); one that nothing names is
not built at all, and only a warning says so, even if PathLab does not support its type.

A file named in the scene (a mesh, a texture, an include) is looked for as Mitsuba's file
resolver does: in the `<path>` folders of the file that names it (the last declared first),
then beside that file; PathLab then also tries the folders of the files that include it.
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from . import transform as tf
# the module, not its names: renderer.bsdfs imports scene.specs, so either package may be
# imported first; the registry is only read once a scene is loaded
from .. import bsdfs, textures
from .. import imageio
from .description import (BSDFDesc, EmitterDesc, IntegratorDesc, MeshData, SamplerDesc,
                          SceneDescription, SensorDesc, ShapeDesc, Source)
from ..errors import SceneError
from .compile import mesh_attributes
from .obj import read_obj
from .ply import read_ply
from .serialized import read_serialized
from . import shapes
from .properties import property_value, read_spectrum
from .specs import (KIND_TAGS, MEDIA_TAGS, OBJECT_TAGS, PLUGINS, PROPERTY_TAGS, REQUIRED, UNIT,
                    Plugin, Spec, out_of_domain)
from .xml import (Includes, Node, check_attrs, fail, no_children, parse_float, parse_xml,
                  read_include)


def specs_of(category: str) -> dict[str, Spec]:
    """The Specs of a category's plugins by type; a BSDF's is the `params` of its class."""
    if category == "bsdf":
        return {name: cls.params for name, cls in bsdfs.REGISTRY.items()}
    return PLUGINS[category]


@dataclass
class _Film:
    width: int
    height: int
    source: Source
    rfilter: tuple[str, float, dict] = ("gaussian", 0.5, {})   # Mitsuba's default filter
    sample_border: bool = False


# ============================================================================ loader ==

class _Loader:
    def __init__(self, path: str):
        self.file = path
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
            return name
        candidates = [os.path.join(folder, name) for folder in self.search_folders(node.file)]
        return next((c for c in candidates if os.path.exists(c)),
                    os.path.join(os.path.dirname(os.path.abspath(node.file)), name))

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

    def warn(self, node: Node, message: str):
        self.warnings.append(f"{self.source(node)}: {message}")

    # -- scene --------------------------------------------------------------------------
    def load(self, root: Node, overrides: dict[str, str]) -> SceneDescription:
        check_attrs(root, {"version"}, {"version"})
        self.check_version(root)
        self.expand(root, dict(overrides), overrides, (self.file,), 1, top=True)
        for name in sorted(set(overrides) - self.used):      # Mitsuba warns too
            self.warn(root, f"the parameter {name}={overrides[name]} given with the scene "
                            f"(-D) is never used: no attribute says ${name}")
        self.collect_ids(root)
        for child in root.children:
            if child.tag == "alias":
                self.read_alias(child)
            elif self.on_demand(child):
                self.pending[child.attrs["id"]] = child
        integrator: tuple[Node, IntegratorDesc] | None = None
        sensor: tuple[Node, SensorDesc] | None = None
        shapes: list[ShapeDesc] = []
        emitters: list[EmitterDesc] = []
        for child in root.children:
            tag = child.tag
            if tag in ("default", "alias") or self.on_demand(child):
                continue                     # read by expand / above; built when named
            elif tag in ("integrator", "sensor"):
                previous = integrator if tag == "integrator" else sensor
                if previous is not None:
                    fail(child, f"a scene may have only one <{tag}> (the first is at line "
                                f"{previous[0].line})")
                built = (child, self.build(child, "scene"))
                if tag == "integrator":
                    integrator = built
                else:
                    sensor = built
            elif tag in ON_DEMAND:
                self.warn(child, f"a top-level <{tag}> without an id can never be used; it "
                                 f"is not built")
            elif tag == "shape":
                shapes.append(self.build(child, "scene"))
            elif tag == "emitter":
                emitters.append(self.build(child, "scene"))
                self.check_single_constant(child, emitters)
            else:
                self.reject_tag(child, "scene", ("default", "integrator", "sensor", "bsdf",
                                                 "shape", "emitter"))
        for node in self.pending.values():
            self.never_used(node)
        if sensor is None:
            fail(root, "the scene has no <sensor>; add <sensor type=\"perspective\"> with a "
                       "<film> to say what to render")
        d = SceneDescription(
            path=self.file, sensor=sensor[1],
            integrator=integrator[1] if integrator else IntegratorDesc(),
            shapes=shapes, emitters=emitters, warnings=self.warnings)
        if d.integrator.type == "direct":
            self.check_direct(d, integrator[0])
        return d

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
                                   f"{_place(first, node)})")
                    self.declared[ident] = node
                    self.owner[ident] = top
                stack.extend(reversed(node.children))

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

    @staticmethod
    def check_single_constant(node: Node, emitters: list[EmitterDesc]):
        """One environment at most (Mitsuba: one constant or envmap emitter per scene)."""
        if emitters[-1].type in ("constant", "envmap"):
            first = [e for e in emitters if e.type in ("constant", "envmap")]
            if len(first) > 1:
                kind = ("constant" if {e.type for e in first} == {"constant"} else
                        "environment (constant or envmap)")
                fail(node, f"only one {kind} emitter is allowed (the first is at line "
                           f"{first[0].source.line})")

    @staticmethod
    def reject_tag(node: Node, parent: str, allowed: tuple[str, ...]):
        tag = node.tag
        if tag in MEDIA_TAGS:
            out_of_domain(node, tag)
        if tag in PROPERTY_TAGS:
            fail(node, f"<{parent}> takes no parameters here; a <{tag}> must be inside a "
                       f"plugin element")
        if tag in OBJECT_TAGS or tag == "ref":
            fail(node, f"<{tag}> cannot appear directly inside <{parent}> (allowed there: "
                       f"{', '.join(allowed)})")
        fail(node, f"unknown element <{tag}> (allowed inside <{parent}>: "
                   f"{', '.join(allowed)})")

    # -- generic plugin reading ---------------------------------------------------------
    def build(self, node: Node, parent: str):
        """Build an object element (bsdf, shape, ...) and register its id."""
        check_attrs(node, {"type", "id", "name"}, {"type"} if node.tag not in MEDIA_TAGS
                    else set())
        out_of_domain(node, node.tag, node.attrs.get("type", ""))
        ident = node.attrs.get("id")
        obj = BUILDERS[node.tag](self, node, parent)
        if ident is not None:
            self.objects[ident] = (node.tag, node, obj)
        return obj

    def read_plugin(self, node: Node) -> Plugin:
        category, kind = node.tag, node.attrs["type"]
        specs = specs_of(category)
        if kind not in specs:
            fail(node, f"unsupported {category} type '{kind}' (supported: "
                       f"{', '.join(specs)})")
        spec = specs[kind]
        plugin = Plugin(node, category, kind, {}, {}, {})
        for child in node.children:
            if child.tag in PROPERTY_TAGS:
                self.read_param(child, plugin, spec)
            elif child.tag == "texture" or self.names_texture(child):
                self.read_texture(child, plugin, spec)
            elif child.tag in OBJECT_TAGS or child.tag == "ref":
                self.read_nested(child, plugin, spec)
            else:
                self.reject_tag(child, category, tuple(spec.params) + tuple(spec.nested))
        for name, p in spec.params.items():
            if name not in plugin.values:
                if p.default is REQUIRED:
                    fail(node, f"<{category} type=\"{kind}\"> needs a '{name}' parameter")
                plugin.values[name] = p.default_value()
        return plugin

    def read_param(self, node: Node, plugin: Plugin, spec: Spec):
        name = node.attrs.get("name")
        if not name:
            fail(node, "a parameter needs a 'name' attribute")
        what = self.new_param(node, plugin, spec, name)
        p = spec.params[name]
        tags = KIND_TAGS[p.kind]
        if node.tag not in tags:
            fail(node, f"parameter '{name}' of {what} must be given as "
                       f"{' or '.join(f'<{t}>' for t in tags)}, not <{node.tag}>")
        if node.tag == "spectrum":               # RGB from the spectrum: spectra.py
            value = read_spectrum(node, lambda name: self.resolve(node, name),
                                  emitter=plugin.category == "emitter", bounded=p.check is UNIT)
        else:
            value = p.convert(property_value(node), node)
        problem = p.check(value) if p.check else None
        if problem:
            fail(node, f"{name} = {_shown(node)} is invalid: {problem}")
        plugin.values[name] = value
        plugin.given[name] = node

    @staticmethod
    def new_param(node: Node, plugin: Plugin, spec: Spec, name: str) -> str:
        """Check that `name` is a parameter of the plugin, given for the first time; returns
        the plugin's description for messages (bsdf 'diffuse')."""
        what = f"{plugin.category} '{plugin.type}'"
        if name not in spec.params:
            accepted = ", ".join(spec.params) or "none"
            fail(node, f"unknown parameter '{name}' for {what} (accepted: {accepted})")
        if name in plugin.given:
            fail(node, f"parameter '{name}' is given twice (first at line "
                       f"{plugin.given[name].line})")
        return what

    def names_texture(self, node: Node) -> bool:
        """A <ref> to a texture."""
        return node.tag == "ref" and self.category_of(node.attrs.get("id")) == "texture"

    def category_of(self, ident: str | None) -> str | None:
        """The tag of the object an id (or an alias) names, built or not."""
        ident = self.aliases.get(ident, ident)
        node = self.declared.get(ident)
        return None if node is None else node.tag

    def read_texture(self, node: Node, plugin: Plugin, spec: Spec):
        """A colour parameter given by a <texture> (or a <ref> to one), e.g. <texture
        type="bitmap" name="reflectance">: the texture object becomes the value."""
        if "texture" in spec.nested:     # a plugin that holds a texture by any name (bumpmap)
            return self.read_nested(node, plugin, spec)
        name = node.attrs.get("name")
        what = f"{plugin.category} '{plugin.type}'"
        if not name:
            fail(node, f"a <{node.tag}> to a texture inside {what} needs a 'name' attribute: "
                       f"the parameter it gives (e.g. name=\"reflectance\")")
        self.new_param(node, plugin, spec, name)
        cls = bsdfs.REGISTRY[plugin.type] if plugin.category == "bsdf" else None
        texturable = (cls.texturable + cls.texturable_numbers) if cls else ()
        if name not in texturable:
            can = (f"a texture may give its {', '.join(texturable)}" if texturable else
                   "a texture may give only a BSDF's colours")
            fail(node, f"PathLab cannot texture {name} of {what} (nor can Mitsuba 3): {can}; "
                       f"give a constant value instead")
        if node.tag == "ref":
            _, obj = self.resolve_ref(node, plugin.category)
        else:
            obj = self.build(node, plugin.category)
        plugin.values[name] = obj
        plugin.given[name] = node

    def read_nested(self, node: Node, plugin: Plugin, spec: Spec):
        category = self.category_of(node.attrs.get("id")) if node.tag == "ref" else node.tag
        holder = f"<{plugin.category} type=\"{plugin.type}\">"
        if category in MEDIA_TAGS:
            out_of_domain(node, category)
        if category is not None and category not in spec.nested:
            allowed = ", ".join(f"<{c}>" for c in spec.nested)
            what = f"'{node.attrs['id']}', a <{category}>" if node.tag == "ref" else \
                f"a <{category}>"
            fail(node, f"{holder} cannot contain {what}" +
                 (f" (it may contain {allowed})" if allowed else " (it takes no nested objects)"))
        if node.tag == "ref":
            category, obj = self.resolve_ref(node, plugin.category)
            if category == "emitter":
                self.attach(node)
        else:
            obj = None
        items = plugin.nested.setdefault(category, [])
        if len(items) >= spec.nested[category]:
            most = spec.nested[category]
            fail(node, f"{holder} holds at most {'one' if most == 1 else most} <{category}> "
                       f"(the first is at line {items[0][0].line})")
        if obj is None:
            obj = self.build(node, plugin.category)
        items.append((node, obj))

    def attach(self, ref: Node):
        """An area emitter named by a shape's <ref>: it belongs to that shape alone."""
        ident = self.aliases.get(ref.attrs["id"], ref.attrs["id"])
        first = self.attached.setdefault(ident, ref)
        if first is not ref:
            fail(ref, f"the area emitter '{ident}' already belongs to the shape at "
                      f"{_place(first, ref)}; an area emitter emits from one shape only")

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
                       f"{_place(self.owner[ident], node)}, which is read after this "
                       f"reference; define <{first.tag} id=\"{ident}\"> at the top level of "
                       f"the scene to refer to it from anywhere")
        known = ", ".join(sorted(self.declared)) or "none"
        fail(node, f"reference to unknown id '{ident}' (defined ids: {known})")

    # -- builders -----------------------------------------------------------------------
    def build_integrator(self, node: Node, parent: str) -> IntegratorDesc:
        p = self.read_plugin(node)
        v = p.values
        if p.type == "path":
            return IntegratorDesc(max_depth=v["max_depth"], rr_depth=v["rr_depth"],
                                  hide_emitters=v["hide_emitters"])
        shading = v["shading_samples"]
        if shading is not None and (v["emitter_samples"] is not None or
                                    v["bsdf_samples"] is not None):
            fail(p.where("shading_samples"), "give either shading_samples or emitter_samples "
                                             "and bsdf_samples, not both (as in Mitsuba)")
        default = 1 if shading is None else shading
        counts = [default if v[k] is None else v[k] for k in ("emitter_samples", "bsdf_samples")]
        if counts == [0, 0]:
            fail(node, "the direct integrator needs at least one emitter or BSDF sample")
        # one light and one BSDF sample, combined by MIS, at the first vertex only
        return IntegratorDesc(max_depth=2, rr_depth=5, hide_emitters=v["hide_emitters"],
                              type="direct", emitter_samples=counts[0], bsdf_samples=counts[1])

    def check_direct(self, d: SceneDescription, node: Node):
        """The direct integrator renders as MIS at max_depth 2 (description.IntegratorDesc):
        the same expected image as Mitsuba's whatever the sample counts, except where a
        strategy with no samples is the only one that finds some light (Mitsuba then shows
        none): refused there, and more noise per pass said where the counts exceed 1."""
        n_light, n_bsdf = d.integrator.emitter_samples, d.integrator.bsdf_samples
        delta_lights = [e for e in d.emitters if e.type in ("point", "spot", "directional")]
        delta_bsdfs = [s.bsdf for s in d.shapes if _has_delta_lobe(s.bsdf)]
        until = ("PathLab renders the direct integrator as one light and one BSDF sample for "
                 "now (a multi-sample estimator is to come)")
        if n_light == 0 and delta_lights:
            fail(node, f"direct with emitter_samples=0 leaves the {delta_lights[0].type} light "
                       f"at {_place(_source_node(delta_lights[0].source), node)} black in "
                       f"Mitsuba, which only light sampling can reach; {until}: give "
                       f"emitter_samples >= 1")
        if n_bsdf == 0 and delta_bsdfs:
            fail(node, f"direct with bsdf_samples=0 leaves the {delta_bsdfs[0].type} BSDF at "
                       f"{_place(_source_node(delta_bsdfs[0].source), node)} without its "
                       f"mirror or glass lobe in Mitsuba, which only BSDF sampling can reach; "
                       f"{until}: give bsdf_samples >= 1")
        if (n_light, n_bsdf) != (1, 1):
            self.warn(node, f"direct with emitter_samples={n_light}, bsdf_samples={n_bsdf}: "
                            f"{until}, which has the same expected image, with more noise per "
                            f"pass than Mitsuba's")

    def build_sensor(self, node: Node, parent: str) -> SensorDesc:
        p = self.read_plugin(node)
        v = p.values
        film = p.one("film")
        if film is None:
            film = _Film(768, 576, self.source(node))
            self.warn(node, "no <film>: using Mitsuba's default hdrfilm, 768x576 with the "
                            "gaussian filter")
        sampler = p.one("sampler") or SamplerDesc()
        fov, axis = (self.field_of_view(p, film.width / film.height)
                     if p.type != "orthographic" else (None, "x"))
        if v["far_clip"] <= v["near_clip"]:
            fail(p.where("far_clip"), f"far_clip ({v['far_clip']:g}) must be greater than "
                                      f"near_clip ({v['near_clip']:g})")
        to_world = v["to_world"]
        if p.type == "orthographic":          # its scale sets the extent of the view
            if tf.is_singular(to_world) or not tf.is_affine(to_world):
                fail(p.where("to_world"), "the orthographic camera's to_world must be an "
                                          "invertible affine transform")
        elif not tf.is_rigid(to_world):
            fail(p.where("to_world"), "the camera's to_world may only rotate and translate: "
                                      "Mitsuba rejects scale factors (and shear) in a camera "
                                      "transform")
        focus = v["focus_distance"] if v["focus_distance"] is not None else v["far_clip"]
        return SensorDesc(fov=fov, fov_axis=axis, near_clip=v["near_clip"],
                          far_clip=v["far_clip"], to_world=to_world, width=film.width,
                          height=film.height, spp=sampler.sample_count,
                          source=self.source(node), rfilter=film.rfilter[0],
                          rfilter_stddev=film.rfilter[1], rfilter_params=film.rfilter[2],
                          sample_border=film.sample_border,
                          type=p.type, aperture_radius=v.get("aperture_radius", 0.0),
                          focus_distance=focus, sampler=sampler)

    @staticmethod
    def field_of_view(p: Plugin, aspect: float) -> tuple[float, str]:
        """Mitsuba's parse_fov(): `fov` along `fov_axis`, or else a 35 mm camera's diagonal
        angle for `focal_length` (default 50mm); the horizontal angle must be in (0, 180)."""
        v = p.values
        if v["fov"] is not None:
            if v["focal_length"] is not None:
                fail(p.where("focal_length"), "give either fov or focal_length, not both")
            fov, axis = v["fov"], v["fov_axis"] or "x"
        else:
            if v["fov_axis"] is not None:
                fail(p.where("fov_axis"), "fov_axis only applies together with fov")
            text = v["focal_length"] or "50mm"
            node = p.where("focal_length")
            f = parse_float(text[:-2] if text.endswith("mm") else text, node, "focal_length")
            if f <= 0:
                fail(node, f"focal_length '{text}' must be positive (e.g. \"50mm\")")
            fov = math.degrees(2 * math.atan(math.hypot(36.0, 24.0) / (2 * f)))
            axis = "diagonal"
        x_fov = _horizontal_fov(fov, axis, aspect)
        if not 0 < x_fov < 180:
            fail(p.where("fov"), f"the horizontal field of view ({x_fov:g} degrees for "
                                 f"fov {fov:g} along {axis} at aspect {aspect:g}) must be less "
                                 f"than 180")
        return fov, axis

    def build_film(self, node: Node, parent: str) -> _Film:
        p = self.read_plugin(node)
        rfilter = p.one("rfilter") or _Film.rfilter    # none given: Mitsuba's gaussian
        if p.values["sample_border"] and rfilter[0] in NEGATIVE_LOBES:
            fail(p.where("sample_border"), f"sample_border with the {rfilter[0]} filter is not "
                                           f"supported: PathLab samples the border from the "
                                           f"filter, which its negative lobes keep from being "
                                           f"a density; use the gaussian or tent filter")
        return _Film(p.values["width"], p.values["height"], self.source(node), rfilter,
                     p.values["sample_border"])

    def build_rfilter(self, node: Node, parent: str) -> tuple[str, float, dict]:
        """(type, the gaussian's stddev, the other filters' parameters)."""
        p = self.read_plugin(node)
        params = {k: v for k, v in p.values.items() if k != "stddev"}
        return p.type, p.values.get("stddev", 0.5), params

    def build_sampler(self, node: Node, parent: str) -> SamplerDesc:
        """A sampler and its sample count rounded as Mitsuba's sampler of that type does."""
        p = self.read_plugin(node)
        n = p.values["sample_count"]
        rounded = SAMPLE_COUNT[p.type](n)
        if rounded != n:
            self.warn(p.where("sample_count"), f"the {p.type} sampler takes {rounded} samples "
                                               f"per pixel for sample_count {n} (as Mitsuba "
                                               f"rounds it)")
        return SamplerDesc(p.type, rounded, p.values["seed"])

    def build_bsdf(self, node: Node, parent: str) -> BSDFDesc:
        p = self.read_plugin(node)
        desc = bsdfs.REGISTRY[p.type].describe(p)
        for name, value in desc.params.items():     # textured colours: see read_texture
            if isinstance(value, textures.Texture):
                desc.textures[name] = value
        cls = bsdfs.REGISTRY[p.type]
        for name, texture in desc.textures.items():
            if texture.mean is None and name in cls.needs_mean:
                fail(p.given[name], f"{p.type} cannot take a {texture.kind} texture as its "
                                    f"{name}: it weighs its lobes by the mean colour of its "
                                    f"textures, which a {texture.kind} texture does not have "
                                    f"(Mitsuba 3 refuses it too)")
            # the value of the description (its mean; a placeholder without one: the
            # material's kernel looks the texture up at every hit, BSDF.at)
            desc.params[name] = (texture.mean_1 if name in cls.texturable_numbers else
                                 texture.mean) if texture.mean is not None else np.ones(3)
        if len(desc.nested) > 1 and any(inner.textures for inner in desc.nested):
            inner = next(inner for inner in desc.nested if inner.textures)
            fail(node, f"PathLab can texture a BSDF nested in {p.type} only when it is the "
                       f"only one (the same on both sides): the {inner.type} at line "
                       f"{inner.source.line} has a textured {', '.join(inner.textures)}")
        return desc

    def build_texture(self, node: Node, parent: str) -> textures.Texture:
        p = self.read_plugin(node)
        v = p.values
        if p.type == "checkerboard":
            return textures.Checkerboard(v["color0"], v["color1"], v["to_uv"])
        if p.type == "mesh_attribute":
            if not v["name"].startswith(("vertex_", "face_")):
                fail(p.where("name"), f"mesh_attribute name '{v['name']}' must start with "
                                      f"'vertex_' or 'face_' (as in Mitsuba), e.g. vertex_color")
            return textures.MeshAttribute(v["name"], v["scale"])
        name = v["filename"]
        if not name.strip():
            fail(p.where("filename"), "filename is empty")
        where = self.source(p.where("filename"))
        return textures.load_bitmap(self.resolve(p.where("filename"), name), v["raw"],
                                    v["filter_type"], v["wrap_mode"], v["to_uv"],
                                    dict(file=where.file, line=where.line, element="texture"))

    def build_shape(self, node: Node, parent: str) -> ShapeDesc:
        p = self.read_plugin(node)
        v = p.values
        shape = ShapeDesc(type=p.type, to_world=v["to_world"], source=self.source(node),
                          bsdf=p.one("bsdf"), emitter=p.one("emitter"),
                          id=node.attrs.get("id"), flip_normals=v["flip_normals"])
        if p.type == "sphere":
            self.fold_sphere(p, shape)
        elif p.type in ("obj", "ply", "serialized"):
            self.attach_mesh(p, shape)
        elif p.type == "cylinder":
            self.fold_cylinder(p, shape)
        self.check_attributes(node, shape)
        return shape

    @staticmethod
    def check_attributes(node: Node, shape: ShapeDesc):
        """Every mesh attribute that the shape's material looks up is one of its mesh's."""
        have = shape.mesh.attributes if shape.mesh is not None and shape.type != "cylinder" \
            else {}
        for name in sorted(mesh_attributes(shape.bsdf)):
            if name not in have:
                listed = ", ".join(sorted(have)) or "none"
                fail(node, f"the material of this {shape.type} shape looks up the mesh "
                           f"attribute '{name}' (mesh_attribute texture), which the shape does "
                           f"not have (its attributes: {listed}; PLY and serialized meshes "
                           f"carry them)")

    @staticmethod
    def fold_cylinder(p: Plugin, shape: ShapeDesc):
        """Mitsuba's cylinder: the unit cylinder (radius 1, z in [0, 1], no caps) mapped by
        to_world · translate(p0) · frame(p1 − p0) · scale(radius, radius, |p1 − p0|),
        tessellated finely (shapes.cylinder) with its exact normals at the vertices."""
        v = p.values
        axis = v["p1"] - v["p0"]
        length = float(np.linalg.norm(axis))
        if not length > 0:
            fail(p.where("p1"), "p0 and p1 of a cylinder coincide (it has no length)")
        s, t = tf.coordinate_system(axis / length)
        frame = np.eye(4)
        frame[:3, 0], frame[:3, 1], frame[:3, 2] = s, t, axis / length
        m = (v["to_world"] @ tf.translate(v["p0"]) @ frame
             @ tf.scale([v["radius"], v["radius"], length]))
        g = m[:3, :3].T @ m[:3, :3]            # the columns' lengths² and dot products
        tol = 1e-5 * np.sqrt(g[0, 0] * g[2, 2])
        if not (abs(g[0, 0] - g[1, 1]) <= 1e-5 * g[0, 0] and abs(g[0, 1]) <= 1e-5 * g[0, 0]
                and abs(g[0, 2]) <= tol and abs(g[1, 2]) <= tol):
            fail(p.where("to_world"), "a cylinder's to_world may only rotate, translate and "
                                      "scale its cross-section uniformly (Mitsuba keeps it "
                                      "circular)")
        vertices, faces, normals, uv = shapes.cylinder(
            rings=shapes.cylinder_rings(np.sqrt(g[0, 0]), np.sqrt(g[2, 2])))
        shape.to_world = m
        shape.mesh = MeshData(vertices=vertices, faces=faces, normals=normals, uv=uv)

    @staticmethod
    def fold_sphere(p: Plugin, shape: ShapeDesc):
        """Mitsuba's sphere: object-to-world = to_world * translate(center) * scale(radius);
        we keep that matrix and its world-space center and radius."""
        v = p.values
        s = tf.uniform_scale(v["to_world"])
        if s is None:
            fail(p.where("to_world"), "a sphere's to_world may only rotate, translate and "
                                      "scale uniformly (a non-uniform scale would make an "
                                      "ellipsoid)")
        shape.to_world = v["to_world"] @ tf.translate(v["center"]) @ tf.scale(v["radius"])
        shape.center = tf.transform_points(v["to_world"], v["center"])
        shape.radius = float(v["radius"] * s)
        if not (np.all(np.isfinite(shape.center)) and math.isfinite(shape.radius)
                and shape.radius > 0):
            fail(p.node, f"the sphere's world-space center {shape.center} and radius "
                         f"{shape.radius:g} are out of floating-point range")

    def attach_mesh(self, p: Plugin, shape: ShapeDesc):
        v = p.values
        name = v["filename"]
        if not name.strip():
            fail(p.where("filename"), "filename is empty")
        path = self.resolve(p.where("filename"), name)
        kind = p.type
        if not os.path.exists(path):
            folders = self.search_folders(p.where("filename").file)
            fail(p.where("filename"), f"{kind} file '{name}' not found (looked in "
                                      f"{', '.join(dict.fromkeys(folders))})")
        if kind != "serialized" and not name.lower().endswith("." + kind):
            self.warn(p.where("filename"), f"'{name}' does not end in .{kind}; reading it as "
                                           f"{kind.upper()}")
        where = Source(p.where("filename").file, p.where("filename").line, "shape")
        if kind == "obj":
            mesh = read_obj(path, where)
            if mesh.uv is not None and v["flip_tex_coords"]:
                mesh.uv[:, 1] = 1 - mesh.uv[:, 1]       # Mitsuba's default: v' = 1 − v
        elif kind == "ply":
            mesh = read_ply(path, where)
        else:
            mesh = read_serialized(path, v["shape_index"], where)
        shape.face_normals = v["face_normals"]
        if shape.face_normals:
            mesh.normals = None                       # flat shading: drop the file's normals
        shape.mesh = mesh
        shape.smooth_normals = not shape.face_normals and mesh.normals is None

    def build_emitter(self, node: Node, parent: str) -> EmitterDesc:
        kind = node.attrs.get("type")
        if parent == "shape" and kind != "area":
            fail(node, f"a shape can only carry an area emitter, not '{kind}'")
        if parent == "scene" and kind == "area":
            fail(node, "an area emitter must be nested inside the <shape> that emits")
        p = self.read_plugin(node)
        v = p.values
        source = self.source(node)
        if p.type in ("area", "constant"):
            return EmitterDesc(type=p.type, source=source, radiance=v["radiance"])
        if p.type == "spot":
            beam = v["beam_width"] if v["beam_width"] is not None else v["cutoff_angle"] * 0.75
            if beam > v["cutoff_angle"]:
                fail(p.where("beam_width"), f"beam_width = {beam:g} is invalid: must be <= "
                                            f"cutoff_angle = {v['cutoff_angle']:g} (as in Mitsuba)")
            return EmitterDesc(type="spot", source=source, intensity=v["intensity"],
                               to_world=v["to_world"], cutoff_angle=v["cutoff_angle"],
                               beam_width=beam)
        if p.type == "directional":
            return EmitterDesc(type="directional", source=source, irradiance=v["irradiance"],
                               direction=self.emitter_direction(p))
        if p.type == "envmap":
            m = v["to_world"][:3, :3]
            if not np.allclose(m.T @ m, np.eye(3), atol=1e-5):
                fail(p.given["to_world"], "the to_world of an envmap must be a rotation (no "
                                          "scale or shear)")
            return EmitterDesc(type="envmap", source=source, image=self.read_envmap(p),
                               scale=v["scale"], to_world=v["to_world"])
        if v["position"] is not None and v["to_world"] is not None:
            fail(p.given["to_world"], "give either position or to_world, not both (as in "
                                      "Mitsuba)")
        position = v["to_world"][:3, 3].copy() if v["to_world"] is not None else (
            v["position"] if v["position"] is not None else np.zeros(3))
        return EmitterDesc(type="point", source=source, intensity=v["intensity"],
                           position=position)

    def read_envmap(self, p: Plugin) -> np.ndarray:
        """The lat-long image of an envmap: (H, W, 3) float32 linear RGB, H ≥ 3, W ≥ 2 (as
        Mitsuba requires). Radiance .hdr here, OpenEXR (and PNG / JPEG) by the bitmap reader."""
        name = p.values["filename"]
        node = p.where("filename")
        if not name.strip():
            fail(node, "filename is empty")
        path = self.resolve(node, name)
        if not os.path.isfile(path):
            fail(node, f"envmap '{name}': file not found" if not os.path.exists(path) else
                 f"envmap '{name}': is a directory, not an image")
        with open(path, "rb") as fh:
            head = fh.read(16)
        if imageio.is_rgbe(head):
            try:
                image = imageio.read_rgbe(path)
            except (OSError, ValueError) as e:
                fail(node, f"envmap '{name}': cannot read the Radiance .hdr image: {e}")
        elif head.startswith(ENVMAP_MAGIC):
            where = self.source(node)
            image = textures.read_image(path, False, dict(file=where.file, line=where.line,
                                                          element="emitter"))
        else:
            fail(node, f"envmap '{name}': not an OpenEXR, Radiance .hdr, PNG or JPEG image")
        if image.shape[-1] == 1:
            image = np.repeat(image, 3, axis=-1)
        if image.shape[1] < 2 or image.shape[0] < 3:
            fail(node, f"envmap '{name}': the image is {image.shape[1]}x{image.shape[0]} "
                       f"pixels; an environment map needs at least 2x3 (as in Mitsuba)")
        if not np.isfinite(image).all():
            fail(node, f"envmap '{name}': the image holds NaN or infinite values")
        return np.maximum(image, 0)

    @staticmethod
    def emitter_direction(p: Plugin) -> np.ndarray:
        """A directional light's unit direction: `direction`, or to_world applied to +z."""
        v = p.values
        if v["direction"] is not None and v["to_world"] is not None:
            fail(p.given["to_world"], "give either direction or to_world, not both (as in "
                                      "Mitsuba)")
        if v["to_world"] is not None:
            d, where = v["to_world"][:3, 2], p.given["to_world"]
        else:
            d = v["direction"] if v["direction"] is not None else np.array([0.0, 0.0, 1.0])
            where = p.where("direction")
        length = float(np.linalg.norm(d))
        if not (length > 0 and np.isfinite(length)):
            fail(where, "the direction of a directional emitter is zero (or not finite)")
        return d / length


#: the first bytes of the image files an envmap may name besides .hdr: OpenEXR, PNG, JPEG
ENVMAP_MAGIC = (b"\x76\x2f\x31\x01", b"\x89PNG\r\n\x1a\n", b"\xff\xd8\xff")

#: the top-level objects built when a <ref> first names them (see _Loader.on_demand)
ON_DEMAND = ("bsdf", "texture", "sampler", "film", "rfilter", *MEDIA_TAGS)

BUILDERS: dict[str, Callable[[_Loader, Node, str], Any]] = {
    **{tag: lambda self, node, parent: out_of_domain(node, node.tag) for tag in MEDIA_TAGS},
    "integrator": _Loader.build_integrator, "sensor": _Loader.build_sensor,
    "film": _Loader.build_film, "rfilter": _Loader.build_rfilter,
    "sampler": _Loader.build_sampler, "bsdf": _Loader.build_bsdf,
    "shape": _Loader.build_shape, "emitter": _Loader.build_emitter,
    "texture": _Loader.build_texture,
}


def _next_prime(n: int) -> int:
    while any(n % k == 0 for k in range(2, math.isqrt(n) + 1)):
        n += 1
    return n


#: the sample count Mitsuba's samplers take for a requested one (their constructors)
SAMPLE_COUNT: dict[str, Callable[[int], int]] = {
    "independent": lambda n: n,
    "stratified": lambda n: math.ceil(math.sqrt(n)) ** 2,
    "multijitter": lambda n: math.isqrt(n) * -(-n // math.isqrt(n)),
    "orthogonal": lambda n: _next_prime(max(2, math.ceil(math.sqrt(n)))) ** 2,
    "ldsampler": lambda n: 4 ** max(1, math.ceil(math.log(n, 4) - 1e-12)),
}

#: the filters with negative lobes (filters.py)
NEGATIVE_LOBES = ("mitchell", "catmullrom", "lanczos")

#: BSDFs with a Dirac lobe (smooth mirrors and glass, smooth plastic's coating, a mask's
#: null lobe)
DELTA_LOBES = ("conductor", "dielectric", "thindielectric", "plastic", "mask")


def _has_delta_lobe(desc: BSDFDesc | None) -> bool:
    return desc is not None and (desc.type in DELTA_LOBES or
                                 any(_has_delta_lobe(d) for d in desc.nested))


def _source_node(source: Source) -> Node:
    return Node(source.element, {}, source.line, source.file)


def _horizontal_fov(fov: float, axis: str, aspect: float) -> float:
    """The x field of view in degrees, as Mitsuba's parse_fov computes it."""
    if axis == "smaller":
        axis = "y" if aspect > 1 else "x"
    elif axis == "larger":
        axis = "x" if aspect > 1 else "y"
    half = math.radians(fov) / 2
    if axis == "x":
        return fov
    if axis == "y":
        return math.degrees(2 * math.atan(math.tan(half) * aspect))
    diagonal = 2 * math.tan(half)
    width = diagonal / math.sqrt(1 + 1 / (aspect * aspect))
    return math.degrees(2 * math.atan(width / 2))


def _place(first: Node, node: Node) -> str:
    """Where `first` is, as seen from `node`: its line, and its file if another one."""
    return f"line {first.line}" if first.file == node.file else f"{first.file}:{first.line}"


def _shown(node: Node) -> str:
    if "value" in node.attrs:
        return node.attrs["value"]
    return ", ".join(f"{k}={node.attrs[k]}" for k in "xyz" if k in node.attrs) or "?"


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


def load_description(path: str | os.PathLike,
                     defaults: dict[str, str] | None = None) -> SceneDescription:
    """Load a Mitsuba 3 XML scene. `defaults` override its <default name= value=> values
    (like mitsuba -D name=value). Raises SceneError for every problem with the scene."""
    path = os.fspath(path)
    overrides = {}
    for name, value in (defaults or {}).items():
        if not isinstance(name, str) or not name:
            raise SceneError(f"invalid default name {name!r}: must be a non-empty string", path)
        overrides[name] = value if isinstance(value, str) else str(value)
    root = parse_xml(path)
    with np.errstate(all="ignore"):         # absurd values are caught as non-finite results
        return _Loader(path).load(root, overrides)
