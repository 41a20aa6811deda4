"""What a scene file says, validated: the output of the loader, the input of the compiler.

The loader (loader.py) turns Mitsuba 3 XML into these plain records; compile.py turns them
into triangle arrays, lights and an Embree BVH. Every record keeps `source` (file, line,
element) so that later stages can still point at the place in the file.

All vectors are numpy float64 arrays; colours are linear-sRGB triples (shape (3,)); transforms
are 4x4 float64 matrices acting on column vectors (p_world = M @ [p, 1]).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Source:
    file: str
    line: int
    element: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}: <{self.element}>"


@dataclass
class BSDFDesc:
    """type: 'diffuse' | 'roughconductor' | 'conductor' | 'dielectric' | 'thindielectric' |
    'roughdielectric' | 'plastic' | 'roughplastic' | 'twosided'.

    params by type (all present after loading, defaults filled in as Mitsuba 3 does):
      diffuse:        reflectance (3,)
      roughconductor: distribution 'ggx' | 'beckmann', alpha float (≥0), alpha_v float
                      (only if anisotropic: alpha is then alpha_u), eta (3,), k (3,),
                      specular_reflectance (3,), fresnel_none bool (material="none": F = 1;
                      a named material gives its eta and k)
      conductor:      eta (3,), k (3,), specular_reflectance (3,), fresnel_none bool
      dielectric, thindielectric: int_ior float, ext_ior float, specular_reflectance (3,),
                      specular_transmittance (3,)
      roughdielectric: those of dielectric, distribution, alpha (and alpha_v)
      plastic:        diffuse_reflectance (3,), specular_reflectance (3,) or None, int_ior,
                      ext_ior, nonlinear bool
      roughplastic:   those of plastic, distribution, alpha
      twosided:       no params; `nested` holds 1 or 2 BSDFDesc (front, optional back)

    textures: parameter name -> renderer.textures.Texture, for colour parameters given by a
    <texture> (params then holds the texture's mean colour).
    """
    type: str
    params: dict
    source: Source
    id: str | None = None
    nested: list["BSDFDesc"] = field(default_factory=list)
    textures: dict = field(default_factory=dict)


@dataclass
class EmitterDesc:
    """type: 'area' (inside a shape: radiance), 'point' (position, intensity),
    'constant' (radiance), 'spot' (to_world, intensity, cutoff_angle, beam_width),
    'directional' (direction, irradiance), 'envmap' (image, scale, to_world), 'projector'
    (to_world, texture: its irradiance on the plane z = 1, fov, scale)."""
    type: str
    source: Source
    radiance: np.ndarray | None = None      # area, constant
    intensity: np.ndarray | None = None     # point, spot (W/sr)
    position: np.ndarray | None = None      # point (world space)
    to_world: np.ndarray | None = None      # spot (it shines along +z), envmap: the frame
    cutoff_angle: float | None = None       # spot, degrees
    beam_width: float | None = None         # spot, degrees
    direction: np.ndarray | None = None     # directional: unit, the way the light travels
    irradiance: np.ndarray | None = None    # directional (W/m²), projector (a colour)
    image: np.ndarray | None = None         # envmap: (H, W, 3) float32 lat-long radiance
    scale: float = 1.0                      # envmap, projector
    texture: Any = None                     # spot (optional), projector (or irradiance): a
                                            # textures.Texture
    fov: float | None = None                # projector: the horizontal field of view, degrees


@dataclass
class MeshData:
    """An indexed triangle mesh in object space (from an OBJ, PLY or serialized file, or a
    tessellated shape)."""
    vertices: np.ndarray                    # (V, 3) float64, all finite
    faces: np.ndarray                       # (F, 3) int64, every index in [0, V)
    normals: np.ndarray | None = None       # (V, 3) per-vertex shading normals, or None
    uv: np.ndarray | None = None            # (V, 2) float64 texture coordinates, or None
    #: Mitsuba's mesh attributes by name: 'vertex_NAME' (V, k) or 'face_NAME' (F, k) float32
    #: (k = 1 or 3; a face's row for each of its triangles), e.g. vertex_color, face_color
    attributes: dict = field(default_factory=dict)


@dataclass
class ShapeDesc:
    """type: 'rectangle' | 'disk' | 'cube' | 'sphere' | 'obj' | 'ply'.

    sphere: `center` (3,) and `radius` in world space (to_world already folded in; a sphere
    to_world must be a uniform scale + rotation + translation).
    obj, ply: `mesh` holds the file's triangles; `face_normals` True keeps flat shading (then
    mesh.normals is None); without vn data and face_normals False the loader leaves normals
    None and `smooth_normals` True, and the compiler computes vertex normals as Mitsuba does.
    """
    type: str
    to_world: np.ndarray                    # (4, 4)
    source: Source
    bsdf: BSDFDesc | None = None            # None: Mitsuba's default diffuse 0.5
    emitter: EmitterDesc | None = None      # an 'area' emitter or None
    id: str | None = None
    flip_normals: bool = False
    center: np.ndarray | None = None
    radius: float | None = None
    mesh: MeshData | None = None
    face_normals: bool = False
    smooth_normals: bool = False


@dataclass
class SamplerDesc:
    """A <sampler>: Mitsuba's type ('independent', 'stratified', 'multijitter',
    'orthogonal', 'ldsampler'), its sample_count (already rounded as Mitsuba rounds it for
    that type) and its seed."""
    type: str = "independent"
    sample_count: int = 4
    seed: int = 0


@dataclass
class SensorDesc:
    """A camera: `type` 'perspective', 'thinlens' or 'orthographic' (camera.py). fov in
    degrees along fov_axis ('x','y','diagonal','smaller', 'larger'; None for orthographic);
    to_world is rigid (no scale) but for orthographic, whose scale sets the extent. A thin
    lens has `aperture_radius` and `focus_distance` (the distance along +z in focus).
    Film width x height, spp default (the sampler's sample_count); the film's
    reconstruction filter `rfilter` 'box' | 'gaussian' (of standard deviation
    `rfilter_stddev` pixels) | 'tent' | 'mitchell' | 'catmullrom' | 'lanczos' (their
    parameters in `rfilter_params`), and whether samples also cover a border around the film
    (`sample_border`, Mitsuba's hdrfilm). A scene file without <rfilter> gets Mitsuba's
    default gaussian; records built in code keep the box."""
    fov: float | None
    fov_axis: str
    near_clip: float
    far_clip: float
    to_world: np.ndarray
    width: int
    height: int
    spp: int
    source: Source
    rfilter: str = "box"
    rfilter_stddev: float = 0.5
    #: the other filters' parameters: tent radius, mitchell B and C, lanczos lobes
    rfilter_params: dict = field(default_factory=dict)
    sample_border: bool = False
    type: str = "perspective"
    aperture_radius: float = 0.0
    focus_distance: float | None = None
    sampler: SamplerDesc = field(default_factory=SamplerDesc)


@dataclass
class IntegratorDesc:
    """'path': max_depth (segments, -1 unlimited), rr_depth, hide_emitters.

    'direct' (Mitsuba's direct illumination integrator) keeps its emitter_samples and
    bsdf_samples (light and BSDF samples at the first vertex; shading_samples sets both),
    which become the render's light_samples and bsdf_samples (settings.Settings.resolved):
    the emitters the camera sees plus direct light at the first vertex, max_depth 2, each
    strategy weighted with c_i = n_i / Σ n_j, one with no samples off (integrator.py)."""
    max_depth: int = -1
    rr_depth: int = 5
    hide_emitters: bool = False
    type: str = "path"
    emitter_samples: int | None = None
    bsdf_samples: int | None = None


@dataclass
class SceneDescription:
    path: str
    sensor: SensorDesc
    integrator: IntegratorDesc
    shapes: list[ShapeDesc]
    emitters: list[EmitterDesc]             # the emitters outside shapes (not area ones)
    warnings: list[str] = field(default_factory=list)
