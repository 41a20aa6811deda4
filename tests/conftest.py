"""Shared fixtures: project paths, the shared reference material, scenes loaded once."""
from __future__ import annotations

import functools
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
SHARED = ROOT.parent / "shared"
REFERENCES = SHARED / "references" if (SHARED / "references").is_dir() else SCENES / "references"
REFCHECK = SHARED / "tools" / "refcheck.py"


@functools.lru_cache(maxsize=None)
def builtin_scene(name: str):
    from renderer import load_scene
    return load_scene(SCENES / f"{name}.xml")


@pytest.fixture(scope="session")
def cbox():
    return builtin_scene("cbox")


@pytest.fixture(scope="session")
def veach():
    return builtin_scene("veach_mis")
