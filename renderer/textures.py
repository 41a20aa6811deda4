"""Textures: a colour that varies over a surface, looked up at the hit's (u, v).

One interface, `eval(uv) -> (3, n) float32` for uv (2, n) float32, as Mitsuba 3 defines
its two most used textures:

  bitmap        an image; (u', v', 1) = to_uv · (u, v, 1), then texel coordinates
                x = u'·W, y = v'·H with row 0 the image's top row (v' = 0 is the top).
                Bilinear:  x − ½, y − ½ split into texel (i, j) and weights (fx, fy),
                  c = (1−fy)·((1−fx)·t[i,j] + fx·t[i+1,j]) + fy·((1−fx)·t[i,j+1] + fx·t[i+1,j+1]);
                nearest:  t[⌊x⌋, ⌊y⌋]. Texel indices outside the image wrap (repeat),
                mirror, or clamp to the edge. 8-bit images are sRGB-encoded and decoded
                to linear values once, at load (`raw` keeps the stored numbers); EXR
                images are linear already.
  checkerboard  color0 where (frac u' > ½) == (frac v' > ½), else color1.

`mean` is the texture's average colour, what a renderer shows where it cannot look the
texture up. to_uv comes from a 4x4 <transform>: its z row and column are dropped, leaving
the 3x3 affine map of the (u, v) plane, as Mitsuba does.
"""
from __future__ import annotations

import os

import numpy as np

from .errors import SceneError

#: at most this many texels in one image (16 M: 192 MiB as float32 RGB), and per side
MAX_TEXELS = 1 << 24
MAX_SIDE = 16384
MAX_FILE_BYTES = 256 * 1024 * 1024

WRAP_MODES = ("repeat", "mirror", "clamp")
FILTER_TYPES = ("bilinear", "nearest")

_PNG, _JPEG, _EXR = b"\x89PNG\r\n\x1a\n", b"\xff\xd8\xff", b"\x76\x2f\x31\x01"


