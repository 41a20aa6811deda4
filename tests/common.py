"""Paths and scenes the tests share (imported by test modules; conftest.py stays fixtures only)."""
from __future__ import annotations

import functools
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
SHARED = ROOT.parent / "shared"
REFERENCES = SHARED / "references" if (SHARED / "references").is_dir() else SCENES / "references"
REFCHECK = SHARED / "tools" / "refcheck.py" if (SHARED / "tools" / "refcheck.py").is_file() \
    else None


@functools.lru_cache(maxsize=None)
def builtin_scene(name: str):
    from renderer import load_scene
    return load_scene(SCENES / f"{name}.xml")
