"""Render settings: which estimator of the chapter, and its options. Validated on creation.

This file is the one home of every setting: its default, its choices or range, what None
means and a line of help (`Settings.options()`), the mistakes and what each needs to mean
anything (MISTAKES, MISTAKE_NEEDS), and the bounce-buffer limit. The command line's options,
the server's schema and the page's form are made from them; `Settings.resolved(scene)` gives
the values a render of a scene really uses (the scene's integrator values where a setting
says None)."""
from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any

import numpy as np

from .errors import SettingsError
from .samplers import MITSUBA_SAMPLERS, SAMPLERS

ESTIMATORS = ("bsdf", "nee", "mis")
HEURISTICS = ("balance", "power")
LIGHT_SELECTIONS = ("uniform", "power", "tree")
HEMISPHERES = ("cosine", "uniform")
BUFFERS = ("emitted", "direct", "indirect", "bounces", "strategies")
#: 'bounces' keeps bounce0 .. bounce15: paths of 1 to 16 segments (longer ones count in the
#: image and in 'indirect' only)
MAX_BOUNCE_BUFFERS = 16

#: Deliberately wrong variants of the estimator, for teaching: the rule each one breaks and
#: what to look for. Each is a few lines beside the correct code (`# MISTAKE (name)` in
#: integrator.py); a biased estimator's relMSE flattens instead of following 1/N.
MISTAKES = {
    "double-count": "No double counting: light sampling already counted the light, yet indirect "
                    "rays that hit it add its emission again. Look for direct light too bright.",
    "no-mis-weights": "MIS weights sum to one: here light and BSDF samples are both added with "
                      "weight 1, so direct light is counted twice. Look for an image too bright.",
    "rr-no-compensation": "Russian roulette divides the survivors by q: here it does not, so the "
                          "energy of the paths it ends is lost. Look for dark indirect light.",
    "no-cosine": "The rendering equation weighs incoming light by cosθ: here it is left out. "
                 "Look for too much grazing light, bright edges and corners, fireflies.",
    "wrong-pdf": "Divide by the pdf the direction was drawn from: cosine-weighted directions are "
                 "divided by the uniform 1/2π instead. Look for wrong indirect brightness.",
    "no-selection-pdf": "p_light includes the probability of picking the light: here it is left "
                        "out, as if each light were the only one. Look for direct light too dark.",
    "no-offset": "Rays leave a surface slightly off it: here shadow and bounce rays start exactly "
                 "on it, and most hit it again at once. Look for surfaces gone black but for a "
                 "few speckles (the Cornell box keeps little more than its lamp).",
}
#: the settings a mistake needs to mean anything (setting -> the values it may take); with
#: any other value the estimator does not have the step the mistake breaks
MISTAKE_NEEDS = {"double-count": {"estimator": ("nee", "mis")},
                 "no-selection-pdf": {"estimator": ("nee", "mis")},
                 "no-mis-weights": {"estimator": ("mis",)},
                 "wrong-pdf": {"hemisphere": ("cosine",)},
                 "rr-no-compensation": {"russian_roulette": (True,)}}

#: the most samples of one strategy at a vertex (light_samples, bsdf_samples)
MAX_STRATEGY_SAMPLES = 64

KINDS = ("choice", "int", "bool", "names")


@dataclass(frozen=True)
class Option:
    """What one setting may be. kind: 'choice' (one of `choices`), 'int' (in minimum ..
    maximum, or one of the `special` values), 'bool', or 'names' (a list of `choices`);
    none: what None means (None: the setting cannot be None)."""
    name: str
    kind: str
    default: Any
    help: str
    choices: tuple = ()
    minimum: int | None = None
    maximum: int | None = None
    special: dict = field(default_factory=dict)     # e.g. max_depth {-1: 'unlimited'}
    none: str | None = None

    def range_text(self) -> str:
        """'-1 (unlimited) or an integer ≥ 1', 'an integer in 1..64'."""
        span = (f"an integer ≥ {self.minimum}" if self.maximum is None
                else f"an integer in {self.minimum}..{self.maximum}")
        return " or ".join([f"{k} ({v})" for k, v in self.special.items()] + [span])

    def check(self, value):
        """A SettingsError saying what is wrong with `value`, if anything."""
        if value is None:
            if self.none is None:
                raise SettingsError(f"{self.name} must be given (it cannot be None)")
            return
        if self.kind == "choice":
            _one_of(self.name, value, self.choices)
        elif self.kind == "names":
            if not isinstance(value, tuple):
                raise SettingsError(f"{self.name} must be a tuple of names, not {value!r}")
            for v in value:
                _one_of(self.name.removesuffix("s"), v, self.choices)
        elif self.kind == "bool":
            if not isinstance(value, bool):
                raise SettingsError(f"{self.name} must be true or false, not {value!r}")
        elif (not isinstance(value, int) or isinstance(value, bool)
              or not (value in self.special or self.minimum <= value
                      and (self.maximum is None or value <= self.maximum))):
            raise SettingsError(f"{self.name} must be {self.range_text()}, not {value!r}")

    def narrowed(self, **bounds) -> "Option":
        """The same setting with tighter bounds (a server's caps): maximum=64, ..."""
        return replace(self, **bounds)

    def to_json(self) -> dict:
        """The option as a page reads it (JSON: the special values' keys are strings)."""
        d = {"kind": self.kind, "default": list(self.default) if self.kind == "names" else self.default,
             "help": self.help, "none": self.none}
        if self.choices:
            d["choices"] = list(self.choices)
        if self.kind == "int":
            d.update(minimum=self.minimum, maximum=self.maximum,
                     special={str(k): v for k, v in self.special.items()})
        return d


