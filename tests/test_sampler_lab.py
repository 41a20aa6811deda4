"""The samplers in the sampling lab: renderer.warptest.sampler_point_sets and its endpoint
GET /api/warptest/samplers (server/warptest.py)."""
from __future__ import annotations

import numpy as np
import pytest
from fastapi.testclient import TestClient

from renderer import warptest as W
from renderer.samplers import point_set
from server.app import create_app
from server.warptest import SAMPLER_MAX_N


def test_point_sets_are_what_a_pixel_gets():
    sets = W.sampler_point_sets(256, seed=3, pixel=17, dim="light_point")
    assert [s.sampler for s in sets] == list(W.SAMPLERS)
    for s in sets:
        assert s.points.shape == (256, 2) and s.grid == (16, 16)
        assert np.array_equal(s.points, point_set(s.sampler, 256, seed=3, pixel=17, dim=W.SAMPLER_DIMS["light_point"][1]))
    d = {s.sampler: s for s in sets}
    assert d["stratified"].empty_cells == d["sobol"].empty_cells == 0
    assert 60 < d["independent"].empty_cells < 130           # 256 · e⁻¹ ≈ 94
    assert d["sobol"].discrepancy < d["stratified"].discrepancy < d["independent"].discrepancy
    # a grid of 2^⌊m/2⌋ × 2^⌈m/2⌉ cells for 2^m ≤ n < 2^(m+1)
    assert W.sampler_point_sets(600, dim="pixel")[0].grid == (16, 32)
    with pytest.raises(ValueError, match="unknown dimension"):
        W.sampler_point_sets(16, dim="lens flare")


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app()) as c:
        yield c


def test_endpoint_gives_the_point_sets(client):
    info = client.get("/api/warptest/routines").json()
    assert info["samplers"] == list(W.SAMPLERS) and set(info["sampler_dims"]) == set(W.SAMPLER_DIMS)
    r = client.get("/api/warptest/samplers", params={"n": 64, "pixel": 5, "seed": 2, "dim": "bsdf_dir"})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["n"] == 64 and [s["sampler"] for s in body["sets"]] == list(W.SAMPLERS)
    for s, ref in zip(body["sets"], W.sampler_point_sets(64, 2, 5, "bsdf_dir")):
        assert np.allclose(np.array(s["points"]).T, ref.points, atol=1e-5)
        assert s["discrepancy"] == pytest.approx(ref.discrepancy) and s["grid"] == [8, 8]


@pytest.mark.parametrize("params,message", [
    ({"n": 0}, "n must be between"),
    ({"n": SAMPLER_MAX_N + 1}, "n must be between"),
    ({"pixel": -1}, "pixel must be between"),
    ({"seed": "x"}, "seed must be an integer"),
    ({"dim": "../etc"}, "unknown dim"),
])
def test_endpoint_refuses_bad_queries(client, params, message):
    r = client.get("/api/warptest/samplers", params=params)
    assert r.status_code == 400 and message in r.json()["detail"]
