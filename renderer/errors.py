"""Errors a user can act on.

A SceneError names the file, the line and the XML element where the problem is, so that a
bad scene gives one readable line instead of a traceback from deep inside the renderer.
"""
from __future__ import annotations


class PathLabError(Exception):
    """Base class of every error PathLab raises on bad input."""


class SceneError(PathLabError):
    """A scene file (or a file it references) is malformed, unsupported or invalid."""

    def __init__(self, message: str, file: str | None = None, line: int | None = None,
                 element: str | None = None):
        self.message = message
        self.file = file
        self.line = line
        self.element = element
        super().__init__(str(self))

    def __str__(self) -> str:
        where = ""
        if self.file:
            where = str(self.file)
            if self.line:
                where += f":{self.line}"
            where += ": "
        elem = f"<{self.element}>: " if self.element else ""
        return f"{where}{elem}{self.message}"


class SettingsError(PathLabError, ValueError):
    """A render setting (estimator, spp, depth, ...) is out of range or unknown."""
