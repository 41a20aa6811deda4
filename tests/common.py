"""Paths and scenes the tests share (imported by test modules; conftest.py stays fixtures only).

Everything here is inside the repository: the tests judge the checkout they belong to."""
from __future__ import annotations

import functools
import socket
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
REFERENCES = SCENES / "references"
WEB = ROOT / "web"


def free_port() -> int:
    """A TCP port of the loopback that nothing listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def fetch(url):
    """(status, body) of an HTTP GET."""
    with urllib.request.urlopen(url, timeout=10) as r:
        return r.status, r.read()


@functools.lru_cache(maxsize=None)
def builtin_scene(name: str):
    from renderer import load_scene
    return load_scene(SCENES / f"{name}.xml")


def hits_against_mitsuba(ours, theirs, o, d):
    """Shoot the rays (o, d), (3, N) float64, at a PathLab Scene and at the same scene loaded
    in Mitsuba 3: PathLab's surface record of its hits and the pairs (j, si) for the rays
    that hit in both, j the ray's column in that record, si Mitsuba's SurfaceInteraction."""
    import mitsuba as mi
    import numpy as np
    o32, d32 = o.astype(np.float32), d.astype(np.float32)
    prim, u, v, t = ours.intersect(o32, d32)
    hit = np.flatnonzero(prim >= 0)
    surf = ours.surface(prim[hit], u[hit], v[hit], t[hit], o32[:, hit], d32[:, hit])
    pairs = []
    for j, k in enumerate(hit):
        si = theirs.ray_intersect(mi.Ray3f(mi.Point3f(o[:, k]), mi.Vector3f(d[:, k])))
        if si.is_valid():
            pairs.append((j, si))
    return surf, pairs
