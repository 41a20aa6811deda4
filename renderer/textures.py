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
  checkerboard  color0 where (frac u' > ½) == (frac v' > ½), else color1 (as a number,
                the other way round, as Mitsuba's eval_1).

  mesh_attribute  a mesh's own values by name (vertex_NAME interpolated over the triangle
                with the hit's barycentrics, face_NAME the triangle's), times `scale`: the
                scene compiler interpolates them at the hits (Where.attributes).

A texture is looked up at `Where`, what the hits of some paths offer: their uv, the mesh
attributes there, and the shading frame (which perturbed normals need). `at(where)` is the
colour (3, n); `at_1(where)` the number (n,) that a texture gives a scalar parameter (a
roughness, a blend weight, a height), the luminance of the colour as Mitsuba's eval_1;
`grad_1(where)`, the derivative of that number along u and v (bump maps: Bitmap only).

`mean` is the texture's average colour, what a renderer shows where it cannot look the
texture up. to_uv comes from a 4x4 <transform>: its z row and column are dropped, leaving
the 3x3 affine map of the (u, v) plane, as Mitsuba does.
"""
from __future__ import annotations

import os
from typing import NamedTuple

import numpy as np

from .errors import SceneError

#: at most this many texels in one image (16 M: 192 MiB as float32 RGB), and per side
MAX_TEXELS = 1 << 24
MAX_SIDE = 16384
MAX_FILE_BYTES = 256 * 1024 * 1024

WRAP_MODES = ("repeat", "mirror", "clamp")
FILTER_TYPES = ("bilinear", "nearest")

_PNG, _JPEG, _EXR, _BMP = b"\x89PNG\r\n\x1a\n", b"\xff\xd8\xff", b"\x76\x2f\x31\x01", b"BM"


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


#: the luminance of a linear-sRGB colour (Mitsuba's luminance(): the Y row of sRGB → XYZ)
LUMINANCE = np.array([0.212671, 0.715160, 0.072169], np.float32)


def luminance(rgb: np.ndarray) -> np.ndarray:
    """Y of (3, n) colours, (n,) float32."""
    y = LUMINANCE[0] * rgb[0]
    y += LUMINANCE[1] * rgb[1]
    y += LUMINANCE[2] * rgb[2]
    return y.astype(np.float32, copy=False)


class Where(NamedTuple):
    """What texture lookups (and perturbed shading frames) see of the hits of some paths,
    all (·, n) float32: texture coordinates, the mesh attributes there (name -> (k, n)), the
    shading frame (s, t, ns), the geometric normal and the tangents dp/du, dp/dv (None
    where the scene needs none of them)."""
    uv: np.ndarray
    attributes: dict
    s: np.ndarray | None = None
    t: np.ndarray | None = None
    ns: np.ndarray | None = None
    ng: np.ndarray | None = None
    dpdu: np.ndarray | None = None
    dpdv: np.ndarray | None = None

    def take(self, paths) -> "Where":
        """The same for the paths `paths` (a slice: all of them)."""
        if isinstance(paths, slice):
            return self
        pick = lambda a: None if a is None else np.take(a, paths, axis=-1)   # noqa: E731
        return Where(pick(self.uv), {k: pick(a) for k, a in self.attributes.items()},
                     *(pick(a) for a in self[2:]))


class Texture:
    """A colour over the surface: eval(uv (2, n)) -> (3, n) float32; mean (3,) float64."""
    kind = "?"                     # Mitsuba's plugin name
    mean: np.ndarray

    def eval(self, uv: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def at(self, where: Where) -> np.ndarray:
        """(3, n) the colour at the hits `where` (by default: at their uv)."""
        return self.eval(where.uv)

    def at_1(self, where: Where) -> np.ndarray:
        """(n,) the number the texture gives a scalar parameter: its luminance there."""
        return luminance(self.at(where))

    def grad_1(self, where: Where) -> np.ndarray:
        """(2, n) d/du and d/dv of at_1 (what a bump map needs)."""
        raise NotImplementedError(f"{type(self).__name__} has no gradient")

    @property
    def mean_1(self) -> float | None:
        """The mean of the number at_1 gives (None: unknown)."""
        return None if self.mean is None else float(LUMINANCE.astype(np.float64) @ self.mean)


class Checkerboard(Texture):
    kind = "checkerboard"

    def __init__(self, color0, color1, to_uv):
        self.color0 = np.asarray(color0, np.float32).reshape(3, 1)
        self.color1 = np.asarray(color1, np.float32).reshape(3, 1)
        self.m = uv_matrix(to_uv)
        self.mean = (np.asarray(color0, np.float64) + np.asarray(color1, np.float64)) / 2

    def eval(self, uv):
        return np.where(self.first(uv), self.color0, self.color1).astype(np.float32, copy=False)

    def first(self, uv):
        """Where the squares of color0 are: (frac u' > ½) == (frac v' > ½)."""
        u, v = apply_uv(self.m, uv)
        return ((u - np.floor(u)) > 0.5) == ((v - np.floor(v)) > 0.5)

    def at_1(self, where):
        """The number: as Mitsuba 3's checkerboard eval_1, which (unlike its eval) takes
        color0's luminance where (frac u' > ½) != (frac v' > ½): its squares swap."""
        return np.where(self.first(where.uv), luminance(self.color1),
                        luminance(self.color0)).astype(np.float32, copy=False)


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
    kind = "bitmap"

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

    def texel_xy(self, uv):
        """The texel coordinates x = u'·W, y = v'·H of uv, bounded before the integer
        conversion (wrapping repeats anyway): an overflowing to_uv gives ±inf or NaN,
        looked up at the bound or at 0."""
        u, v = apply_uv(self.m, uv)
        big = 2.0 ** 30
        with np.errstate(over="ignore"):
            x, y = u * np.float32(self.width), v * np.float32(self.height)
        x = np.clip(np.nan_to_num(x, nan=0, posinf=big, neginf=-big), -big, big)
        y = np.clip(np.nan_to_num(y, nan=0, posinf=big, neginf=-big), -big, big)
        return x, y

    def bilinear(self, x, y):
        """The four texels around (x − ½, y − ½), wrapped, and the weights fx, fy:
        (i0, i1, j0, j1, fx, fy)."""
        W, H, mode = self.width, self.height, self.wrap_mode
        x = x - np.float32(0.5)
        y = y - np.float32(0.5)
        x0, y0 = np.floor(x), np.floor(y)
        fx, fy = (x - x0).astype(np.float32), (y - y0).astype(np.float32)
        i0, j0 = x0.astype(np.int64), y0.astype(np.int64)
        i1, j1 = wrap(i0 + 1, W, mode), wrap(j0 + 1, H, mode)
        return wrap(i0, W, mode), i1, wrap(j0, H, mode), j1, fx, fy

    def eval(self, uv):
        x, y = self.texel_xy(uv)
        if self.filter_type == "nearest":
            i = wrap(np.floor(x).astype(np.int64), self.width, self.wrap_mode)
            j = wrap(np.floor(y).astype(np.int64), self.height, self.wrap_mode)
            return np.ascontiguousarray(self.fetch(i, j), np.float32)
        i0, i1, j0, j1, fx, fy = self.bilinear(x, y)
        top = (1 - fx) * self.fetch(i0, j0) + fx * self.fetch(i1, j0)
        bottom = (1 - fx) * self.fetch(i0, j1) + fx * self.fetch(i1, j1)
        return ((1 - fy) * top + fy * bottom).astype(np.float32, copy=False)

    def at_1(self, where):
        """The texel value of a one-channel image (no luminance of a gray triple)."""
        value = self.at(where)
        return value[0] if self.channels == 1 else luminance(value)

    def grad_1(self, where):
        """d/du, d/dv of the bilinear at_1 (Mitsuba's eval_1_grad): with f the luminance of
        the four texels around x − ½, y − ½ and (fx, fy) the weights,
          ∂f/∂x = (1−fy)(f10 − f00) + fy (f11 − f01),  ∂f/∂y = (1−fx)(f01 − f00) + fx (f11 − f10),
        then (∂/∂u, ∂/∂v) = (W, H) · Mᵀ (∂/∂x, ∂/∂y), M the to_uv map's linear part; zero
        for the nearest filter (piecewise constant)."""
        if self.filter_type == "nearest":
            return np.zeros((2, where.uv.shape[1]), np.float32)
        i0, i1, j0, j1, fx, fy = self.bilinear(*self.texel_xy(where.uv))
        f00, f10 = self.fetch_1(i0, j0), self.fetch_1(i1, j0)
        f01, f11 = self.fetch_1(i0, j1), self.fetch_1(i1, j1)
        dx = (1 - fy) * (f10 - f00) + fy * (f11 - f01)
        dy = (1 - fx) * (f01 - f00) + fx * (f11 - f10)
        m = self.m.astype(np.float32)
        return np.stack((self.width * (m[0, 0] * dx + m[1, 0] * dy),
                         self.height * (m[0, 1] * dx + m[1, 1] * dy))).astype(np.float32, copy=False)

    def fetch_1(self, i, j):
        """(n,) the luminance of the texels at column i, row j (the value of one channel)."""
        t = self.fetch(i, j)
        return t[0] if self.channels == 1 else luminance(t)


class MeshAttribute(Texture):
    """A mesh attribute by Mitsuba's name ('vertex_color', 'face_NAME', ...) times `scale`:
    its values at the hits are in Where.attributes (the scene compiler interpolates a
    vertex attribute with the barycentrics, takes a face attribute from the triangle); one
    channel is a gray. It has no mean (as in Mitsuba 3): a BSDF that weighs its lobes by
    its colours' means (plastic) cannot take it."""
    kind = "mesh_attribute"

    #: unknown until the texture meets a mesh (a BSDF that needs its mean refuses it)
    mean = None

    def __init__(self, name: str, scale: float = 1.0):
        self.name = name
        self.scale = np.float32(scale)

    def at(self, where):
        value = where.attributes[self.name] * self.scale
        return np.broadcast_to(value, (3, value.shape[1])) if len(value) == 1 else value

    def at_1(self, where):
        value = where.attributes[self.name] * self.scale
        return value[0] if len(value) == 1 else luminance(value)

    def eval(self, uv):
        raise TypeError("a mesh_attribute texture is looked up at hits (at), not at a uv")


# ===================================================================== image files ==

def read_image(path: str, raw: bool, where: dict) -> np.ndarray:
    """A PNG, JPEG, BMP or EXR file -> (H, W, C) float32 linear texels (C = 1 or 3; alpha is
    dropped). 8-bit and 16-bit PNG/JPEG/BMP data are sRGB-decoded unless raw."""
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
    if head.startswith((_PNG, _JPEG, _BMP)):
        return _read_pil(path, raw, fail)
    fail("not a PNG, JPEG, BMP or OpenEXR image (PathLab reads those four)")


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
