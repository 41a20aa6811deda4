"""bench/floor.py, the benchmark's floor: the fewest numpy steps of the Cornell box's MIS
estimator. A yardstick is only worth its numbers if it renders the same image: its masked
mean must match the Mitsuba 3 reference, and its error must be PathLab's own at equal spp
(the same estimator, sampled with other random numbers)."""
from __future__ import annotations

import numpy as np
import pytest

from bench import floor
from renderer import Render, Settings, metrics

from common import REFERENCES, builtin_scene

SPP = 16


def test_floor_is_the_same_estimator():
    scene = builtin_scene("cbox")
    ref = np.load(REFERENCES / "cbox.npy")
    image, seconds, embree = floor.render(scene, 256, 256, SPP, seed=3)
    assert 0 < embree < seconds
    # the masked mean's sampling error at 16 spp, measured over 8 seeds: σ ≤ 0.3 % per
    # channel (a few bright paths dominate it); 1.2 % is 4σ
    assert abs(metrics.mean_difference(image, ref)).max() < 0.012
    r = Render(scene, Settings(estimator="mis", seed=3, threads=1), parallel="threads")
    r.step(SPP)
    ratio = metrics.relmse(image, ref) / metrics.relmse(r.mean(), ref)
    assert 0.8 < ratio < 1.25, ratio


def test_floor_takes_only_what_it_was_made_for():
    with pytest.raises(ValueError, match="diffuse triangles and area lights only"):
        floor.Floor(builtin_scene("veach_mis"), 64, 64)
