"""Buffers a film holds only once a view needs them (renderer/film.py's Late, Render.start
and fill_late): a render that holds no buffer at first keeps the image, its statistics and
counters bit-identical to one that holds them all; a buffer begun at pass k takes every pass
after it and, once fill_late has traced passes 0 … k − 1 again, holds the same sums as one
held from the first pass (the same samples, added in another order: equal to float64
rounding). Box and gaussian films, and the memory held."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from renderer import Render, Settings, load_scene

ROOT = Path(__file__).resolve().parents[1]
BUFFERS = ("emitted", "direct", "indirect", "bounces", "strategies")


@pytest.fixture(scope="module", params=["cbox.xml", "tests/filter_edges.xml"], ids=["box", "gaussian"])
def scene(request):
    return load_scene(ROOT / "scenes" / request.param)


def settings(**kw):
    return Settings(estimator="mis", seed=3, width=20, height=16, threads=1, buffers=BUFFERS, **kw)


def test_a_buffer_begun_late_and_filled_equals_one_held_from_the_first_pass(scene):
    full = Render(scene, settings(), parallel="threads")
    full.step(6)
    late = Render(scene, settings(), parallel="threads", held=())
    assert late.film.buffers == {} and late.memory < full.memory
    late.step(4)
    grew = late.start(["indirect", "bounce2", "strategy_light"])
    assert grew > 0 and late.late_passes == 4
    late.step(2)
    assert late.buffer_spp("indirect") == 2 and late.buffer_spp("bounce2") == 2
    # the mean of a late buffer is over the passes it holds: passes 4 and 5 alone
    part = late.buffer("indirect")
    assert np.isfinite(part).all() and part.max() > 0
    assert late.fill_late(3) == 3 and late.late_passes == 1 and late.buffer_spp("indirect") == 5
    assert late.fill_late(10) == 1 and late.late_passes == 0 and late.fill_late(1) == 0
    assert late.spp == full.spp == 6 and late.buffer_spp("indirect") == 6
    # the image, its statistics and the counters: bit-identical, fill_late adds nothing to them
    assert np.array_equal(late.mean(), full.mean()) and np.array_equal(late.stderr(), full.stderr())
    untimed = [{k: v for k, v in r.counters.to_dict().items() if k == "rays"} for r in (late, full)]
    assert untimed[0] == untimed[1]
    for name in ("indirect", "bounce2", "strategy_light"):
        a, b = late.buffer(name), full.buffer(name)
        assert b.max() > 0
        np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-7 * b.max())
    assert set(late.film.buffers) == {"indirect", "bounce2", "strategy_light"}
    assert late.memory < full.memory / 4
    full.close()
    late.close()


def test_a_buffer_begun_before_the_first_pass_is_complete_at_once(scene):
    r = Render(scene, settings(), parallel="threads", held=())
    r.start(["emitted"])
    r.step(2)
    assert r.late_passes == 0 and r.buffer_spp("emitted") == 2
    full = Render(scene, settings(), parallel="threads")
    full.step(2)
    assert np.array_equal(r.buffer("emitted"), full.buffer("emitted"))
    r.close()
    full.close()
