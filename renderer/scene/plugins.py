"""A plugin element checked against its Spec (specs.py; a BSDF's Spec is the `params` of
its class in renderer/bsdfs/): its parameters read by properties.py, its textures and its
nested objects, each once, with the defaults Mitsuba gives the others.

PluginReader is the loader's part that reads them (loader.py's _Loader is one).
"""
from __future__ import annotations

from .. import bsdfs
from .properties import property_value, read_spectrum
from .specs import (KIND_TAGS, MEDIA_TAGS, OBJECT_TAGS, PLUGINS, PROPERTY_TAGS, REQUIRED, UNIT,
                    Plugin, Spec, out_of_domain)
from .xml import Node, fail


def specs_of(category: str) -> dict[str, Spec]:
    """The Specs of a category's plugins by type; a BSDF's is the `params` of its class."""
    if category == "bsdf":
        return {name: cls.params for name, cls in bsdfs.REGISTRY.items()}
    return PLUGINS[category]


class PluginReader:
    """read_plugin and the parameters, textures and nested objects it reads."""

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
        texturable = (cls.texturable + cls.texturable_numbers) if cls else spec.textured
        if name not in texturable:
            can = (f"a texture may give its {', '.join(texturable)}" if texturable else
                   "a texture may give only a BSDF's colours, a spot light's texture and a "
                   "projector's irradiance")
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


def _shown(node: Node) -> str:
    if "value" in node.attrs:
        return node.attrs["value"]
    return ", ".join(f"{k}={node.attrs[k]}" for k in "xyz" if k in node.attrs) or "?"
