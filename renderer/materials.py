"""The BSDF kernels of a scene's materials and the groups of paths that share one: speed
machinery under the integrator (integrator.py), as wavefront.py is.

  Materials     one kernel per distinct BSDF; materials that differ only by a colour f is
                linear in share a kernel, tinted per path; materials that differ only by
                a number the BSDF can take per path (a rough conductor's α) share one too,
                copied per bounce with the numbers of the paths at it (BSDF.with_param);
                a material with a texture on another colour (or on a number, or in a
                BSDF it holds) gets, per bounce, a copy of its kernel at the hits of the
                paths at it (BSDF.at)
  Group         the paths at one kernel, and the BSDF they use
  Smooth        the paths at non-delta BSDFs (where light sampling applies), by kernel
"""
from __future__ import annotations

from dataclasses import replace
from typing import NamedTuple

import numpy as np

from .bsdfs import BSDF, REGISTRY, BSDFSample, make_bsdf
from .vec import cols, put_cols


class Group(NamedTuple):
    """The paths at one kernel."""
    kernel: int                 # its index in Materials.kernels
    bsdf: BSDF                  # the kernel, or (textured) its copy with these paths' colours
    paths: slice | np.ndarray   # which paths (a slice: all of them)


class Smooth(NamedTuple):
    """The paths at non-delta BSDFs (where light sampling applies), gathered by kernel."""
    sel: slice | np.ndarray     # which paths (a slice: all of them)
    n: int
    groups: list[Group]         # as in Materials.groups
    parts: list                 # where each group lies within sel

    def of(self, a):
        """The entries of a (last axis) at the paths sel."""
        return cols(a, self.sel)


