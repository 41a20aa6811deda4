"""Scenes a page opens from its own files: one scene file, or a zip of a scene file with its
meshes and textures, capped in size (ServerConfig.max_upload_mib).

    POST /api/scenes/open?filename=NAME.xml|NAME.zip     body: the file's bytes

An opened scene is kept in a folder of its own under a temporary folder of the server, and
loaded there with the same loader and limits as any scene (the hostile-input corpus,
tests/corpus, is refused with the loader's message), confined to that folder: it may name
no file outside it (renderer.load_scene's confine). It is listed to no other page: its name,
``upload-`` and 16 random hex digits, is the page's to use, and a class that follows the
page is told it. The server keeps MAX_OPENED of them (the oldest goes first, with its
folder) and removes them all when it stops.

Who may open one (ServerConfig.scene_uploads): ``loopback`` (the default), pages opened from
the server's own machine only; ``all``; ``none``.
"""
from __future__ import annotations

import io
import os
import re
import secrets
import shutil
import tempfile
import threading
import zipfile
from collections import OrderedDict
from pathlib import Path, PurePosixPath

from renderer import SceneError

from .config import UPLOAD_MODES  # noqa: F401  (its home; app.py checks against it)
from .scenes import SceneEntry

MAX_OPENED = 32               # scenes opened from pages, kept at once
MAX_ZIP_FILES = 512           # files in a zip
MAX_UNPACKED_FACTOR = 8       # a zip unpacks to at most this many times the upload's cap


class UploadError(Exception):
    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status = status
        self.message = message


def safe_member(name: str) -> PurePosixPath | None:
    """A zip member's path inside the scene's folder, or None for one that would leave it (an
    absolute path, '..', a drive) or is a folder."""
    p = PurePosixPath(name.replace("\\", "/"))
    if name.endswith(("/", "\\")) or p.is_absolute() or ".." in p.parts or ":" in name or not p.parts:
        return None
    return p


class Uploads:
    """The scenes pages opened, by name, each in its folder under one temporary folder."""

    def __init__(self, catalog, max_bytes: int):
        self.catalog = catalog
        self.max_bytes = max_bytes
        self.root: Path | None = None
        self.entries: OrderedDict[str, SceneEntry] = OrderedDict()
        self.lock = threading.Lock()

    def _folder(self) -> Path:
        if self.root is None:
            self.root = Path(tempfile.mkdtemp(prefix="pathlab-opened-"))
        name = "upload-" + secrets.token_hex(8)
        folder = self.root / name
        folder.mkdir()
        return folder

    def open(self, filename: str, data: bytes) -> SceneEntry:
        """Unpack, load and keep a scene a page sent (UploadError: why not)."""
        if self.max_bytes <= 0:
            raise UploadError(403, "this server opens no scenes from pages (--max-upload 0)")
        if len(data) > self.max_bytes:
            raise UploadError(413, f"the file is {len(data) / 2**20:.1f} MiB; this server opens "
                                   f"scenes of at most {self.max_bytes / 2**20:g} MiB")
        lower = filename.lower()
        if not lower.endswith((".xml", ".zip")):
            raise UploadError(400, "open a Mitsuba 3 scene file (.xml) or a zip of one with its "
                                   "meshes and textures (.zip)")
        folder = self._folder()
        try:
            scene_file = (self._unzip(data, folder) if lower.endswith(".zip")
                          else self._write(data, folder, filename))
            entry = SceneEntry(folder.name, scene_file, (), self.catalog.cache, confine=folder,
                               shown_name=Path(filename).stem[:60] or "scene")
            entry.scene()                   # parsed and compiled now: its errors are the answer
        except SceneError as e:
            shutil.rmtree(folder, ignore_errors=True)
            raise UploadError(400, str(e).replace(str(folder) + os.sep, "")[:500]) from None
        except UploadError:
            shutil.rmtree(folder, ignore_errors=True)
            raise
        except Exception as e:              # a bug must not take the server down
            shutil.rmtree(folder, ignore_errors=True)
            raise UploadError(400, f"the scene could not be read: {type(e).__name__}: {e}"[:300]) from None
        with self.lock:
            self.entries[entry.name] = entry
            while len(self.entries) > MAX_OPENED:
                _, old = self.entries.popitem(last=False)
                shutil.rmtree(old.path.parent, ignore_errors=True)
        return entry

    def get(self, name: str) -> SceneEntry | None:
        with self.lock:
            return self.entries.get(name)

    @staticmethod
    def _write(data: bytes, folder: Path, filename: str) -> Path:
        """The scene file under its own name (letters, digits, '.', '_' and '-' kept), so that
        the loader's messages name it."""
        stem = re.sub(r"[^A-Za-z0-9._-]", "_", PurePosixPath(filename.replace("\\", "/")).name)[:80]
        path = folder / (stem if stem.lower().endswith(".xml") and stem[0] not in "._" else "scene.xml")
        path.write_bytes(data)
        return path

    def _unzip(self, data: bytes, folder: Path) -> Path:
        try:
            z = zipfile.ZipFile(io.BytesIO(data))
            members = z.infolist()
        except (zipfile.BadZipFile, OSError, ValueError) as e:
            raise UploadError(400, f"not a zip file: {e}") from None
        if len(members) > MAX_ZIP_FILES:
            raise UploadError(400, f"the zip holds {len(members)} files; at most {MAX_ZIP_FILES}")
        budget = self.max_bytes * MAX_UNPACKED_FACTOR
        if sum(m.file_size for m in members) > budget:
            raise UploadError(413, f"the zip unpacks to more than {budget / 2**20:g} MiB")
        scenes = []
        written = 0
        for m in members:
            if m.is_dir():
                continue
            p = safe_member(m.filename)
            if p is None:
                raise UploadError(400, f"the zip's file {m.filename[:80]!r} would land outside its folder")
            target = folder.joinpath(*p.parts)
            target.parent.mkdir(parents=True, exist_ok=True)
            try:
                with z.open(m) as src, open(target, "wb") as dst:
                    while chunk := src.read(1 << 20):
                        written += len(chunk)
                        if written > budget:           # the sizes the zip claims were false
                            raise UploadError(413, f"the zip unpacks to more than {budget / 2**20:g} MiB")
                        dst.write(chunk)
            except (zipfile.BadZipFile, OSError, RuntimeError, ValueError, EOFError) as e:
                raise UploadError(400, f"the zip's file {m.filename[:80]!r} cannot be read: {e}") from None
            if p.suffix.lower() == ".xml":
                scenes.append((len(p.parts), str(p), target))
        if not scenes:
            raise UploadError(400, "the zip holds no scene file (.xml)")
        tops = [s for s in scenes if s[0] == min(s[0] for s in scenes)]
        if len(tops) > 1:
            # the others may be included: the scene is the one no other names
            texts = {t: t.read_bytes() for _, _, t in scenes}
            named = [t for _, _, t in tops if not any(t.name.encode() in texts[o] for _, _, o in scenes if o != t)]
            if len(named) != 1:
                raise UploadError(400, "the zip holds several scene files at its top: "
                                       + ", ".join(s[1] for s in tops[:5]) + "; put one there")
            return named[0]
        return tops[0][2]

    def close(self):
        if self.root is not None:
            shutil.rmtree(self.root, ignore_errors=True)
            self.root = None
