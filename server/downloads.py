"""Files a page asked the server to make (a pane's render as OpenEXR), kept a short while for
the page to fetch once from ``GET /api/download/{token}``. The store is bounded in count and
bytes: the oldest file goes first."""
from __future__ import annotations

import secrets
import tempfile
import threading
import time
from collections import OrderedDict
from pathlib import Path

from renderer import imageio

KEEP_SECONDS = 120
MAX_FILES = 16
MAX_BYTES = 256 << 20


def exr_bytes(mean, stderr) -> bytes:
    """Linear RGB and its standard error (a layer 'stderr') as an OpenEXR file, float32."""
    with tempfile.TemporaryDirectory(prefix="pathlab-save-") as tmp:
        path = Path(tmp) / "pane.exr"
        imageio.save_image(path, mean, layers={"stderr": stderr})
        return path.read_bytes()


class Downloads:
    def __init__(self):
        self.lock = threading.Lock()
        self.files: OrderedDict[str, tuple[str, str, bytes, float]] = OrderedDict()

    def put(self, filename: str, media_type: str, data: bytes) -> str:
        token = secrets.token_urlsafe(16)
        with self.lock:
            self._expire(time.monotonic())
            self.files[token] = (filename, media_type, data, time.monotonic() + KEEP_SECONDS)
            while len(self.files) > MAX_FILES or sum(len(f[2]) for f in self.files.values()) > MAX_BYTES:
                self.files.popitem(last=False)
        return token

    def get(self, token: str):
        """(filename, media type, bytes), or None when there is no such file (any more)."""
        with self.lock:
            self._expire(time.monotonic())
            entry = self.files.get(token)
        return None if entry is None else entry[:3]

    def _expire(self, now: float):
        for token in [t for t, f in self.files.items() if f[3] < now]:
            del self.files[token]
