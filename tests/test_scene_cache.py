"""The server's scene cache (server/scenes.py): a scene is parsed once however many renders
show it, again when its file, a file it names or the defaults change, and the cache holds a
bounded memory of scenes."""
from __future__ import annotations

import gc
import os
import shutil
import threading

import pytest

from server import scenes as scenes_module
from server.scenes import SceneCache, SceneCatalog, scene_bytes

from common import SCENES


@pytest.fixture
def loads(monkeypatch):
    """Count the scenes compiled through server.scenes."""
    calls = []
    real = scenes_module.load_scene

    def counted(path, defaults=None, confine=None):
        calls.append((os.path.basename(path), defaults))
        return real(path, defaults, confine)
    monkeypatch.setattr(scenes_module, "load_scene", counted)
    return calls


@pytest.fixture
def folder(tmp_path):
    """A scene folder: the textured test scene and its meshes and images, copied."""
    src = SCENES / "tests"
    shutil.copy(src / "textured.xml", tmp_path)
    for sub in ("meshes", "textures"):
        shutil.copytree(src / sub, tmp_path / sub)
    return tmp_path


def test_a_scene_is_parsed_once_for_every_render_and_caller(loads, folder):
    cache = SceneCache()
    got = []
    threads = [threading.Thread(target=lambda: got.append(cache.get(folder / "textured.xml")))
               for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(loads) == 1 and len({id(s) for s in got}) == 1
    assert cache.get(folder / "textured.xml") is got[0] and cache.loads == 1


def test_a_changed_file_or_defaults_mean_another_scene(loads, folder):
    cache = SceneCache()
    path = folder / "textured.xml"
    first = cache.get(path)
    assert cache.get(path, {"spp": "4"}) is not first            # other defaults
    text = path.read_text()
    path.write_text(text.replace("<scene", "<!-- edited -->\n<scene", 1))
    edited = cache.get(path)
    assert edited is not first
    mesh = next(p for p in (folder / "meshes").iterdir() if p.name in text)
    st = mesh.stat()
    os.utime(mesh, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))  # a named file changed
    assert cache.get(path) is not edited
    assert len(loads) == 4
    assert cache.get(path) is cache.get(path) and len(loads) == 4


def test_the_cache_keeps_a_bounded_memory_of_scenes(loads):
    box, plates = SCENES / "cbox.xml", SCENES / "veach_mis.xml"
    cache = SceneCache()
    one = scene_bytes(cache.get(box))
    cache = SceneCache(max_bytes=one + scene_bytes(cache.get(plates)) - 1)
    a = cache.get(box)
    b = cache.get(plates)           # both do not fit: the box, least recently used, goes
    assert cache.bytes <= cache.max_bytes and cache.get(plates) is b
    n = len(loads)
    assert cache.get(box) is a and len(loads) == n     # still held (here): found, not parsed
    del a
    gc.collect()
    cache.get(plates)                                   # the box goes again, now unheld
    cache.get(box)
    assert len(loads) == n + 1


def test_one_scene_is_kept_even_past_the_bound(loads):
    cache = SceneCache(max_bytes=1)
    a = id(cache.get(SCENES / "cbox.xml"))
    gc.collect()
    assert id(cache.get(SCENES / "cbox.xml")) == a and len(loads) == 1


def test_the_catalog_shares_one_cache(loads):
    catalog = SceneCatalog([SCENES])
    assert catalog.get("cbox").scene() is catalog.get("cbox").scene() and len(loads) == 1
    assert catalog.get("cbox").cache is catalog.cache is catalog.get("veach_mis").cache
