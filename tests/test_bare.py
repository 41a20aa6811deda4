"""bench/bare.py, the benchmark's bare tracer: the fewest numpy steps of the MIS estimator
of the Cornell box and the Veach plates. A yardstick is only worth its numbers if it renders
the same image: its masked mean must match the Mitsuba 3 reference, and its error must be
PathLab's own at equal spp (the same estimator, sampled with other random numbers)."""
from __future__ import annotations

import numpy as np
import pytest

from bench import bare
from renderer import Render, Settings, metrics

from common import REFERENCES, builtin_scene


# the masked mean's sampling error, measured over 8 seeds (Cornell box, 16 spp) and 4 seeds
# (Veach plates, 8 spp): σ ≤ 0.3 % per channel (a few bright paths dominate it); the bounds
# are about 4σ
@pytest.mark.parametrize("scene, selection, spp, mean_tol", [("cbox", "power", 16, 0.012),
                                                               ("veach_mis", "uniform", 8, 0.015)])
def test_bare_is_the_same_estimator(scene, selection, spp, mean_tol):
    sc = builtin_scene(scene)
    ref = np.load(REFERENCES / f"{scene}.npy")
    w, h = sc.sensor.width, sc.sensor.height
    image, seconds, embree, rays = bare.render(sc, w, h, spp, seed=3, selection=selection)
    assert 0 < embree <= rays < seconds
    assert abs(metrics.mean_difference(image, ref)).max() < mean_tol
    r = Render(sc, Settings(estimator="mis", seed=3, threads=1, light_selection=selection), parallel="threads")
    r.step(spp)
    ratio = metrics.relmse(image, ref) / metrics.relmse(r.mean(), ref)
    assert 0.8 < ratio < 1.25, ratio


def test_bare_takes_only_what_it_was_made_for():
    with pytest.raises(ValueError, match="diffuse and rough conductor"):
        bare.Bare(builtin_scene("many_lights"), 64, 64)