class Materials:
    """The BSDF kernels that the paths' materials use. Materials that differ only by their
    tint parameter (a colour that f is linear in, e.g. a diffuse reflectance) share one
    kernel, tinted per path: a Cornell box is one group of paths, not three. A textured
    tint parameter is such a colour too, looked up per path at the hit's uv (tint_at).
    A material with a texture on a colour f is not linear in (a plastic's diffuse
    reflectance, a glass's transmittance, a conductor's η), on a number (a roughness) or
    in a BSDF it holds has a kernel of its own, which groups() copies per bounce at the hits
    of the paths at it (BSDF.at)."""

    def __init__(self, materials, bsdfs, used_materials, hemisphere):
        kernels, tints, of_material, shared, per_path = {}, [], [], set(), set()
        #: material -> the texture of its tint parameter
        self.textures = {}
        #: material -> its value of its kernel's shared_param (NaN: none)
        self.param_of_material = np.full(max(len(materials), 1), np.nan)
        for m, desc in enumerate(materials):
            param = None if desc is None else bsdfs[m].tint_param
            if (sharing := shared_param_key(desc, bsdfs[m])) is not None:
                key = sharing
                tint = np.ones(3, np.float32)
                kernels.setdefault(key, bsdfs[m])
                self.param_of_material[m] = desc.params[bsdfs[m].shared_param]
            elif param is not None:
                key = (desc.type, param)
                tint = np.asarray(desc.params[param], np.float32)
                if param in desc.textures:
                    self.textures[m] = desc.textures[param]
                if key not in kernels:
                    white = replace(desc, params={**desc.params, param: np.ones(3)}, textures={})
                    kernels[key] = make_bsdf(white, hemisphere)
                shared.add(key)
            else:
                key = m
                tint = np.ones(3, np.float32)
                kernels[key] = bsdfs[m]
                textured = textured_part(desc)
                p = None if textured is None else REGISTRY[textured.type].tint_param
                if (textured is not desc and p is not None and set(textured.textures) == {p}
                        and bsdfs[m].linear_in_nested):
                    # twosided around one textured BSDF linear in it: tinted as well
                    self.textures[m] = textured.textures[p]
                    white = replace(textured, params={**textured.params, p: np.ones(3)}, textures={})
                    kernels[key] = make_bsdf(replace(desc, nested=[white]), hemisphere)
                elif kernels[key].textured:
                    per_path.add(key)
            of_material.append(list(kernels).index(key))
            tints.append(tint)
        self.kernels = list(kernels.values())
        #: the kernels with textured parameters, copied per bounce at their paths' hits
        self.per_path = {list(kernels).index(key) for key in per_path}
        self.kernel_of_material = np.array(of_material or [0], np.int32)
        self.tint = np.array(tints or [np.ones(3)], np.float32).T.copy()       # (3, M)
        #: per kernel: False when every material of it has the same tint (then it is folded
        #: into the kernel's own colour), else True: gather the tint per path
        self.tinted = []
        for k, key in enumerate(kernels):
            ms = np.flatnonzero(self.kernel_of_material == k)
            t = self.tint[:, ms]
            same = np.allclose(t, t[:, :1]) and not any(int(m) in self.textures for m in ms)
            if same and key in shared:
                self.kernels[k] = bsdfs[ms[0]]                  # one colour: no gather
            self.tinted.append(not same)
        #: the kernels whose materials differ in their shared_param: copied per bounce
        self.param_kernels = set()
        for k in range(len(self.kernels)):
            values = self.param_of_material[self.kernel_of_material == k]
            if len(values) and not np.isnan(values[0]) and np.any(values != values[0]):
                self.param_kernels.add(k)
        used = np.unique(self.kernel_of_material[used_materials]) if used_materials else np.zeros(0, int)
        self.used = [int(k) for k in used]
        self.any_tinted = any(self.tinted[k] for k in self.used)
        self.needs_third_random = any(self.kernels[k].needs_third_random for k in self.used)

    def tint_at(self, material, where):
        """(3, n) the tint of each path: its material's colour, or its texture at the hits
        `where` (textures.Where)."""
        tint = np.take(self.tint, material, axis=1)
        for m, texture in self.textures.items():
            on = np.flatnonzero(material == m)
            if len(on):
                tint[:, on] = texture.at(where.take(on))
        return tint

    def group(self, k, material, where, paths) -> Group:
        """The paths at kernel k, with the BSDF they use: the kernel, or a copy of it with
        their materials' shared_param values, or for a textured material its copy at their
        hits (BSDF.at)."""
        bsdf = self.kernels[k]
        if k in self.param_kernels:
            bsdf = bsdf.with_param(np.take(self.param_of_material, cols(material, paths)))
        if k in self.per_path:
            bsdf = bsdf.at(where.take(paths))
        return Group(k, bsdf, paths)

    def groups(self, material, where=None) -> list[Group]:
        """The groups of paths at the kernels present (where: textures.Where, the hits'
        texture coordinates and frames, for textured materials): a slice when one kernel
        serves every path (no gathers at all)."""
        if len(self.used) == 1:
            return [self.group(self.used[0], material, where, slice(None))]
        kernel = np.take(self.kernel_of_material, material)
        groups = []
        for k in self.used:
            idx = np.flatnonzero(kernel == k)
            if len(idx):
                groups.append(self.group(k, material, where, idx if len(idx) < len(material) else slice(None)))
        return groups

    def smooth(self, groups, n) -> Smooth | None:
        """The paths at non-delta kernels, or None if there are none."""
        smooth = [g for g in groups if not g.bsdf.is_delta]
        if not smooth:
            return None
        if len(smooth) == len(groups):          # every path is at a smooth BSDF
            return Smooth(slice(None), n, smooth, [g.paths for g in smooth])
        sel = np.concatenate([g.paths for g in smooth])
        parts, start = [], 0
        for g in smooth:
            parts.append(slice(start, start + len(g.paths)))
            start += len(g.paths)
        return Smooth(sel, len(sel), smooth, parts)

    def eval(self, at: Smooth, wo, wi, tint, with_pdf):
        """f·cosθ for the directions wi (3, at.n) and, with_pdf, pdf_bsdf of the same."""
        f = np.empty((3, at.n), np.float32)
        pdf = np.empty(at.n, np.float32) if with_pdf else None
        for g, part in zip(at.groups, at.parts):
            if with_pdf:
                f_g, pdf[part] = g.bsdf.eval_pdf(cols(wo, g.paths), cols(wi, part))
            else:
                f_g = g.bsdf.eval(cols(wo, g.paths), cols(wi, part))
            if self.tinted[g.kernel]:
                f_g = f_g * cols(tint, g.paths)
            put_cols(f, part, f_g)
        return f, pdf

    def sample(self, groups, wo, u1, u2, u3, tint) -> BSDFSample:
        """One BSDF sample per path, each from its own kernel (weight tinted)."""
        if len(groups) == 1 and isinstance(groups[0].paths, slice):  # one kernel: no scatter
            g = groups[0]
            bs = g.bsdf.sample(wo, u1, u2, u3)
            return bs._replace(weight=bs.weight * tint) if self.tinted[g.kernel] else bs
        n = wo.shape[1]
        wi, weight = np.empty_like(wo), np.empty((3, n), np.float32)
        pdf, delta, eta = np.empty(n, np.float32), np.empty(n, bool), None
        for g in groups:
            idx = g.paths
            bs = g.bsdf.sample(cols(wo, idx), u1[idx], u2[idx], u3[idx])
            put_cols(wi, idx, bs.wi)
            put_cols(weight, idx, bs.weight * cols(tint, idx) if self.tinted[g.kernel] else bs.weight)
            pdf[idx] = bs.pdf
            delta[idx] = bs.delta
            if bs.eta is not None:
                if eta is None:
                    eta = np.ones(n, np.float32)
                eta[idx] = bs.eta
        return BSDFSample(wi, weight, pdf, delta, eta)


def shared_param_key(desc, bsdf):
    """The kernel key of a material whose BSDF takes its shared_param per path: its type and
    every other parameter (materials equal in all of them share the kernel), or None for
    a BSDF without one, or a textured or nested material."""
    name = bsdf.shared_param
    if name is None or desc is None or desc.textures or desc.nested:
        return None
    rest = tuple(sorted((k, tuple(np.ravel(v).tolist()) if isinstance(v, np.ndarray) else v)
                        for k, v in desc.params.items() if k != name))
    return (desc.type, name, rest)


def textured_part(desc):
    """The description that holds a material's textures: the BSDF itself, or the one BSDF
    nested in it (twosided); None for an untextured material."""
    if desc is None:
        return None
    if desc.textures:
        return desc
    if len(desc.nested) == 1 and desc.nested[0].textures:
        return desc.nested[0]
    return None
