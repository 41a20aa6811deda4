"""The scenes a server may show: a listing of its scene folders, loaded on demand and cached.

A page names a scene; only names in the listing are accepted, so no path from a page ever
reaches the filesystem. References (converged images) are looked up beside the scenes
(``references/NAME.npy``); the built-in scenes and theirs are where pathlab.resources says.

Compiled scenes are kept in a SceneCache, keyed by what they were made from (the scene
file's bytes, the defaults, and the size and modification time of each file it names), so
that a scene is parsed once however many renders show it, and parsed again when its files
change; the cache holds at most max_bytes of scenes (the least recently used go first).
"""
from __future__ import annotations

import hashlib
import os
import re
import threading
import weakref
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pathlab import resources
from renderer import (Render, SceneError, Settings, SettingsError, load_scene, scene_parameters,
                      start_workers)

from .protocol import SCENE_NAME

BUILTIN_SCENES = resources.scenes_dir()
MAX_DOWNSAMPLED = 8         # box-filtered references kept per scene (the oldest goes first)
# a scene's title: the start of the comment that opens its file, up to a colon ("Cornell box: ...")
TITLE = re.compile(r"<!--\s*([^:\n<>]{1,60}?)\s*:")


MAX_SCENE_BYTES = 2 << 30      # the scenes a server's cache keeps, at most (and at least one)
#: what the Embree BVH of a triangle takes beside the scene's arrays, about (measured on the
#: cairn of bench/cairn.py: 237 MB for 1.97 M triangles)
BVH_BYTES_PER_TRIANGLE = 128
#: the values of a scene file's attributes that may name a file it reads
_NAMED = re.compile(rb'(?:value|filename)\s*=\s*"([^"]+)"')


def scene_key(path, defaults=None, confine=None) -> str:
    """What a compiled scene depends on: the bytes of its file, the defaults, the folder it
    is confined to, and the size and modification time of every file that an attribute of
    it names (its meshes, images, included files), relative to its folder or absolute."""
    path = Path(path)
    data = path.read_bytes()
    h = hashlib.sha256(data)
    h.update(repr(str(confine)).encode())
    h.update(repr(sorted((str(k), str(v)) for k, v in (defaults or {}).items())).encode())
    for name in sorted(set(_NAMED.findall(data))):
        try:
            st = (path.parent / os.fsdecode(name)).stat()
        except (OSError, ValueError):
            continue
        h.update(b"\0%s\0%d\0%d" % (name, st.st_size, st.st_mtime_ns))
    return h.hexdigest()


def scene_bytes(scene) -> int:
    """The memory a compiled scene holds, about: its numpy arrays (found through its
    attributes, two levels down) and its BVH."""
    seen, total = set(), 0

    def walk(x, depth):
        nonlocal total
        if id(x) in seen:
            return
        seen.add(id(x))
        if isinstance(x, np.ndarray):
            total += x.nbytes
        elif depth < 3 and isinstance(x, (list, tuple)):
            for y in x:
                walk(y, depth + 1)
        elif depth < 3 and isinstance(x, dict):
            for y in x.values():
                walk(y, depth + 1)
        elif depth < 3 and hasattr(x, "__dict__") and not isinstance(x, type):
            for y in vars(x).values():
                walk(y, depth + 1)
    walk(scene, 0)
    return total + BVH_BYTES_PER_TRIANGLE * int(getattr(scene, "n_triangles", 0))


def prepare(scene):
    """Make the renderer's tables of the scene's materials now, while the scene loads, not in
    the first slice of its first render (a rough plastic's coating tables take about 0.3 s;
    they are made once per process), then start the render workers that hold the scene
    (renderer.start_workers: forks of this process, which inherit it and those tables), so
    that a page's first frame waits for neither."""
    with Render(scene, Settings(width=1, height=1, threads=1), parallel="threads"):
        pass
    start_workers(scene)


class SceneCache:
    """Compiled scenes by scene_key: a scene is loaded once (one load at a time per key; a
    SceneError is raised to every caller and not kept) and kept while the cache holds at
    most max_bytes of scenes, the least recently used dropped first (the last one loaded is
    always kept). A dropped scene that a render still holds is found again without a load."""

    def __init__(self, max_bytes: int = MAX_SCENE_BYTES):
        self.max_bytes = max_bytes
        self.loads = 0                  # scenes compiled, for the status and the tests
        self._kept: OrderedDict = OrderedDict()          # key -> (scene, bytes)
        self._alive = weakref.WeakValueDictionary()      # key -> scene, while anyone holds it
        self._lock = threading.Lock()
        self._loading: dict = {}                         # key -> lock of the load under way

    def get(self, path, defaults=None, confine=None):
        key = scene_key(path, defaults, confine)
        with self._lock:
            scene = self._hit(key)
            if scene is not None:
                return scene
            lock = self._loading.setdefault(key, threading.Lock())
        with lock:
            with self._lock:
                scene = self._hit(key)
            if scene is None:
                try:
                    scene = load_scene(str(path), dict(defaults) if defaults else None, confine)
                    prepare(scene)
                finally:
                    with self._lock:
                        self._loading.pop(key, None)
                size = scene_bytes(scene)
                with self._lock:
                    self.loads += 1
                    self._keep(key, scene, size)
            return scene

    def _hit(self, key):
        if key in self._kept:
            self._kept.move_to_end(key)
            return self._kept[key][0]
        scene = self._alive.get(key)
        if scene is not None:                   # dropped, but a render still holds it
            self._keep(key, scene, scene_bytes(scene))
        return scene

    def _keep(self, key, scene, size):
        self._kept[key] = (scene, size)
        self._kept.move_to_end(key)
        self._alive[key] = scene
        while len(self._kept) > 1 and sum(b for _, b in self._kept.values()) > self.max_bytes:
            self._kept.popitem(last=False)

    @property
    def bytes(self) -> int:
        with self._lock:
            return sum(b for _, b in self._kept.values())


