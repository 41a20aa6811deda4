"""Scene loading: a Mitsuba 3 XML file becomes a SceneDescription (plain data), which is
compiled into a Scene (one Embree BVH, the light tables, the materials)."""
from __future__ import annotations

from .compile import Scene
from .loader import load_description

__all__ = ["Scene", "load_description"]
