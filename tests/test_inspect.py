"""The path inspector with a light : BSDF split of several samples per strategy: every light
sample and every BSDF sample of a vertex is listed with its weight and the other strategy's
weight at the same point; the two sum to one (eq. 16.4's weights, with the split's counts),
and what the samples add is what the vertex adds."""
from __future__ import annotations

import numpy as np
import pytest

from renderer import Settings, inspect_pixel

from common import builtin_scene

#: a pixel of the Veach plates where the plates reflect the lights (64 x 48 film)
PIXEL = (30, 19)


@pytest.fixture(scope="module")
def plates():
    return builtin_scene("veach_mis")


def inspect(scene, n_paths=24, **kw):
    return inspect_pixel(scene, Settings(width=64, height=48, seed=3, **kw), *PIXEL, n_paths=n_paths)


def points(paths):
    """(own weight, other's weight) of every point a sample drew or found, with pdfs > 0:
    light samples, emission found by a BSDF sample (the further ones and the one the path
    goes on with, told at the next vertex) and the sky."""
    out = []
    for p in paths:
        for v in p["vertices"]:
            for s in v["light_samples"]:
                if s["valid"] and s["pdf_light"] > 0 and not s["delta_light"]:
                    out.append(("light", s["weight"], s["weight_bsdf"]))
            for b in v["bsdf_samples"]:
                if b["found"] is not None and b["found"]["pdf_light"]:
                    out.append(("bsdf", b["found"]["weight"], b["found"]["weight_light"]))
            if v["emission_weight"] is not None and v["depth"] > 0:
                out.append(("emitted", v["emission_weight"], v["emission_weight_light"]))
    return out


@pytest.mark.parametrize("heuristic", ["balance", "power"])
def test_every_sample_of_a_split_is_listed_and_its_weights_sum_to_one(plates, heuristic):
    paths = inspect(plates, light_samples=3, bsdf_samples=2, heuristic=heuristic)
    first = [p["vertices"][0] for p in paths if p["vertices"]]
    assert first and all(len(v["light_samples"]) == 3 for v in first)
    assert all(len(v["bsdf_samples"]) == 2 and v["bsdf_samples"][0]["continues"]
               and not v["bsdf_samples"][1]["continues"] for v in first)
    later = [v for p in paths for v in p["vertices"][1:]]
    assert later and all(len(v["bsdf_samples"]) <= 1 for v in later)   # n_b at the first only
    pts = points(paths)
    kinds = {k for k, _, _ in pts}
    assert {"light", "bsdf"} <= kinds, kinds            # the further BSDF samples found lights
    sums = np.array([w + o for _, w, o in pts])
    np.testing.assert_allclose(sums, 1.0, atol=1e-9)
    # weights strictly between 0 and 1 on the plates: the split's MIS, not one strategy alone
    assert any(0.01 < w < 0.99 for _, w, _ in pts)
    # what a vertex adds is its emission and every sample's share
    for v in (v for p in paths for v in p["vertices"]):
        parts = np.add.reduce([np.array(v["emitted"])]
                              + [np.array(s["added"]) for s in v["light_samples"]]
                              + [np.array(b.get("added", [0, 0, 0])) for b in v["bsdf_samples"]])
        np.testing.assert_allclose(v["added"], parts, rtol=1e-9, atol=1e-12)


def test_the_first_sample_of_each_strategy_stays_where_it_was(plates):
    v = inspect(plates, n_paths=2, light_samples=2, bsdf_samples=2)[0]["vertices"][0]
    assert v["light_sample"] is v["light_samples"][0]
    assert v["bsdf_sample"] is v["bsdf_samples"][0]


def test_light_samples_alone_and_bsdf_samples_alone_weigh_one(plates):
    for kw, own in ((dict(estimator="nee", light_samples=2), "light"),
                    (dict(estimator="bsdf"), "emitted")):
        pts = points(inspect(plates, **kw))
        assert any(k == own for k, _, _ in pts)
        np.testing.assert_allclose([w + o for _, w, o in pts], 1.0, atol=1e-9)


def test_a_mistake_that_breaks_mis_shows_weights_that_do_not_sum_to_one(plates):
    pts = points(inspect(plates, light_samples=2, bsdf_samples=2, mistake="no-mis-weights"))
    assert max(w + o for _, w, o in pts) > 1.05
