"""The viewer's wire protocol: validated control messages in, binary frames and JSON out.

Page -> server: JSON text messages, one of the models below (``type`` picks the model;
unknown fields, wrong types and out-of-range values are rejected).

Server -> page: JSON text messages (``welcome``, ``pane``, ``stats``, ``queue`` (before a
pane's first frame: ``ahead``, the renders queued before it; ``room``: true while it waits in
line for room on the server, false once it waits for a worker), ``inspect``, ``download`` (the
answer to ``save``), ``error``, ``pong``)
and binary frames. A binary frame is a 40-byte little-endian header followed by
``height * width * channels`` floats, row 0 at the top, channels interleaved:

    offset  type     field
    0       4 bytes  magic b"PLF1"
    4       u8       version (1)
    5       u8       dtype: 1 = float16, 2 = float32
    6       u8       channels (3 = linear RGB)
    7       u8       buffer code (BUFFER_CODES)
    8       u16      pane id
    10      u16      reserved (0)
    12      u32      generation (changes whenever the pane's render is replaced)
    16      u32      frame sequence number within the generation
    20      u32      width
    24      u32      height
    28      u32      samples per pixel
    32      f32      render seconds
    36      u32      reserved (0)
"""
from __future__ import annotations

import math
import re
import struct
from typing import Annotated, Literal, Union

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, TypeAdapter, ValidationError, create_model

from renderer import MAX_BOUNCE_BUFFERS, MISTAKE_NEEDS, MISTAKES, Settings

PROTOCOL_VERSION = 1
MAGIC = b"PLF1"
HEADER = struct.Struct("<4sBBBBHHIIIIIfI")
assert HEADER.size == 40
DTYPE_FLOAT16, DTYPE_FLOAT32 = 1, 2
MAX_MESSAGE_BYTES = 16 * 1024
MAX_PANES = 6
MAX_BOUNCES = MAX_BOUNCE_BUFFERS

# buffer name -> code in the frame header
BUFFER_CODES = {"mean": 0, "stderr": 1, "reference": 2, "emitted": 3, "direct": 4, "indirect": 5,
                "strategy_light": 6, "strategy_bsdf": 7, "weight_light": 8, "weight_bsdf": 9,
                "flip": 10}
BUFFER_CODES.update({f"bounce{k}": 16 + k for k in range(MAX_BOUNCES)})

# what a pane can show -> the Settings.buffers group the render must keep for it
COMPONENT_GROUPS = {"total": None, "emitted": "split", "direct": "split", "indirect": "split",
                    "strategy_light": "strategies", "strategy_bsdf": "strategies",
                    "weight_light": "strategies", "weight_bsdf": "strategies"}
COMPONENT_GROUPS.update({f"bounce{k}": "bounces" for k in range(MAX_BOUNCES)})
GROUP_BUFFERS = {"split": ("emitted", "direct", "indirect"), "bounces": ("bounces",),
                 "strategies": ("strategies",)}
# every render keeps all of them, so that switching what a pane shows needs no new render
ALL_BUFFERS = tuple(dict.fromkeys(b for group in GROUP_BUFFERS.values() for b in group))
HEATMAPS = ("none", "stderr", "relstderr", "relerr", "flip")
SYNC_MODES = ("none", "spp", "time")

# A scene is chosen by name from the server's listing: letters, digits, '_' and '-' only,
# so no path separators, dots, percent-escapes or drive letters ever reach the filesystem.
SCENE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]{0,63}$")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


SceneName = Annotated[str, Field(min_length=1, max_length=64, pattern=SCENE_NAME.pattern)]
PaneId = Annotated[int, Field(ge=0, lt=MAX_PANES)]


#: the renderer's settings a page may choose, and the server's tighter bounds on some of them
#: (a path of 64 segments is long enough to see; a seed stays a safe integer in JavaScript)
PAGE_SETTINGS = ("estimator", "heuristic", "light_selection", "light_samples", "bsdf_samples",
                 "hemisphere", "sampler", "max_depth",
                 "rr_depth", "russian_roulette", "seed", "width", "height", "mistake")
PAGE_BOUNDS = {"max_depth": {"maximum": 64}, "rr_depth": {"maximum": 64}, "seed": {"maximum": 2**31 - 1},
               "light_samples": {"maximum": 16}, "bsdf_samples": {"maximum": 16}}


def page_options() -> dict:
    """The settings a page may choose: renderer.Option each, the server's bounds applied."""
    options = Settings.options()
    return {n: options[n].narrowed(**PAGE_BOUNDS.get(n, {})) for n in PAGE_SETTINGS}


