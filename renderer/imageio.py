"""Writing images: .npy (float32), .exr (OpenEXR, one layer per buffer), .png (tonemapped).

Every file is written atomically: to a temporary file in the same folder, then renamed over
the target, so an interrupted or failed write never leaves a truncated file and never
destroys an older file of the same name.

For the tests that kill a writer at the worst moment, PATHLAB_TEST_PAUSE_BEFORE_RENAME=K:FILE
makes the K-th atomic write of the process, once its temporary file is complete, write the
target's name to FILE and wait there before the rename: a deterministic moment to kill it.
"""
from __future__ import annotations

import json
import os
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

FORMATS = (".npy", ".exr", ".png")


@contextmanager
def atomic_path(path):
    """Yields a temporary path beside `path`; renames it over `path` only on success."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix or ".tmp",
                               dir=path.parent if str(path.parent) else ".")
    os.close(fd)
    try:
        yield tmp
        # mkstemp makes the file private (0600): give it the mode a plain open() would
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        _test_pause(path)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


_writes = 0


def _test_pause(path: Path, seconds: float = 60.0):
    """The test-only pause point between 'written to the temporary file' and 'renamed'."""
    global _writes
    pause = os.environ.get("PATHLAB_TEST_PAUSE_BEFORE_RENAME")
    if not pause:
        return
    _writes += 1
    k, _, marker = pause.partition(":")
    if _writes == int(k):
        with open(marker, "w") as f:
            f.write(path.name + "\n")
        time.sleep(seconds)


def tonemap(image, exposure: float = 0.0):
    """Linear RGB → 8-bit sRGB after scaling by 2^exposure (clamped)."""
    x = np.clip(np.asarray(image, np.float32) * np.float32(2.0 ** exposure), 0, 1)
    srgb = np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)
    return np.round(srgb * 255).astype(np.uint8)


def save_image(path, image, layers: dict | None = None, exposure: float = 0.0):
    """Write (H, W, 3) linear RGB by extension; .exr also stores `layers` (name → (H, W, 3))."""
    path = Path(path)
    ext = path.suffix.lower()
    if ext not in FORMATS:
        raise ValueError(f"unknown image format {ext!r} for {path}: use one of {', '.join(FORMATS)}")
    image = np.ascontiguousarray(image, np.float32)
    with atomic_path(path) as tmp:
        if ext == ".npy":
            with open(tmp, "wb") as f:
                np.save(f, image)
        elif ext == ".png":
            from PIL import Image
            Image.fromarray(tonemap(image, exposure), "RGB").save(tmp, format="PNG")
        else:
            import OpenEXR
            channels = {"RGB": image}
            for name, layer in (layers or {}).items():
                layer = np.ascontiguousarray(layer, np.float32)
                for c, ch in zip("RGB", np.moveaxis(layer, -1, 0)):
                    channels[f"{name}.{c}"] = np.ascontiguousarray(ch)
            header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
            with OpenEXR.File(header, channels) as f:
                f.write(tmp)


def read_exr(path) -> dict:
    """name → (H, W, 3) float32 for every RGB layer of an EXR written by save_image."""
    import OpenEXR
    with OpenEXR.File(str(path)) as f:
        return {name: np.array(ch.pixels) for name, ch in f.channels().items()}


def save_json(path, data):
    with atomic_path(path) as tmp:
        with open(tmp, "w") as f:
            json.dump(data, f, indent=1, default=_jsonable)
            f.write("\n")


def _jsonable(x):
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, Path):
        return str(x)
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")
