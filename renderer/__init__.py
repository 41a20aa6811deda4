"""PathLab: an educational wavefront Monte Carlo path tracer (numpy + Embree).

    from renderer import load_scene, Render, Settings
    scene = load_scene("scenes/cbox.xml")
    r = Render(scene, Settings(estimator="mis", seed=1))
    r.step(16)
    image, error = r.mean(), r.stderr()

The public API is `__all__`: the server and the command-line tools use nothing else. Besides
the names below it holds three sub-namespaces, each with its own `__all__`: `metrics` (the
accuracy yardstick), `imageio` (writing and reading images) and `warptest` (the sampling lab).
"""
from __future__ import annotations

import importlib.metadata

from . import imageio, metrics, warptest
from .errors import PathLabError, SceneError, SettingsError
from .film import Film
from .inspect import inspect_pixel
from .render import Render, buffer_names, start_workers
from .settings import (BUFFERS, ESTIMATORS, HEMISPHERES, HEURISTICS, LIGHT_SELECTIONS,
                       MAX_BOUNCE_BUFFERS, MISTAKE_NEEDS, MISTAKES, Option, Settings)

__version__ = importlib.metadata.version("pathlab")     # written once, in pathlab/__init__.py


def scene_parameters(path):
    """The <default> parameters of a scene file, with the ranges its comments declare
    (scene/parameters.py: Parameter, its check and its JSON)."""
    from .scene.parameters import scene_parameters
    return scene_parameters(path)


def load_scene(path, defaults: dict | None = None, confine=None):
    """Load a Mitsuba 3 XML scene and compile it (BVH, lights) for rendering. confine: a
    folder outside which the scene may name no file (a scene sent by a page)."""
    from .scene import Scene, load_description
    return Scene(load_description(path, defaults, confine))


__all__ = [
    # scenes, renders and what they are made of
    "load_scene", "scene_parameters", "Render", "start_workers", "Settings", "Option", "Film", "buffer_names",
    "inspect_pixel",
    # the settings' vocabularies
    "ESTIMATORS", "HEURISTICS", "LIGHT_SELECTIONS", "HEMISPHERES", "BUFFERS",
    "MAX_BOUNCE_BUFFERS", "MISTAKES", "MISTAKE_NEEDS",
    # errors a user can act on
    "PathLabError", "SceneError", "SettingsError",
    # sub-namespaces
    "metrics", "imageio", "warptest",
    "__version__"]