def srgb_to_linear(c):
    """The sRGB decoding curve (IEC 61966-2-1): c/12.92 up to 0.04045, else
    ((c + 0.055)/1.055)^2.4, for c in [0, 1]."""
    c = np.asarray(c, np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


#: 8-bit code -> linear value
SRGB_LUT = srgb_to_linear(np.arange(256) / 255.0).astype(np.float32)


def uv_matrix(to_uv: np.ndarray) -> np.ndarray:
    """The 3x3 affine map of (u, v, 1) from a 4x4 transform (its z row and column dropped)."""
    keep = [0, 1, 3]
    return np.asarray(to_uv, np.float64)[np.ix_(keep, keep)]


def apply_uv(m: np.ndarray, uv: np.ndarray):
    """(u', v') = the first two rows of m · (u, v, 1), float32."""
    m = m.astype(np.float32)
    with np.errstate(over="ignore", invalid="ignore"):   # a huge to_uv: ±inf (see Bitmap)
        u = m[0, 0] * uv[0] + m[0, 1] * uv[1] + m[0, 2]
        v = m[1, 0] * uv[0] + m[1, 1] * uv[1] + m[1, 2]
    return u, v


class Texture:
    """A colour over the surface: eval(uv (2, n)) -> (3, n) float32; mean (3,) float64."""
    mean: np.ndarray

    def eval(self, uv: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class Checkerboard(Texture):
    def __init__(self, color0, color1, to_uv):
        self.color0 = np.asarray(color0, np.float32).reshape(3, 1)
        self.color1 = np.asarray(color1, np.float32).reshape(3, 1)
        self.m = uv_matrix(to_uv)
        self.mean = (np.asarray(color0, np.float64) + np.asarray(color1, np.float64)) / 2

    def eval(self, uv):
        u, v = apply_uv(self.m, uv)
        first = ((u - np.floor(u)) > 0.5) == ((v - np.floor(v)) > 0.5)
        return np.where(first, self.color0, self.color1).astype(np.float32, copy=False)


def wrap(i: np.ndarray, n: int, mode: str) -> np.ndarray:
    """Texel indices into [0, n): repeat (i mod n), mirror (…, 1, 0 | 0, 1, …, n−1 | n−1,
    n−2, …) or clamp (the edge texel)."""
    if mode == "repeat":
        return np.mod(i, n)
    if mode == "clamp":
        return np.clip(i, 0, n - 1)
    i = np.mod(i, 2 * n)
    return np.where(i >= n, 2 * n - 1 - i, i)


class Bitmap(Texture):
    """An image texture. texels: (H, W, C) float32 linear values, C = 1 or 3, row 0 at the
    top of the image."""

    def __init__(self, texels: np.ndarray, filter_type: str = "bilinear",
                 wrap_mode: str = "repeat", to_uv=None):
        texels = np.asarray(texels, np.float32)
        # Mitsuba resamples images narrower than 2 texels to 2; a copy is the same here
        if texels.shape[0] < 2:
            texels = np.repeat(texels, 2, axis=0)
        if texels.shape[1] < 2:
            texels = np.repeat(texels, 2, axis=1)
        self.height, self.width, self.channels = texels.shape
        self.flat = np.ascontiguousarray(texels.reshape(-1, self.channels))   # (H·W, C)
        self.filter_type = filter_type
        self.wrap_mode = wrap_mode
        self.m = uv_matrix(np.eye(4) if to_uv is None else to_uv)
        mean = self.flat.mean(axis=0, dtype=np.float64)
        self.mean = np.broadcast_to(mean, (3,)).copy()

    def fetch(self, i, j):
        """(3, n) texels at column i, row j (already wrapped)."""
        t = np.take(self.flat, j * self.width + i, axis=0).T
        return np.broadcast_to(t, (3, t.shape[1])) if self.channels == 1 else t

    def eval(self, uv):
        u, v = apply_uv(self.m, uv)
        W, H, mode = self.width, self.height, self.wrap_mode
        # bound the coordinates before the integer conversion (wrapping repeats anyway);
        # an overflowing to_uv gives ±inf or NaN, looked up at the bound or at 0
        big = 2.0 ** 30
        with np.errstate(over="ignore"):
            x, y = u * np.float32(W), v * np.float32(H)
        x = np.clip(np.nan_to_num(x, nan=0, posinf=big, neginf=-big), -big, big)
        y = np.clip(np.nan_to_num(y, nan=0, posinf=big, neginf=-big), -big, big)
        if self.filter_type == "nearest":
            i = wrap(np.floor(x).astype(np.int64), W, mode)
            j = wrap(np.floor(y).astype(np.int64), H, mode)
            return np.ascontiguousarray(self.fetch(i, j), np.float32)
        x = x - np.float32(0.5)
        y = y - np.float32(0.5)
        x0, y0 = np.floor(x), np.floor(y)
        fx, fy = (x - x0).astype(np.float32), (y - y0).astype(np.float32)
        i0, j0 = x0.astype(np.int64), y0.astype(np.int64)
        i1, j1 = wrap(i0 + 1, W, mode), wrap(j0 + 1, H, mode)
        i0, j0 = wrap(i0, W, mode), wrap(j0, H, mode)
        top = (1 - fx) * self.fetch(i0, j0) + fx * self.fetch(i1, j0)
        bottom = (1 - fx) * self.fetch(i0, j1) + fx * self.fetch(i1, j1)
        return ((1 - fy) * top + fy * bottom).astype(np.float32, copy=False)


# ===================================================================== image files ==

def read_image(path: str, raw: bool, where: dict) -> np.ndarray:
    """A PNG, JPEG or EXR file -> (H, W, C) float32 linear texels (C = 1 or 3; alpha is
    dropped). 8-bit and 16-bit PNG/JPEG data are sRGB-decoded unless raw."""
    def fail(message):
        raise SceneError(f"bitmap '{path}': {message}", **where)

    if not os.path.exists(path):
        fail("file not found")
    if os.path.isdir(path):
        fail("is a directory, not an image")
    size = os.path.getsize(path)
    if size > MAX_FILE_BYTES:
        fail(f"the file is {size / 2**20:.0f} MiB; images are limited to "
             f"{MAX_FILE_BYTES // 2**20} MiB")
    try:
        with open(path, "rb") as fh:
            head = fh.read(8)
    except OSError as e:
        fail(f"cannot read it: {e.strerror or e}")
    if head.startswith(_EXR):
        return _read_exr(path, fail)
    if head.startswith(_PNG) or head.startswith(_JPEG):
        return _read_pil(path, raw, fail)
    fail("not a PNG, JPEG or OpenEXR image (PathLab reads those three)")


def _check_size(width: int, height: int, fail):
    if width < 1 or height < 1:
        fail(f"the image is {width}x{height} texels")
    if width > MAX_SIDE or height > MAX_SIDE or width * height > MAX_TEXELS:
        fail(f"the image is {width}x{height} texels; textures are limited to {MAX_SIDE} "
             f"texels a side and {MAX_TEXELS // 2**20} M texels in all")


def _read_pil(path: str, raw: bool, fail) -> np.ndarray:
    from PIL import Image, UnidentifiedImageError
    try:
        with Image.open(path) as im:
            _check_size(im.width, im.height, fail)
            mode = im.mode
            if mode in ("I;16", "I;16B", "I;16L", "I"):
                data = np.asarray(im, np.float64) / 65535.0
                data = data[..., None]
            else:
                gray = mode in ("1", "L", "LA")
                im = im.convert("L" if gray else "RGB")
                data = np.asarray(im)
                data = data[..., None] if data.ndim == 2 else data
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as e:
        fail(f"cannot decode the image ({e})")
    except Image.DecompressionBombError as e:
        fail(f"the image is too large ({e})")
    if data.dtype == np.uint8:
        return data.astype(np.float32) / 255 if raw else SRGB_LUT[data]
    data = np.clip(data, 0, 1)
    return (data if raw else srgb_to_linear(data)).astype(np.float32)


def _read_exr(path: str, fail) -> np.ndarray:
    import OpenEXR
    try:
        with OpenEXR.File(path, header_only=True) as f:       # the size before the pixels
            (x0, y0), (x1, y1) = f.header()["dataWindow"]
        _check_size(int(x1) - int(x0) + 1, int(y1) - int(y0) + 1, fail)
        with OpenEXR.File(path, separate_channels=True) as f:
            channels = {name: np.asarray(ch.pixels) for name, ch in f.channels().items()}
    except SceneError:
        raise
    except Exception as e:            # the OpenEXR binding raises plain exceptions
        fail(f"cannot decode the OpenEXR image ({e})")
    names = {n.split(".")[-1].upper(): n for n in channels}
    if all(c in names for c in "RGB"):
        data = np.stack([channels[names[c]] for c in "RGB"], axis=-1)
    elif "Y" in names:
        data = channels[names["Y"]][..., None]
    else:
        fail(f"the OpenEXR image has no R, G, B or Y channels (it has "
             f"{', '.join(sorted(channels)) or 'none'})")
    data = np.asarray(data, np.float32)
    if data.ndim != 3:
        fail("the OpenEXR image is not a flat 2-D image")
    if not np.isfinite(data).all():
        fail("the OpenEXR image holds NaN or infinite values")
    return data


def load_bitmap(path: str, raw: bool, filter_type: str, wrap_mode: str, to_uv,
                where: dict) -> Bitmap:
    """The bitmap texture of an image file (errors name the scene element in `where`)."""
    return Bitmap(read_image(path, raw, where), filter_type, wrap_mode, to_uv)
