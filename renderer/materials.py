"""The BSDF kernels of a scene's materials and the groups of paths that share one: speed
machinery under the integrator (integrator.py), as wavefront.py is.

  Materials     one kernel per distinct BSDF; materials that differ only by a colour f is
                linear in share a kernel, tinted per path
  Smooth        the paths at non-delta BSDFs (where light sampling applies), by kernel
"""
from __future__ import annotations

from dataclasses import replace
from typing import NamedTuple

import numpy as np

from .bsdfs import REGISTRY, BSDFSample, make_bsdf
from .vec import cols, put_cols


class Smooth(NamedTuple):
    """The paths at non-delta BSDFs (where light sampling applies), gathered by kernel."""
    sel: slice | np.ndarray     # which paths (a slice: all of them)
    n: int
    groups: list                # [(kernel, paths)] as in Materials.groups
    parts: list                 # where each group lies within sel

    def of(self, a):
        """The entries of a (last axis) at the paths sel."""
        return cols(a, self.sel)


class Materials:
    """The BSDF kernels that the paths' materials use. Materials that differ only by their
    tint parameter (a colour that f is linear in, e.g. a diffuse reflectance) share one
    kernel, tinted per path: a Cornell box is one group of paths, not three. A textured
    tint parameter is such a colour too, looked up per path at the hit's uv (tint_at)."""

    def __init__(self, materials, bsdfs, used_materials, hemisphere):
        kernels, tints, of_material, shared = {}, [], [], set()
        #: material -> the texture of its tint parameter
        self.textures = {}
        for m, desc in enumerate(materials):
            param = None if desc is None else bsdfs[m].tint_param
            if param is not None:
                key = (desc.type, param)
                tint = np.asarray(desc.params[param], np.float32)
                if param in desc.textures:
                    self.textures[m] = desc.textures[param]
                if key not in kernels:
                    white = replace(desc, params={**desc.params, param: np.ones(3)})
                    kernels[key] = make_bsdf(white, hemisphere)
                shared.add(key)
            else:
                key = m
                tint = np.ones(3, np.float32)
                kernels[key] = bsdfs[m]
                inner = desc.nested[0] if desc is not None and len(desc.nested) == 1 else None
                if inner is not None and inner.textures:
                    # twosided around one textured BSDF: f is linear in the texture as well
                    p = REGISTRY[inner.type].tint_param
                    self.textures[m] = inner.textures[p]
                    white = replace(inner, params={**inner.params, p: np.ones(3)})
                    kernels[key] = make_bsdf(replace(desc, nested=[white]), hemisphere)
            of_material.append(list(kernels).index(key))
            tints.append(tint)
        self.kernels = list(kernels.values())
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
        used = np.unique(self.kernel_of_material[used_materials]) if used_materials else np.zeros(0, int)
        self.used = [int(k) for k in used]
        self.any_tinted = any(self.tinted[k] for k in self.used)
        self.needs_third_random = any(self.kernels[k].needs_third_random for k in self.used)

    def tint_at(self, material, uv):
        """(3, n) the tint of each path: its material's colour, or its texture at uv."""
        tint = np.take(self.tint, material, axis=1)
        for m, texture in self.textures.items():
            on = np.flatnonzero(material == m)
            if len(on):
                tint[:, on] = texture.eval(uv[:, on])
        return tint

    def groups(self, material):
        """[(kernel, paths)] for the kernels present: a slice when one kernel serves every
        path (no gathers at all)."""
        if len(self.used) == 1:
            return [(self.used[0], slice(None))]
        kernel = np.take(self.kernel_of_material, material)
        groups = []
        for k in self.used:
            idx = np.flatnonzero(kernel == k)
            if len(idx):
                groups.append((k, idx if len(idx) < len(material) else slice(None)))
        return groups

    def smooth(self, groups, n) -> Smooth | None:
        """The paths at non-delta kernels, or None if there are none."""
        smooth = [(k, idx) for k, idx in groups if not self.kernels[k].is_delta]
        if not smooth:
            return None
        if len(smooth) == len(groups):          # every path is at a smooth BSDF
            return Smooth(slice(None), n, smooth, [idx for _, idx in smooth])
        sel = np.concatenate([idx for _, idx in smooth])
        parts, start = [], 0
        for _, idx in smooth:
            parts.append(slice(start, start + len(idx)))
            start += len(idx)
        return Smooth(sel, len(sel), smooth, parts)

    def eval(self, at: Smooth, wo, wi, tint, with_pdf):
        """f·cosθ for the directions wi (3, at.n) and, with_pdf, pdf_bsdf of the same."""
        f = np.empty((3, at.n), np.float32)
        pdf = np.empty(at.n, np.float32) if with_pdf else None
        for (k, idx), part in zip(at.groups, at.parts):
            if with_pdf:
                f[:, part], pdf[part] = self.kernels[k].eval_pdf(cols(wo, idx), wi[:, part])
            else:
                f[:, part] = self.kernels[k].eval(cols(wo, idx), wi[:, part])
            if self.tinted[k]:
                f[:, part] *= cols(tint, idx)
        return f, pdf

    def sample(self, groups, wo, u1, u2, u3, tint) -> BSDFSample:
        """One BSDF sample per path, each from its own kernel (weight tinted)."""
        if len(groups) == 1 and isinstance(groups[0][1], slice):     # one kernel: no scatter
            k = groups[0][0]
            bs = self.kernels[k].sample(wo, u1, u2, u3)
            return bs._replace(weight=bs.weight * tint) if self.tinted[k] else bs
        n = wo.shape[1]
        wi, weight = np.empty_like(wo), np.empty((3, n), np.float32)
        pdf, delta, eta = np.empty(n, np.float32), np.empty(n, bool), None
        for k, idx in groups:
            bs = self.kernels[k].sample(cols(wo, idx), u1[idx], u2[idx], u3[idx])
            put_cols(wi, idx, bs.wi)
            put_cols(weight, idx, bs.weight * cols(tint, idx) if self.tinted[k] else bs.weight)
            pdf[idx] = bs.pdf
            delta[idx] = bs.delta
            if bs.eta is not None:
                if eta is None:
                    eta = np.ones(n, np.float32)
                eta[idx] = bs.eta
        return BSDFSample(wi, weight, pdf, delta, eta)
