"""What every batch operation shares: finding scenes and references, checking outputs up
front, turning arguments into Settings, and the metadata written beside every output."""
from __future__ import annotations

import datetime
import hashlib
import math
import os
import platform
import tempfile
from pathlib import Path

import numpy as np

from renderer import ESTIMATORS, MISTAKES, PathLabError, Settings, SettingsError, load_scene
from renderer.imageio import FORMATS, read_exr

from . import __version__, resources


class BatchError(PathLabError):
    """A batch job cannot run as asked (bad arguments, missing files, size mismatch)."""


# -- scenes and references -------------------------------------------------------------------
def resolve_scene(scene) -> Path:
    """A scene file, or the name of a built-in scene ('cbox', 'veach_mis', ...)."""
    p = Path(scene)
    if p.is_file():
        return p
    if p.exists():
        raise BatchError(f"scene {str(scene)!r} is not a file")
    name = str(scene)
    builtin = resources.builtin_scene(name)
    if builtin is not None:
        return builtin
    known = ", ".join(resources.builtin_scenes())
    raise BatchError(f"no scene file {name!r} (and no built-in scene of that name"
                     + (f"; built-in: {known})" if known else ")"))


def file_sha256(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def resolve_reference(reference) -> Path:
    """A reference file, or the name of a built-in scene: its converged reference."""
    p = Path(reference)
    if p.is_file():
        return p
    name = str(reference)
    builtin = resources.reference(name) if resources.builtin_scene(name) is not None else None
    if builtin is not None:
        return builtin
    known = ", ".join(n for n in resources.builtin_scenes() if resources.reference(n) is not None)
    raise BatchError(f"no reference file {name!r} (and no built-in scene of that name with a reference"
                     + (f"; those with one: {known})" if known else ")"))


def load_reference(path, size: tuple[int, int] | None = None, downsample: bool = False):
    """A reference image (H, W, 3) float32 from .npy or .exr, or a built-in scene's (by its
    name). With `size` = (W, H) it must match the render; `downsample` box-filters a
    reference whose size is an integer multiple (exact for the box pixel filter: a big pixel
    is the mean of the small ones)."""
    p = resolve_reference(path)
    try:
        if p.suffix.lower() == ".npy":
            ref = np.load(p, allow_pickle=False)
        elif p.suffix.lower() == ".exr":
            layers = read_exr(p)
            key = next((k for k in ("RGB", "RGBA") if k in layers), None)
            if key is None:
                raise BatchError(f"reference {p.name}: no RGB layer in the EXR")
            ref = layers[key]
        else:
            raise BatchError(f"reference {p.name}: use a .npy or .exr file")
    except BatchError:
        raise
    except Exception as e:  # a corrupt file of the right name
        raise BatchError(f"reference {p.name} cannot be read: {e}") from None
    ref = np.asarray(ref)
    if ref.ndim != 3 or ref.shape[2] < 3:
        raise BatchError(f"reference {p.name} has shape {ref.shape}, not (H, W, 3)")
    ref = np.ascontiguousarray(ref[..., :3], np.float32)
    if not np.isfinite(ref).all():
        raise BatchError(f"reference {p.name} holds NaN or infinite values")
    if size is not None:
        w, h = size
        rh, rw = ref.shape[:2]
        if (rw, rh) != (w, h):
            fx, fy = rw // w, rh // h
            exact = fx == fy and fx >= 1 and fx * w == rw and fy * h == rh
            if downsample and exact:
                ref = ref.reshape(h, fy, w, fx, 3).astype(np.float64).mean(axis=(1, 3)).astype(np.float32)
            else:
                hint = f"render at --resolution {rw}x{rh}"
                if exact and not downsample:
                    hint += " or box-filter the reference down (--downsample-reference)"
                raise BatchError(f"reference {p.name} is {rw}x{rh} but the render is {w}x{h}: {hint}")
    return ref


# -- outputs, checked before any rendering ---------------------------------------------------
def check_writable_folder(folder: Path, what: str = "output"):
    """The folder exists and a file can really be created in it (os.access lies for root)."""
    folder = Path(folder) if str(folder) else Path(".")
    if not folder.is_dir():
        raise BatchError(f"{what} folder {str(folder)!r} does not exist")
    try:
        fd, probe = tempfile.mkstemp(prefix=".pathlab-probe-", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError:
        raise BatchError(f"{what} folder {str(folder)!r} is not writable") from None


def check_output(path, formats=FORMATS) -> Path:
    """An output file name with a known extension in a writable folder."""
    path = Path(path)
    if path.suffix.lower() not in formats:
        raise BatchError(f"{path.name}: the output must end in {', '.join(formats)}")
    if path.is_dir():
        raise BatchError(f"output {str(path)!r} is a folder")
    check_writable_folder(path.parent)
    return path


def make_output_dir(path) -> Path:
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise BatchError(f"output {str(path)!r} exists and is not a folder")
    if not path.exists():
        check_writable_folder(path.parent if str(path.parent) else Path("."))
        path.mkdir(parents=False)
    check_writable_folder(path)
    return path


# -- arguments -------------------------------------------------------------------------------
def parse_resolution(value) -> tuple[int | None, int | None]:
    """'WxH', (W, H) or None."""
    if value is None:
        return None, None
    if isinstance(value, str):
        try:
            w, h = (int(x) for x in value.lower().split("x"))
        except ValueError:
            raise BatchError(f"resolution {value!r} is not WxH, e.g. 256x256") from None
    else:
        try:
            w, h = (int(x) for x in value)
        except (TypeError, ValueError):
            raise BatchError(f"resolution {value!r} is not (width, height)") from None
    for side in ("width", "height"):
        try:
            Settings.options()[side].check(w if side == "width" else h)
        except SettingsError as e:
            raise BatchError(f"resolution {w}x{h}: {e}") from None
    return w, h


def estimator_list(estimators) -> list[str]:
    """'bsdf,nee' or a sequence of estimator names: known, none twice."""
    if isinstance(estimators, str):
        estimators = [e.strip() for e in estimators.split(",") if e.strip()]
    estimators = list(estimators)
    if not estimators:
        raise BatchError("no estimator given")
    for e in estimators:
        if e not in ESTIMATORS:
            raise BatchError(f"unknown estimator {e!r}; choose from {', '.join(ESTIMATORS)}")
    if len(set(estimators)) != len(estimators):
        raise BatchError(f"estimator listed twice in {','.join(estimators)}")
    return estimators


def positive_list(values, name, kind) -> list:
    """'1,4,16', a number or a sequence: every value a finite `kind` (int or float) > 0."""
    if isinstance(values, str):
        values = [v.strip() for v in values.split(",") if v.strip()]
    elif isinstance(values, (int, float)):
        values = [values]
    out = []
    for v in values:
        try:
            x = kind(v)
            if kind is int and isinstance(v, float) and v != int(v):
                raise ValueError
        except (TypeError, ValueError):
            raise BatchError(f"{name}: {v!r} is not a {'whole number' if kind is int else 'number'}") from None
        if not (x > 0 and math.isfinite(x)):
            raise BatchError(f"{name}: {v!r} must be > 0")
        out.append(x)
    if not out:
        raise BatchError(f"{name}: no value given")
    return out


def prepare(scene, settings, defaults, resolution, setting_values):
    """(scene file, loaded scene, Settings) from what a caller handed us: a file, a built-in
    name or a loaded scene; a Settings and/or keyword setting values; resolution 'WxH'."""
    if hasattr(scene, "desc") and hasattr(scene, "sensor"):     # an already loaded scene
        sc, path = scene, Path(scene.desc.path)
    else:
        path = resolve_scene(scene)
        sc = load_scene(path, dict(defaults or {}))
    st = settings if settings is not None else Settings()
    if not isinstance(st, Settings):
        raise BatchError("settings must be a renderer.Settings")
    kw = dict(setting_values)
    w, h = parse_resolution(resolution)
    if w is not None:
        kw.update(width=w, height=h)
    if kw:
        unknown = sorted(set(kw) - set(Settings.options()))
        if unknown:
            raise BatchError(f"unknown setting {unknown[0]!r}; settings are "
                             + ", ".join(Settings.options()))
        if "buffers" in kw:
            kw["buffers"] = tuple(kw["buffers"])
        st = st.replace(**kw)
    return path, sc, st


def film_size(sc, st) -> tuple[int, int]:
    """(W, H) of a render: the settings' size, else the scene's film."""
    eff = st.resolved(sc)
    return eff.width, eff.height


def integrator_values(sc, st) -> dict:
    """The integrator values a render really uses (settings override the scene's)."""
    eff = st.resolved(sc)
    return {"max_depth": eff.max_depth, "rr_depth": eff.rr_depth,
            "hide_emitters": eff.hide_emitters, "russian_roulette": eff.russian_roulette}


# -- labels and metadata ---------------------------------------------------------------------
ESTIMATOR_LABELS = {"bsdf": "BSDF sampling", "nee": "light sampling", "mis": "MIS"}


def estimator_label(estimator: str, settings: Settings | None = None) -> str:
    """'MIS (balance)', with the sampler where it is not the default ('MIS (balance),
    independent'); a deliberately wrong estimator says so: 'MIS (balance), WRONG: no-cosine'."""
    label = ESTIMATOR_LABELS.get(estimator, estimator)
    if estimator == "mis" and settings is not None:
        label += f" ({settings.heuristic})"
    if settings is not None and settings.sampler != Settings.options()["sampler"].default:
        label += ", " + (settings.sampler or "the scene's sampler")
    if settings is not None and settings.mistake:
        label += f", WRONG: {settings.mistake}"
    return label


def mistake(settings: Settings) -> dict | None:
    """What the sidecar says of a deliberately wrong estimator (Settings.mistake), else None."""
    if not settings.mistake:
        return None
    return {"name": settings.mistake, "wrong": True, "rule": MISTAKES[settings.mistake]}


def column_label(mode: str, column) -> str:
    """The heading of a compare column: '16 spp' or '0.5 s'."""
    return f"{column} spp" if mode == "spp" else f"{column:g} s"


def stamp() -> dict:
    """Who wrote a file, and when: the start of every sidecar's metadata."""
    return {"renderer": "pathlab", "version": __version__, "python": platform.python_version(),
            "numpy": np.__version__,
            "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}