def _field(option):
    """The pydantic type and default of a renderer setting."""
    if option.kind == "choice":
        kind = Literal[option.choices]
    elif option.kind == "int":
        kind = Annotated[int, Field(ge=min([option.minimum, *option.special]), le=option.maximum)]
    else:
        kind = bool
    return (kind | None if option.none is not None else kind), option.default


#: A pane's render settings as the page sends them, checked against renderer.Settings'
#: options (a value the renderer refuses all the same, e.g. a mistake that means nothing
#: with the estimator, is an invalid_settings error).
RenderSettings = create_model("RenderSettings", __base__=_Strict,
                              **{name: _field(o) for name, o in page_options().items()})


def renderer_values(settings: BaseModel) -> dict:
    """RenderSettings as renderer.Settings keywords."""
    return settings.model_dump()


def page_values(settings: Settings) -> dict:
    """What a page may choose of a renderer.Settings (the pane message's settings)."""
    return {n: getattr(settings, n) for n in PAGE_SETTINGS}


def settings_schema() -> dict:
    """The form a page builds (the welcome message's ``settings``): each setting it may
    choose with its kind, default, choices or range and help; the mistakes with the rule
    each breaks and the settings it needs; the bounces a pane may show."""
    return {"options": {name: o.to_json() for name, o in page_options().items()},
            "mistakes": {name: {"rule": rule, "needs": {k: list(v) for k, v in MISTAKE_NEEDS.get(name, {}).items()}}
                         for name, rule in MISTAKES.items()},
            "max_bounces": MAX_BOUNCES}


class View(_Strict):
    component: Literal[tuple(COMPONENT_GROUPS)] = "total"
    heatmap: Literal[HEATMAPS] = "none"


ParameterName = Annotated[str, Field(min_length=1, max_length=32, pattern=r"^[A-Za-z_]\w*$")]
ParameterValue = Union[Annotated[float, Field(allow_inf_nan=False)],
                       Annotated[str, Field(max_length=64)],
                       Annotated[list[Annotated[float, Field(allow_inf_nan=False)]], Field(min_length=3, max_length=3)]]
MAX_PARAMETERS = 32
Coordinate = Annotated[float, Field(allow_inf_nan=False, ge=-1e6, le=1e6)]


class SetPane(_Strict):
    """Create or change a pane: its scene, render settings, target spp and what it shows;
    the scene's <default> parameters changed (name -> a number, a colour's three or text,
    checked against the ranges the scene declares) and its camera moved (look_at: origin,
    target, up)."""
    type: Literal["set_pane"]
    pane: PaneId
    scene: SceneName
    settings: RenderSettings = RenderSettings()
    target_spp: Annotated[int, Field(ge=1, le=2**31 - 1)] = 64
    view: View = View()
    paused: bool = False
    #: the scene's own size divided by this (whole pixels), unless the settings give a size
    #: (8: the preview while a camera moves)
    scale: Literal[1, 2, 4, 8] = 1
    parameters: Annotated[dict[ParameterName, ParameterValue], Field(max_length=MAX_PARAMETERS)] = {}
    look_at: Annotated[list[Coordinate], Field(min_length=9, max_length=9)] | None = None


class RemovePane(_Strict):
    type: Literal["remove_pane"]
    pane: PaneId


class Control(_Strict):
    """pause / resume / step (one pass, then pause) / reset (start the render again);
    pane None applies to every pane of the page."""
    type: Literal["control"]
    action: Literal["pause", "resume", "step", "reset"]
    pane: PaneId | None = None


class Sync(_Strict):
    """How the page's panes advance: independently, at equal spp, or for equal render time."""
    type: Literal["sync"]
    mode: Literal[SYNC_MODES] = "none"
    target_seconds: Annotated[float, Field(gt=0, le=86400)] | None = None


class Inspect(_Strict):
    type: Literal["inspect"]
    pane: PaneId
    x: Annotated[int, Field(ge=0, lt=Settings.options()["width"].maximum)]
    y: Annotated[int, Field(ge=0, lt=Settings.options()["height"].maximum)]
    n_paths: Annotated[int, Field(ge=1, le=16)] = 4
    seed: Annotated[int, Field(ge=0, le=PAGE_BOUNDS["seed"]["maximum"])] = 0


class Save(_Strict):
    """The pane's render as OpenEXR (linear RGB and its standard error): the server answers
    with a ``download`` message, the address to fetch it from."""
    type: Literal["save"]
    pane: PaneId