def _setting(default, kind, help, **rest):
    return field(default=default, metadata={"option": dict(kind=kind, help=help, **rest)})


@dataclass(frozen=True)
class Settings:
    """estimator: 'bsdf' plain path tracing (emission collected where rays hit lights),
    'nee' direct illumination by light sampling + BSDF-sampled indirect light,
    'mis' one light and one BSDF sample per vertex, combined by `heuristic`.
    Every field's choices or range, default and meaning: `Settings.options()`."""
    estimator: str = _setting(
        "mis", "choice", "bsdf: plain path tracing; nee: light sampling for direct light; "
        "mis: both, weighted", choices=ESTIMATORS)
    heuristic: str = _setting("balance", "choice", "MIS weights", choices=HEURISTICS)
    light_selection: str = _setting(
        "power", "choice", "how a light is picked for light sampling: uniform, by power, or by "
        "importance at the shading point (tree, a light BVH)", choices=LIGHT_SELECTIONS)
    hemisphere: str = _setting("cosine", "choice", "how plain path tracing samples diffuse surfaces",
                               choices=HEMISPHERES)
    sampler: str | None = _setting(
        "independent", "choice", "where the random numbers come from: independent, stratified "
        "(jittered strata per pixel) or sobol (Owen-scrambled Sobol points per pixel)", choices=SAMPLERS,
        none="the scene's <sampler> (independent; stratified, multijitter, orthogonal: "
        "stratified; ldsampler: sobol)")
    light_samples: int | None = _setting(
        None, "int", "light samples n_l at each vertex, each its own light pick and shadow ray; "
        "MIS weighs them with c_light = n_l / (n_l + n_b); 0 turns light sampling off",
        minimum=0, maximum=MAX_STRATEGY_SAMPLES,
        none="the scene's: the direct integrator's emitter_samples, else 1")
    bsdf_samples: int | None = _setting(
        None, "int", "BSDF samples n_b at the first vertex: the path continues from one, the "
        "others only collect the emission they find; 0 turns BSDF sampling of direct light off",
        minimum=0, maximum=MAX_STRATEGY_SAMPLES,
        none="the scene's: the direct integrator's bsdf_samples, else 1")
    max_depth: int | None = _setting(None, "int", "longest path in segments", minimum=1,
                                     special={-1: "unlimited"}, none="the scene's")
    rr_depth: int | None = _setting(None, "int", "depth where Russian roulette starts", minimum=1,
                                    none="the scene's")
    russian_roulette: bool = _setting(True, "bool", "Russian roulette ends paths without bias")
    hide_emitters: bool | None = _setting(None, "bool", "hide lights seen directly", none="the scene's")
    seed: int = _setting(0, "int", "the random numbers: an image is bit-identical for a seed",
                         minimum=0)
    width: int | None = _setting(None, "int", "film width in pixels", minimum=1, maximum=16384,
                                 none="the scene's film")
    height: int | None = _setting(None, "int", "film height in pixels", minimum=1, maximum=16384,
                                  none="the scene's film")
    buffers: tuple[str, ...] = _setting(
        (), "names", f"extra images to keep: Le, Ld, Li ('emitted', 'direct', 'indirect'), "
        f"paths of 1 to {MAX_BOUNCE_BUFFERS} segments ('bounces': bounce0 ..), each strategy's "
        "part and MIS weight ('strategies')", choices=BUFFERS)
    threads: int | None = _setting(None, "int", "chunks traced at once, in worker processes",
                                   minimum=1, maximum=64, none="one a core, at most 8")
    wave_size: int = _setting(1 << 16, "int", "paths in flight per chunk (memory, not the image)",
                              minimum=256, maximum=1 << 22)
    mistake: str | None = _setting(
        None, "choice", "a deliberately wrong estimator, to see what breaking a rule does "
        "(the image is wrong)", choices=tuple(MISTAKES), none="the correct estimator")
    #: the camera moved from the scene's: its origin, the point it looks at and its up
    #: direction (9 numbers, as Mitsuba's <lookat>), or None for the sensor's own to_world
    #: (set by a viewer that orbits the camera; not a command-line option)
    look_at: tuple[float, ...] | None = None

    def __post_init__(self):
        if isinstance(self.buffers, list):          # a list from JSON or TOML: hashable as a tuple
            object.__setattr__(self, "buffers", tuple(self.buffers))
        for name, option in self.options().items():
            option.check(getattr(self, name))
        if self.look_at is not None:
            object.__setattr__(self, "look_at", check_look_at(self.look_at))
        self.check_split()
        needs = MISTAKE_NEEDS.get(self.mistake, {})
        for name, values in needs.items():
            if getattr(self, name) not in values:
                raise SettingsError(f"the mistake {self.mistake!r} means nothing with {name} "
                                    f"{getattr(self, name)!r}; it needs {name} "
                                    f"{' or '.join(map(str, values))}")

    def check_split(self):
        """A split that leaves the estimator no strategy for direct light is refused."""
        n_l, n_b = self.light_samples, self.bsdf_samples
        if n_l == 0 and n_b == 0:
            raise SettingsError("light_samples and bsdf_samples are both 0: give at least one "
                                "strategy a sample")
        if self.estimator == "nee" and n_l == 0:
            raise SettingsError("estimator 'nee' samples the lights, and light_samples 0 turns "
                                "that off: choose estimator bsdf, or light_samples >= 1")
        if self.estimator == "bsdf" and n_b == 0:
            raise SettingsError("estimator 'bsdf' finds light by BSDF samples, and bsdf_samples 0 "
                                "turns that off: choose estimator nee, or bsdf_samples >= 1")

    def split(self) -> tuple[int, int]:
        """(n_l, n_b): the samples of each strategy at the first vertex that this estimator
        takes (resolved settings): 'nee' takes no BSDF samples for direct light, 'bsdf' no
        light samples (but of the lights no ray can find, see integrator.py)."""
        n_l = 0 if self.estimator == "bsdf" else self.light_samples
        n_b = 0 if self.estimator == "nee" else self.bsdf_samples
        return n_l, n_b

    @classmethod
    def options(cls) -> dict[str, Option]:
        """Every setting: its kind, default, choices or range and what None means."""
        return _options()

    def resolved(self, scene) -> "Settings":
        """The settings a render of `scene` really uses: where these say None, the scene's
        integrator values (max_depth, rr_depth, hide_emitters, the direct integrator's sample
        counts), its sampler and its film size."""
        integ, sensor = scene.integrator, scene.sensor
        scene_counts = [1 if n is None else n for n in (integ.emitter_samples, integ.bsdf_samples)]
        return self.replace(
            light_samples=scene_counts[0] if self.light_samples is None else self.light_samples,
            bsdf_samples=scene_counts[1] if self.bsdf_samples is None else self.bsdf_samples,
            sampler=self.sampler or MITSUBA_SAMPLERS[sensor.sampler.type],
            max_depth=integ.max_depth if self.max_depth is None else self.max_depth,
            rr_depth=integ.rr_depth if self.rr_depth is None else self.rr_depth,
            hide_emitters=integ.hide_emitters if self.hide_emitters is None else self.hide_emitters,
            width=self.width or sensor.width, height=self.height or sensor.height)

    def replace(self, **kw) -> "Settings":
        return replace(self, **kw)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["buffers"] = list(self.buffers)
        if self.look_at is None:
            del d["look_at"]            # the scene's own camera, as every render before
        else:
            d["look_at"] = list(self.look_at)
        return d


