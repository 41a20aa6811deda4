"""PathLab: an educational wavefront Monte Carlo path tracer (numpy + Embree).

    from renderer import load_scene, Render, Settings
    scene = load_scene("scenes/cbox.xml")
    r = Render(scene, Settings(estimator="mis", seed=1))
    r.step(16)
    image, error = r.mean(), r.stderr()
"""
from __future__ import annotations

import importlib.metadata

from .errors import PathLabError, SceneError, SettingsError
from .render import Render, buffer_names
from .settings import Settings, ESTIMATORS, HEURISTICS, LIGHT_SELECTIONS, HEMISPHERES

__version__ = importlib.metadata.version("pathlab")     # written once, in pathlab/__init__.py


def load_scene(path, defaults: dict | None = None):
    """Load a Mitsuba 3 XML scene and compile it (BVH, lights) for rendering."""
    from .scene import Scene, load_description
    return Scene(load_description(path, defaults))


__all__ = ["load_scene", "Render", "buffer_names", "Settings", "SceneError", "SettingsError", "PathLabError",
           "ESTIMATORS", "HEURISTICS", "LIGHT_SELECTIONS", "HEMISPHERES", "__version__"]
