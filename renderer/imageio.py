"""Writing images: .npy (float32), .exr (OpenEXR, one layer per buffer), .png (tonemapped);
reading Radiance .hdr (RGBE) images, for environment maps.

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

__all__ = ["FORMATS", "atomic_path", "tonemap", "save_image", "read_exr", "save_json", "is_rgbe",
           "read_rgbe"]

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
        # The marker appears whole (written, then renamed) so the test never reads it half-made.
        with open(marker + ".tmp", "w") as f:
            f.write(path.name + "\n")
        os.replace(marker + ".tmp", marker)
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


# ============================================================ Radiance .hdr (RGBE) ==

#: the first bytes of a Radiance picture
RGBE_MAGIC = (b"#?RADIANCE", b"#?RGBE")
#: at most this many pixels in an .hdr file (16 M) and per side, and bytes in the file
RGBE_MAX_PIXELS, RGBE_MAX_SIDE, RGBE_MAX_BYTES = 1 << 24, 16384, 256 * 1024 * 1024


def is_rgbe(head: bytes) -> bool:
    """Whether a file's first bytes are a Radiance picture's."""
    return head.startswith(RGBE_MAGIC)


def read_rgbe(path) -> np.ndarray:
    """A Radiance .hdr file -> (H, W, 3) float32 linear RGB, row 0 at the top.

    Each pixel is a shared exponent e and three mantissas m: value = m · 2^(e − 136)
    (0 where e = 0), as Mitsuba's reader decodes it. Scanlines are flat or in the
    adaptive run-length encoding (2, 2, width, then each channel in runs: a count byte
    c > 128 repeats the next byte c − 128 times, else c literal bytes follow). Only the
    standard orientation '-Y H +X W' is read. Raises ValueError for a malformed file."""
    size = os.path.getsize(path)
    if size > RGBE_MAX_BYTES:
        raise ValueError(f"the file is {size >> 20} MiB (at most {RGBE_MAX_BYTES >> 20} MiB)")
    with open(path, "rb") as f:
        data = f.read()
    if not is_rgbe(data):
        raise ValueError("not a Radiance picture (no #?RADIANCE line)")
    pos = 0
    while True:                                       # the header ends at an empty line
        end = data.find(b"\n", pos)
        if end < 0:
            raise ValueError("the header does not end")
        line = data[pos:end].strip()
        pos = end + 1
        if not line:
            break
        if line.startswith(b"FORMAT=") and line != b"FORMAT=32-bit_rle_rgbe":
            raise ValueError(f"pixel format {line[7:].decode('latin-1')!r} is not read "
                             f"(only 32-bit_rle_rgbe)")
    end = data.find(b"\n", pos)
    parts = data[pos:end if end >= 0 else len(data)].split()
    if len(parts) != 4 or parts[0] != b"-Y" or parts[2] != b"+X" or \
            not parts[1].isdigit() or not parts[3].isdigit():
        raise ValueError("the resolution line is not '-Y height +X width'")
    h, w = int(parts[1]), int(parts[3])
    if not (0 < h <= RGBE_MAX_SIDE and 0 < w <= RGBE_MAX_SIDE and h * w <= RGBE_MAX_PIXELS):
        raise ValueError(f"the image is {w}x{h} pixels (at most {RGBE_MAX_SIDE} a side and "
                         f"{RGBE_MAX_PIXELS >> 20} M pixels)")
    body = np.frombuffer(data, np.uint8, offset=end + 1 if end >= 0 else len(data))
    rgbe = np.empty((h, w, 4), np.uint8)
    at = 0
    for y in range(h):
        head = body[at:at + 4]
        if len(head) < 4:
            raise ValueError(f"the file ends at scanline {y} of {h}")
        if 8 <= w < 0x8000 and head[0] == 2 and head[1] == 2 and not head[2] & 0x80:
            if (int(head[2]) << 8 | int(head[3])) != w:
                raise ValueError(f"scanline {y} has the wrong width")
            at += 4
            for c in range(4):
                x = 0
                while x < w:
                    if at >= len(body):
                        raise ValueError(f"the file ends at scanline {y} of {h}")
                    count = int(body[at])
                    run = count > 128
                    count -= 128 * run
                    if at + 1 + (1 if run else count) > len(body):
                        raise ValueError(f"the file ends at scanline {y} of {h}")
                    if count == 0 or x + count > w:
                        raise ValueError(f"a run overflows scanline {y}")
                    if run:
                        rgbe[y, x:x + count, c] = body[at + 1]
                        at += 2
                    else:
                        rgbe[y, x:x + count, c] = body[at + 1:at + 1 + count]
                        at += 1 + count
                    x += count
        else:                                         # a flat scanline
            row = body[at:at + 4 * w]
            if len(row) < 4 * w:
                raise ValueError(f"the file ends at scanline {y} of {h}")
            if np.any((row[0::4] == 1) & (row[1::4] == 1) & (row[2::4] == 1)):
                raise ValueError("old-style run-length encoding is not read")
            rgbe[y] = row.reshape(w, 4)
            at += 4 * w
    e = rgbe[..., 3].astype(np.int32)
    scale = np.where(e > 0, np.ldexp(1.0, e - 136), 0.0)
    return (rgbe[..., :3] * scale[..., None]).astype(np.float32)
