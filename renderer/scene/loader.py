"""Mitsuba 3 XML scene files -> SceneDescription (see description.py).

The supported subset, its defaults and its limits follow Mitsuba 3 (src/core/xml.cpp and the
plugins' constructors); where PathLab supports less, the error says so. Every problem with a
scene is a SceneError naming the file, the line and the element, never a traceback.

Structure, one module per step:
  1. xml.py: the file becomes a small tree of `Node`s that remember their line.
  2. document.py, in document order, as Mitsuba's parser: `$name` substitution from
     `<default>` elements and the caller's overrides, `<path value=...>` search folders,
     and `<include filename=...>` (the included file's elements spliced in place, sharing
     the defaults; xml.read_include) (`expand`); the ids of the file and its references.
  3. plugins.py: every plugin element is checked against its Spec (specs.py; a BSDF's Spec
     is the `params` of its class in renderer/bsdfs/) by `read_plugin`, its property
     elements read by properties.py; builders.py: one small builder per category turns the
     result into a record (a BSDF describes itself: `describe`).
  4. checks.py: what only the whole scene shows (one environment, mesh attributes, the
     direct integrator beside delta lights and BSDFs).
The loader below is those parts together (`_Loader`), and `load` walks the scene's elements.

Objects declared at the top level with an id (BSDFs, textures, samplers, films, filters, an
area emitter; media) are built when a `<ref>` first names them, wherever it stands in the
file (Mitsuba resolves references after reading the whole scene); one that nothing names is
not built at all, and only a warning says so, even if PathLab does not support its type.
"""
from __future__ import annotations

import os
from typing import Any, Callable

import numpy as np

from ..errors import SceneError
from .builders import SAMPLE_COUNT, Builders
from .checks import DomainChecks
from .description import EmitterDesc, IntegratorDesc, SceneDescription, SensorDesc, ShapeDesc
from .document import ON_DEMAND, SceneDocument
from .plugins import PluginReader, specs_of
from .specs import MEDIA_TAGS, out_of_domain
from .xml import Node, check_attrs, fail, parse_xml

__all__ = ["load_description", "specs_of", "SAMPLE_COUNT"]


class _Loader(SceneDocument, PluginReader, Builders, DomainChecks):
    """One scene file being read: its document (ids, references, search folders, warnings),
    its plugins, their builders and the checks across them."""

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

    # -- an object element -------------------------------------------------------------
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


BUILDERS: dict[str, Callable[[_Loader, Node, str], Any]] = {
    **{tag: lambda self, node, parent: out_of_domain(node, node.tag) for tag in MEDIA_TAGS},
    "integrator": _Loader.build_integrator, "sensor": _Loader.build_sensor,
    "film": _Loader.build_film, "rfilter": _Loader.build_rfilter,
    "sampler": _Loader.build_sampler, "bsdf": _Loader.build_bsdf,
    "shape": _Loader.build_shape, "emitter": _Loader.build_emitter,
    "texture": _Loader.build_texture,
}


def load_description(path: str | os.PathLike,
                     defaults: dict[str, str] | None = None, confine=None) -> SceneDescription:
    """Load a Mitsuba 3 XML scene. `defaults` override its <default name= value=> values
    (like mitsuba -D name=value); `confine`: a folder outside which the scene may read no
    file. Raises SceneError for every problem with the scene."""
    path = os.fspath(path)
    overrides = {}
    for name, value in (defaults or {}).items():
        if not isinstance(name, str) or not name:
            raise SceneError(f"invalid default name {name!r}: must be a non-empty string", path)
        overrides[name] = value if isinstance(value, str) else str(value)
    root = parse_xml(path)
    with np.errstate(all="ignore"):         # absurd values are caught as non-finite results
        return _Loader(path, None if confine is None else os.fspath(confine)).load(root, overrides)