class Ping(_Strict):
    type: Literal["ping"]


ClientMessage = TypeAdapter(Annotated[Union[SetPane, RemovePane, Control, Sync, Inspect, Save, Ping],
                                      Field(discriminator="type")])


class ProtocolError(Exception):
    def __init__(self, code: str, message: str):
        super().__init__(message)
        self.code = code
        self.message = message


def parse_message(text: str):
    """One validated message from a text frame, or ProtocolError(code, one-line message)."""
    if len(text.encode("utf-8", "surrogatepass")) > MAX_MESSAGE_BYTES:
        raise ProtocolError("too_large", f"message larger than {MAX_MESSAGE_BYTES} bytes")
    try:
        return ClientMessage.validate_json(text)
    except ValidationError as e:
        errors = e.errors(include_url=False, include_input=False)
        if any(err["type"] == "json_invalid" for err in errors):
            raise ProtocolError("invalid_json", "message is not valid JSON") from None
        raise ProtocolError("invalid_message", describe(errors)) from None


_TAGS = {"set_pane", "remove_pane", "control", "sync", "inspect", "save", "ping"}


def describe(errors) -> str:
    """Pydantic's errors as one short line: 'settings.estimator: Input should be ...'."""
    parts = []
    for err in errors[:3]:
        loc = [str(p) for p in err["loc"]]
        if loc and loc[0] in _TAGS:
            loc = loc[1:]
        msg = err["msg"]
        if loc == ["scene"] and err["type"] == "string_pattern_mismatch":
            msg = "a scene is chosen by its name in the server's listing (letters, digits, _ and -), not by a path"
        parts.append(f"{'.'.join(loc)}: {msg}" if loc else msg)
    more = f" (+{len(errors) - 3} more)" if len(errors) > 3 else ""
    return "; ".join(parts)[:300] + more


def buffers_for(component: str) -> tuple[str, ...]:
    group = COMPONENT_GROUPS[component]
    return GROUP_BUFFERS[group] if group else ()


def view_note(component: str, estimator: str) -> str | None:
    """Why a view does not apply to a render with `estimator` (None: it does)."""
    if component.startswith("weight_") and estimator != "mis":
        return (f"MIS weights exist only where two strategies are combined: this pane renders "
                f"with {estimator}, which has no MIS")
    if component == "strategy_light" and estimator == "bsdf":
        return "this pane samples no lights (estimator bsdf): it has no light-sample part"
    return None


def encode_layer(image: np.ndarray) -> bytes:
    """(H, W, C) float -> float16 bytes, non-finite values and overflow clamped."""
    a = np.nan_to_num(np.asarray(image, np.float32), nan=0.0, posinf=65504.0, neginf=-65504.0)
    np.clip(a, -65504.0, 65504.0, out=a)
    return np.ascontiguousarray(a.astype(np.float16)).tobytes()


def frame_header(*, pane: int, gen: int, seq: int, width: int, height: int, spp: int,
                 seconds: float, buffer: str, channels: int = 3, dtype: int = DTYPE_FLOAT16) -> bytes:
    return HEADER.pack(MAGIC, PROTOCOL_VERSION, dtype, channels, BUFFER_CODES[buffer], pane, 0,
                       gen & 0xFFFFFFFF, seq & 0xFFFFFFFF, width, height, spp, float(seconds), 0)


def decode_frame(data: bytes) -> tuple[dict, np.ndarray]:
    """The inverse of a frame (for tests and tools): (header dict, (H, W, C) float32 array)."""
    (magic, version, dtype, channels, code, pane, _r, gen, seq, width, height, spp, seconds,
     _r2) = HEADER.unpack_from(data)
    if magic != MAGIC:
        raise ValueError("not a PathLab frame")
    names = {v: k for k, v in BUFFER_CODES.items()}
    np_dtype = np.float16 if dtype == DTYPE_FLOAT16 else np.float32
    pixels = np.frombuffer(data, np_dtype, offset=HEADER.size).astype(np.float32)
    header = dict(version=version, dtype=dtype, channels=channels, buffer=names[code], pane=pane,
                  gen=gen, seq=seq, width=width, height=height, spp=spp, seconds=seconds)
    return header, pixels.reshape(height, width, channels)


def clean_json(value):
    """Make a value JSON-safe for a browser: numpy scalars and arrays to Python, NaN/inf to None."""
    if isinstance(value, dict):
        return {str(k): clean_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [clean_json(v) for v in value]
    if isinstance(value, np.ndarray):
        return clean_json(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if math.isfinite(v) else None
    return value