@dataclass
class SceneEntry:
    name: str
    path: Path
    reference_paths: tuple[Path, ...]
    cache: SceneCache = field(default_factory=SceneCache)
    _reference: np.ndarray | None = None
    _reference_loaded: bool = False
    _downsampled: dict = field(default_factory=dict)
    _reference_lock: threading.Lock = field(default_factory=threading.Lock)
    _parameters: tuple | None = None        # (the file's mtime, its Parameters)
    #: a scene opened from a page (server/uploads.py): the folder it may read files from
    confine: Path | None = None
    #: what to call it without a title of its own (an opened file's name)
    shown_name: str | None = None

    @property
    def title(self) -> str:
        """What the page calls the scene: its file's title, else its name in words."""
        try:
            with open(self.path, encoding="utf-8", errors="replace") as f:
                head = f.read(4096)
        except OSError:
            head = ""
        m = TITLE.search(head[:head.find("<scene") if "<scene" in head else len(head)])
        return m.group(1) if m else (self.shown_name or self.name.replace("_", " ").capitalize())

    @property
    def has_reference(self) -> bool:
        return any(p.is_file() for p in self.reference_paths)

    def scene(self, parameters: dict | None = None):
        """The compiled scene with `parameters` (checked values of its <default>s) instead of
        the file's (from the catalog's cache: loaded once while its files are unchanged;
        raises SceneError)."""
        return self.cache.get(self.path, parameters or None, self.confine)

    def parameters(self) -> list:
        """The file's <default> parameters (renderer.scene_parameters), read again when the
        file changes; none for a file that does not parse (its render says why)."""
        try:
            stamp = self.path.stat().st_mtime_ns
        except OSError:
            return []
        if self._parameters is None or self._parameters[0] != stamp:
            try:
                self._parameters = (stamp, scene_parameters(self.path))
            except SceneError:
                self._parameters = (stamp, [])
        return self._parameters[1]

    def check_parameters(self, values: dict) -> dict[str, str]:
        """What a page asks of the parameters, checked: name -> the text substituted, those
        equal to the file's default left out (so that equal scenes share their renders).
        ValueError names the first that is unknown or out of its range."""
        known = {p.name: p for p in self.parameters()}
        out = {}
        for name, value in sorted(values.items()):
            p = known.get(name)
            if p is None:
                raise ValueError(f"the scene {self.name} has no parameter {name[:32]!r}"
                                 + (f"; it has {', '.join(known)}" if known else ""))
            try:
                text = p.check(value)
                if text != p.check(p.value) and text != p.value:
                    out[name] = text
            except SettingsError as e:
                if p.kind == "text" or value != p.value:
                    raise ValueError(str(e)) from None
        return out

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
    def __init__(self, scene_dirs=None, max_scene_bytes: int = MAX_SCENE_BYTES):
        self.cache = SceneCache(max_scene_bytes)
        builtin = scene_dirs is None
        dirs = [BUILTIN_SCENES] if builtin else [Path(d) for d in scene_dirs]
        self.dirs = [d.resolve() for d in dirs]
        self.entries: dict[str, SceneEntry] = {}
        self.opened = None          # server.uploads.Uploads: the scenes pages opened, unlisted
        for d in self.dirs:
            if not d.is_dir():
                continue
            for path in sorted(d.glob("*.xml")):
                name = path.stem
                if not SCENE_NAME.match(name) or name in self.entries or not path.is_file():
                    continue
                refs = (d / "references" / f"{name}.npy",)
                self.entries[name] = SceneEntry(name, path, refs, self.cache)

    def names(self) -> list[str]:
        return list(self.entries)

    def get(self, name: str) -> SceneEntry | None:
        if not isinstance(name, str) or not SCENE_NAME.match(name):
            return None
        return self.entries.get(name) or self.get_opened(name)

    def get_opened(self, name: str) -> SceneEntry | None:
        """A scene opened from a page (by the name only that page and its class know)."""
        return self.opened.get(name) if self.opened is not None and SCENE_NAME.match(name or "") else None

    def listing(self) -> list[dict]:
        return [describe(e) for e in self.entries.values()]


def describe(entry: SceneEntry) -> dict:
    """A scene as the page lists it: name, title, whether it has a reference, its parameters."""
    return {"name": entry.name, "title": entry.title, "has_reference": entry.has_reference,
            "parameters": [p.to_json() for p in entry.parameters()]}
