"""Shared fixtures: the built-in scenes, loaded once per session.

Under pytest-xdist (`tests/run_all.sh` runs `-n 2 --dist loadgroup`) the tests are spread
over the workers by the groups given here:
* the files whose tests judge time (a server under load, renders killed at moments measured
  on this machine, the browser) form one group, so that they run one after another in one
  worker and never beside each other;
* the files of independent computations without module fixtures are spread test by test;
* every other file is a group of its own, so that its module fixtures (a server, a built
  wheel, a batch run) are set up once.

The tests of Ctrl-C send SIGINT as a user's terminal would. A suite started as a background
job of a script inherits SIGINT ignored (POSIX has such jobs ignore it), and so would every
render the tests start; pytest_configure gives the suite's processes (and so the ones they
start) Python's own handler back.
"""
from __future__ import annotations

import signal
from pathlib import Path

import pytest

from common import REFERENCES, ROOT, SCENES, builtin_scene  # noqa: F401 (re-exported)

TIMED = {"test_reliability_server.py", "test_reliability_cli.py", "test_server.py", "e2e"}
SPREAD = {"test_anisotropic.py", "test_bsdfs_against_mitsuba.py", "test_closed_forms.py",
          "test_reliability_numerics.py", "test_robustness.py", "test_warps.py",
          "test_bsdf_sampling.py", "test_fresnel.py", "test_lights.py", "test_samplers.py",
          "test_docs.py"}


def pytest_configure(config):
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def pytest_collection_modifyitems(config, items):
    tests = Path(__file__).resolve().parent
    for item in items:
        path = item.path.resolve()
        top = path.relative_to(tests).parts[0] if path.is_relative_to(tests) else path.name
        if top in TIMED:
            item.add_marker(pytest.mark.xdist_group("timed"))
        elif top not in SPREAD:
            item.add_marker(pytest.mark.xdist_group(top))


@pytest.fixture(scope="session")
def cbox():
    return builtin_scene("cbox")


@pytest.fixture(scope="session")
def veach():
    return builtin_scene("veach_mis")
