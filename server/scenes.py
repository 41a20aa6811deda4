"""The scenes a server may show: a listing of its scene folders, loaded on demand and cached.

A page names a scene; only names in the listing are accepted, so no path from a page ever
reaches the filesystem. References (converged images) are looked up beside the scenes
(``references/NAME.npy``); the built-in scenes and theirs are where pathlab.resources says.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pathlab import resources
from renderer import load_scene

from .protocol import SCENE_NAME

BUILTIN_SCENES = resources.scenes_dir()
MAX_DOWNSAMPLED = 8         # box-filtered references kept per scene (the oldest goes first)


@dataclass
class SceneEntry:
    name: str
    path: Path
    reference_paths: tuple[Path, ...]
    _scene: object = None
    _reference: np.ndarray | None = None
    _reference_loaded: bool = False
    _downsampled: dict = field(default_factory=dict)
    _scene_lock: threading.Lock = field(default_factory=threading.Lock)
    _reference_lock: threading.Lock = field(default_factory=threading.Lock)

    @property
    def has_reference(self) -> bool:
        return any(p.is_file() for p in self.reference_paths)

    def scene(self):
        """The compiled scene (loaded once; raises SceneError)."""
        with self._scene_lock:
            if self._scene is None:
                self._scene = load_scene(str(self.path))
            return self._scene

    def reference(self, width: int, height: int) -> np.ndarray | None:
        """The converged image at width x height, box-filtered down from the stored one when
        the resolution divides it (the box filter makes that exact), else None."""
        with self._reference_lock:
            if not self._reference_loaded:
                self._reference_loaded = True
                self._reference = _load_reference(self.reference_paths)
            ref = self._reference
            if ref is None:
                return None
            if (width, height) not in self._downsampled:
                small = downsample(ref, width, height)
                if small is None:
                    return None     # not cached: a page may ask for any of a million sizes
                if len(self._downsampled) >= MAX_DOWNSAMPLED:
                    self._downsampled.pop(next(iter(self._downsampled)))
                self._downsampled[width, height] = small
            return self._downsampled[width, height]


def _load_reference(paths) -> np.ndarray | None:
    for p in paths:
        if p.is_file():
            try:
                a = np.load(p, allow_pickle=False)
            except (OSError, ValueError):
                continue
            if a.ndim == 3 and a.shape[2] == 3 and np.issubdtype(a.dtype, np.floating):
                return a.astype(np.float32)
    return None


def downsample(ref: np.ndarray, width: int, height: int) -> np.ndarray | None:
    H, W, _ = ref.shape
    if (W, H) == (width, height):
        return ref
    if W % width or H % height or W // width != H // height:
        return None
    f = W // width
    return ref.reshape(height, f, width, f, 3).mean(axis=(1, 3), dtype=np.float64).astype(np.float32)


class SceneCatalog:
    def __init__(self, scene_dirs=None):
        builtin = scene_dirs is None
        dirs = [BUILTIN_SCENES] if builtin else [Path(d) for d in scene_dirs]
        self.dirs = [d.resolve() for d in dirs]
        self.entries: dict[str, SceneEntry] = {}
        for d in self.dirs:
            if not d.is_dir():
                continue
            for path in sorted(d.glob("*.xml")):
                name = path.stem
                if not SCENE_NAME.match(name) or name in self.entries or not path.is_file():
                    continue
                refs = (d / "references" / f"{name}.npy",)
                self.entries[name] = SceneEntry(name, path, refs)

    def names(self) -> list[str]:
        return list(self.entries)

    def get(self, name: str) -> SceneEntry | None:
        if not isinstance(name, str) or not SCENE_NAME.match(name):
            return None
        return self.entries.get(name)

    def listing(self) -> list[dict]:
        return [{"name": e.name, "has_reference": e.has_reference} for e in self.entries.values()]