#: how far from the origin a moved camera may be (scenes are a few units to a few thousand)
MAX_LOOK_AT = 1e6


def check_look_at(value) -> tuple[float, ...]:
    """A camera's origin, target and up as 9 finite floats, the target away from the origin
    and up not along the view (SettingsError otherwise)."""
    try:
        v = tuple(float(x) for x in value)
    except (TypeError, ValueError):
        raise SettingsError("look_at is 9 numbers: origin, target, up") from None
    if len(v) != 9 or not all(math.isfinite(x) and abs(x) <= MAX_LOOK_AT for x in v):
        raise SettingsError(f"look_at is 9 finite numbers of at most {MAX_LOOK_AT:g} in size: "
                            "origin, target, up")
    o, t, up = (np.array(v[i:i + 3]) for i in (0, 3, 6))
    forward = t - o
    n = np.linalg.norm(forward)
    if n < 1e-9 * max(1.0, np.abs(o).max()):
        raise SettingsError("look_at: the camera's target is its origin")
    if np.linalg.norm(np.cross(forward / n, up)) < 1e-6:
        raise SettingsError("look_at: the up direction lies along the view (or is zero)")
    return v


def _one_of(name, value, allowed):
    if value not in allowed:
        raise SettingsError(f"unknown {name} {value!r}; choose one of {', '.join(allowed)}")


@functools.cache
def _options() -> dict[str, Option]:
    return {f.name: Option(f.name, default=f.default, **f.metadata["option"])
            for f in fields(Settings) if "option" in f.metadata}
