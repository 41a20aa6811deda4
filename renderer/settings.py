"""Render settings: which estimator of the chapter, and its options. Validated on creation."""
from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace

from .errors import SettingsError

ESTIMATORS = ("bsdf", "nee", "mis")
HEURISTICS = ("balance", "power")
LIGHT_SELECTIONS = ("uniform", "power", "tree")
HEMISPHERES = ("cosine", "uniform")
BUFFERS = ("emitted", "direct", "indirect", "bounces", "strategies")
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
                 "on it and hit it again. Look for speckled shadow acne and darkening.",
}


@dataclass(frozen=True)
class Settings:
    """estimator: 'bsdf' plain path tracing (emission collected where rays hit lights),
    'nee' direct illumination by light sampling + BSDF-sampled indirect light,
    'mis' one light and one BSDF sample per vertex, combined by `heuristic`.
    light_selection: 'uniform', 'power' or 'tree' (importance at the shading point).
    bug: None, or the name of a deliberate mistake (MISTAKES) to see what breaking a rule does.
    max_depth / rr_depth / hide_emitters: None takes the scene's integrator values.
    buffers: extra images to keep (see BUFFERS): 'bounces' keeps bounce0 .. bounce15 (paths
    of 1 to 16 segments; longer paths count in the image and in 'indirect' only)."""
    estimator: str = "mis"
    heuristic: str = "balance"
    light_selection: str = "power"
    hemisphere: str = "cosine"
    max_depth: int | None = None
    rr_depth: int | None = None
    russian_roulette: bool = True
    hide_emitters: bool | None = None
    seed: int = 0
    width: int | None = None
    height: int | None = None
    buffers: tuple[str, ...] = field(default_factory=tuple)
    threads: int | None = None
    wave_size: int = 1 << 16
    bug: str | None = None          # one of MISTAKES: a deliberately wrong estimator

    def __post_init__(self):
        _one_of("estimator", self.estimator, ESTIMATORS)
        _one_of("heuristic", self.heuristic, HEURISTICS)
        _one_of("light_selection", self.light_selection, LIGHT_SELECTIONS)
        _one_of("hemisphere", self.hemisphere, HEMISPHERES)
        if self.max_depth is not None and (not isinstance(self.max_depth, int) or
                                           self.max_depth == 0 or self.max_depth < -1):
            raise SettingsError(f"max_depth must be -1 (unlimited) or ≥ 1, not {self.max_depth!r}")
        if self.rr_depth is not None and (not isinstance(self.rr_depth, int) or self.rr_depth < 1):
            raise SettingsError(f"rr_depth must be ≥ 1, not {self.rr_depth!r}")
        if not isinstance(self.seed, int) or self.seed < 0:
            raise SettingsError(f"seed must be a non-negative integer, not {self.seed!r}")
        for name in ("width", "height"):
            v = getattr(self, name)
            if v is not None and (not isinstance(v, int) or not 1 <= v <= 16384):
                raise SettingsError(f"{name} must be an integer in 1..16384, not {v!r}")
        for b in self.buffers:
            _one_of("buffer", b, BUFFERS)
        if self.threads is not None and (not isinstance(self.threads, int) or not 1 <= self.threads <= 64):
            raise SettingsError(f"threads must be in 1..64, not {self.threads!r}")
        if not isinstance(self.wave_size, int) or not 256 <= self.wave_size <= 1 << 22:
            raise SettingsError(f"wave_size must be in 256..4194304, not {self.wave_size!r}")

        if self.bug is not None:
            _one_of("mistake", self.bug, tuple(MISTAKES))
            needs = {"double-count": ("estimator", ("nee", "mis")),
                     "no-selection-pdf": ("estimator", ("nee", "mis")),
                     "no-mis-weights": ("estimator", ("mis",)),
                     "wrong-pdf": ("hemisphere", ("cosine",)),
                     "rr-no-compensation": ("russian_roulette", (True,))}.get(self.bug)
            if needs and getattr(self, needs[0]) not in needs[1]:
                raise SettingsError(f"the mistake {self.bug!r} means nothing with {needs[0]} "
                                    f"{getattr(self, needs[0])!r}; it needs {needs[0]} "
                                    f"{' or '.join(map(str, needs[1]))}")

    def replace(self, **kw) -> "Settings":
        return replace(self, **kw)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["buffers"] = list(self.buffers)
        return d


def _one_of(name, value, allowed):
    if value not in allowed:
        raise SettingsError(f"unknown {name} {value!r}; choose one of {', '.join(allowed)}")
