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
        """The direct integrator renders as MIS at max_depth 2 (description.IntegratorDesc):
        the same expected image as Mitsuba's whatever the sample counts, except where a
        strategy with no samples is the only one that finds some light (Mitsuba then shows
        none): refused there, and more noise per pass said where the counts exceed 1."""
        n_light, n_bsdf = d.integrator.emitter_samples, d.integrator.bsdf_samples
        delta_lights = [e for e in d.emitters
                        if e.type in ("point", "spot", "projector", "directional")]
        delta_bsdfs = [s.bsdf for s in d.shapes if has_delta_lobe(s.bsdf)]
        until = ("PathLab renders the direct integrator as one light and one BSDF sample for "
                 "now (a multi-sample estimator is to come)")
        if n_light == 0 and delta_lights:
            fail(node, f"direct with emitter_samples=0 leaves the {delta_lights[0].type} light "
                       f"at {place(source_node(delta_lights[0].source), node)} black in "
                       f"Mitsuba, which only light sampling can reach; {until}: give "
                       f"emitter_samples >= 1")
        if n_bsdf == 0 and delta_bsdfs:
            fail(node, f"direct with bsdf_samples=0 leaves the {delta_bsdfs[0].type} BSDF at "
                       f"{place(source_node(delta_bsdfs[0].source), node)} without its "
                       f"mirror or glass lobe in Mitsuba, which only BSDF sampling can reach; "
                       f"{until}: give bsdf_samples >= 1")
        if (n_light, n_bsdf) != (1, 1):
            self.warn(node, f"direct with emitter_samples={n_light}, bsdf_samples={n_bsdf}: "
                            f"{until}, which has the same expected image, with more noise per "
                            f"pass than Mitsuba's")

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
