"""Render settings: which estimator of the chapter, and its options. Validated on creation."""
from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace

from .errors import SettingsError

ESTIMATORS = ("bsdf", "nee", "mis")
HEURISTICS = ("balance", "power")
LIGHT_SELECTIONS = ("uniform", "power")
HEMISPHERES = ("cosine", "uniform")
BUFFERS = ("emitted", "direct", "indirect", "bounces", "strategies")
MAX_BOUNCE_BUFFERS = 16


@dataclass(frozen=True)
class Settings:
    """estimator: 'bsdf' plain path tracing (emission collected where rays hit lights),
    'nee' direct illumination by light sampling + BSDF-sampled indirect light,
    'mis' one light and one BSDF sample per vertex, combined by `heuristic`.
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

    def replace(self, **kw) -> "Settings":
        return replace(self, **kw)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["buffers"] = list(self.buffers)
        return d


def _one_of(name, value, allowed):
    if value not in allowed:
        raise SettingsError(f"unknown {name} {value!r}; choose one of {', '.join(allowed)}")
