"""Shared fixtures: the built-in scenes, loaded once per session."""
from __future__ import annotations

import pytest

from common import REFERENCES, ROOT, SCENES, builtin_scene  # noqa: F401 (re-exported)


@pytest.fixture(scope="session")
def cbox():
    return builtin_scene("cbox")


@pytest.fixture(scope="session")
def veach():
    return builtin_scene("veach_mis")
