"""The checks across elements: what Mitsuba 3 would refuse, or render otherwise than
PathLab, seen only in the whole scene (one environment, the mesh attributes a material looks
up, the direct integrator's sample counts beside delta lights and BSDFs).

DomainChecks is the loader's part that makes them (loader.py's _Loader is one).
"""
from __future__ import annotations

from .triangles import mesh_attributes
from .description import BSDFDesc, EmitterDesc, SceneDescription, ShapeDesc, Source
from .document import place
from .xml import Node, fail


class DomainChecks:
    """The checks that need more than one element."""

    def check_direct(self, d: SceneDescription, node: Node):
        """The direct integrator takes its sample counts as Mitsuba does (integrator.py);
        where a strategy with no samples is the only one that finds some light, that light
        is black in Mitsuba's image and in PathLab's: said, as a warning. So is where
        Mitsuba 3's image is not the scene's: its direct integrator adds every sample of a
        delta light in full (weight 1, not 1/emitter_samples), so with emitter_samples = n
        its point, spot and directional lights are n times too bright."""
        n_light, n_bsdf = d.integrator.emitter_samples, d.integrator.bsdf_samples
        delta_lights = [e for e in d.emitters
                        if e.type in ("point", "spot", "projector", "directional")]
        delta_bsdfs = [s.bsdf for s in d.shapes if has_delta_lobe(s.bsdf)]
        if n_light == 0 and delta_lights:
            self.warn(node, f"direct with emitter_samples=0 leaves the {delta_lights[0].type} "
                            f"light at {place(source_node(delta_lights[0].source), node)} black, "
                            f"as in Mitsuba: only light sampling reaches it")
        if n_light > 1 and delta_lights:
            self.warn(node, f"direct with emitter_samples={n_light} beside the "
                            f"{delta_lights[0].type} light at "
                            f"{place(source_node(delta_lights[0].source), node)}: Mitsuba 3 adds "
                            f"each of its {n_light} samples of that light in full, which makes it "
                            f"{n_light} times too bright in Mitsuba's image; PathLab weighs each "
                            f"by 1/{n_light}")
        if n_bsdf == 0 and delta_bsdfs:
            self.warn(node, f"direct with bsdf_samples=0 leaves the {delta_bsdfs[0].type} BSDF "
                            f"at {place(source_node(delta_bsdfs[0].source), node)} without its "
                            f"mirror or glass lobe, as in Mitsuba: only BSDF sampling reaches "
                            f"what it reflects")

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


#: the filters with negative lobes (filters.py)
NEGATIVE_LOBES = ("mitchell", "catmullrom", "lanczos")


#: BSDFs with a Dirac lobe (smooth mirrors and glass, smooth plastic's coating, a mask's
#: null lobe)
DELTA_LOBES = ("conductor", "dielectric", "thindielectric", "plastic", "mask")


def has_delta_lobe(desc: BSDFDesc | None) -> bool:
    return desc is not None and (desc.type in DELTA_LOBES or
                                 any(has_delta_lobe(d) for d in desc.nested))


def source_node(source: Source) -> Node:
    return Node(source.element, {}, source.line, source.file)
