"""Paths and scenes the tests share (imported by test modules; conftest.py stays fixtures only).

Everything here is inside the repository: the tests judge the checkout they belong to."""
from __future__ import annotations

import functools
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
REFERENCES = SCENES / "references"
WEB = ROOT / "web"


@functools.lru_cache(maxsize=None)
def builtin_scene(name: str):
    from renderer import load_scene
    return load_scene(SCENES / f"{name}.xml")
