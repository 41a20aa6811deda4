"""Where the product's own files are: the built-in scenes with their references, and the page.

In an installed wheel they live inside the package (``pathlab/scenes``, ``pathlab/web``); in a
checkout they are the repository's top-level ``scenes/`` and ``web/`` folders. Everything that
needs them asks here, so the same code works from a clone, an editable install or a wheel.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parent.parent


class ResourceMissing(FileNotFoundError):
    """A file the product ships is not where it should be: a broken installation."""


def _folder(name: str) -> Path:
    packaged = resources.files("pathlab") / name
    if packaged.is_dir():
        return Path(str(packaged))
    checkout = _CHECKOUT / name
    if checkout.is_dir():
        return checkout
    raise ResourceMissing(f"PathLab's {name}/ folder is missing from this installation "
                          f"(looked in {packaged} and {checkout}); reinstall the package")


def scenes_dir() -> Path:
    """The built-in scenes (Mitsuba 3 XML)."""
    return _folder("scenes")


def references_dir() -> Path:
    """Converged references of the built-in scenes: NAME.npy, NAME.stderr.npy, NAME.json."""
    return scenes_dir() / "references"


def web_dir() -> Path:
    """The page and its static assets."""
    return _folder("web")


def builtin_scenes() -> list[str]:
    """Names of the built-in scenes ('cbox', 'veach_mis', ...)."""
    return sorted(p.stem for p in scenes_dir().glob("*.xml"))


def builtin_scene(name: str) -> Path | None:
    """The file of a built-in scene by name (with or without .xml), or None."""
    if not name or "/" in name or "\\" in name or name.startswith("."):
        return None
    p = scenes_dir() / (name if name.endswith(".xml") else name + ".xml")
    return p if p.is_file() else None


def reference(name: str) -> Path | None:
    """The converged reference image of a built-in scene (NAME.npy), or None."""
    p = references_dir() / f"{name}.npy"
    return p if p.is_file() else None
