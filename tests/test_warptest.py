"""The sampling lab (renderer/warptest.py, its χ² test in renderer/chi2.py, and
server/warptest.py): the χ² survival function against scipy's, every routine passing with its pdf and rejected with its wrong pdf at the
lab's default sample count and seed, and the endpoint's answers and refusals."""
from __future__ import annotations

import threading

import numpy as np
import pytest
from fastapi.testclient import TestClient
from scipy import stats as sps

from renderer import chi2, warptest as W
from server.app import create_app
from server.warptest import MAX_N, MAX_POINTS

ROUTINES = [name for name in W.ROUTINE_NAMES if name != W.LIGHT_SELECTION]


@pytest.mark.parametrize("dof", [1, 2, 3, 7, 20, 199, 400, 5000])
def test_chi2_sf_matches_scipy(dof):
    xs = np.concatenate((np.linspace(0.0, 4 * dof + 60, 300), [1e-8, 10.0 * dof + 500]))
    for x in xs:
        ours, ref = chi2.chi2_sf(float(x), dof), float(sps.chi2.sf(x, dof))
        assert 0.0 <= ours <= 1.0
        if ref > 1e-250:
            assert abs(ours - ref) <= 1e-11 + 1e-9 * ref, (x, dof, ours, ref)
    assert chi2.chi2_sf(0.0, dof) == 1.0 and chi2.chi2_sf(float("inf"), dof) == 0.0


@pytest.mark.parametrize("name", ROUTINES)
def test_routine_passes_with_its_pdf_and_fails_with_the_mistake(name):
    right = W.run_routine(name, points=MAX_POINTS)
    assert right.result.p_value > W.LAB_ALPHA, right.result.summary()
    wrong = W.run_routine(name, mistake=True)
    assert wrong.result.p_value < W.LAB_ALPHA, wrong.result.summary()
    assert right.n == W.DEFAULT_N and right.points.shape == (2, MAX_POINTS)
    assert wrong.points.shape == (2, W.DEFAULT_N)              # every sample unless told
    assert np.all(np.abs(right.points) <= 1 + 1e-6)
    # the same seed gives the same samples and the same statistic
    again = W.run_routine(name)
    assert again.result.statistic == right.result.statistic


def test_chi2_discrete_alias_table():
    from renderer.lights.selection import AliasTable
    t = AliasTable([1.0, 2.0, 3.0, 0.5])
    us = chi2.uniforms(200_000, 2, seed=3)
    assert chi2.chi2_discrete(t.sample(*us), t.pmf).p_value > W.LAB_ALPHA
    assert chi2.chi2_discrete(t.sample(*us), np.full(4, 0.25)).p_value < W.LAB_ALPHA


def test_light_selection_of_a_scene():
    from pathlab import resources
    from renderer import load_scene
    lights = load_scene(str(resources.builtin_scene("veach_mis"))).lights
    for policy in ("power", "uniform"):
        right = W.run_light_selection(lights, policy=policy, scene_name="veach_mis")
        wrong = W.run_light_selection(lights, policy=policy, mistake=True, scene_name="veach_mis")
        assert right.result.p_value > W.LAB_ALPHA and wrong.result.p_value < W.LAB_ALPHA
        assert right.result.observed.sum() == W.DEFAULT_N


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app()) as c:
        yield c


def test_endpoint_routines(client):
    r = client.get("/api/warptest/routines")
    assert r.status_code == 200
    body = r.json()
    assert [x["name"] for x in body["routines"]] == list(W.ROUTINE_NAMES)
    assert "veach_mis" in body["scenes"] and body["max_n"] == MAX_N


def test_endpoint_runs_a_routine(client):
    r = client.get("/api/warptest", params={"routine": "cosine_hemisphere", "n": 20000})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["passed"] and body["n"] == 20000 and not body["mistake"]
    assert np.shape(body["observed"]) == np.shape(body["expected"]) == (10, 20)
    assert len(body["points"]) == 2 and len(body["points"][0]) == MAX_POINTS
    wrong = client.get("/api/warptest", params={"routine": "cosine_hemisphere", "n": 20000,
                                                 "mistake": 1}).json()
    assert not wrong["passed"] and wrong["p_value"] < W.LAB_ALPHA


def test_endpoint_light_selection(client):
    body = client.get("/api/warptest", params={"routine": "light_selection", "scene": "many_lights",
                                               "policy": "uniform", "n": 50000}).json()
    assert body["passed"] and len(body["observed"]) == len(body["expected"]) > 1


@pytest.mark.parametrize("params,message", [
    ({}, "routine is required"),
    ({"routine": "nope"}, "unknown routine"),
    ({"routine": "uniform_sphere", "n": "many"}, "n must be an integer"),
    ({"routine": "uniform_sphere", "n": 0}, "n must be between"),
    ({"routine": "uniform_sphere", "n": MAX_N + 1}, "n must be between"),
    ({"routine": "uniform_sphere", "seed": -1}, "seed must be between"),
    ({"routine": "uniform_sphere", "mistake": "maybe"}, "mistake must be 0 or 1"),
    ({"routine": "light_selection", "scene": "../etc"}, "unknown scene"),
    ({"routine": "light_selection", "scene": "cbox", "policy": "tree"}, "policy must be"),
])
def test_endpoint_refuses_bad_queries(client, params, message):
    r = client.get("/api/warptest", params=params)
    assert r.status_code == 400
    assert message in r.json()["detail"]


def test_endpoint_does_not_block_the_event_loop():
    """A long lab computation runs in a thread: the server answers other requests meanwhile."""
    import asyncio
    import time

    import httpx

    async def main():
        transport = httpx.ASGITransport(app=create_app())
        async with httpx.AsyncClient(transport=transport, base_url="http://lab") as c:
            done = {}

            async def long():
                r = await c.get("/api/warptest", params={"routine": "ggx_visible", "n": MAX_N})
                done["lab"] = time.monotonic()
                return r

            task = asyncio.create_task(long())
            await asyncio.sleep(0.05)
            status = await c.get("/api/status")
            answered = time.monotonic()
            r = await task
            assert status.status_code == 200 and r.status_code == 200
            assert answered < done["lab"]
    # in a thread of its own: the browser tests may leave an event loop running in this one
    failure = []
    t = threading.Thread(target=lambda: _run_catching(main, failure))
    t.start()
    t.join(120)
    assert not t.is_alive(), "the lab computation did not finish"
    if failure:
        raise failure[0]


def _run_catching(main, failure):
    import asyncio
    try:
        asyncio.run(main())
    except BaseException as e:  # noqa: BLE001 - re-raised in the test's thread
        failure.append(e)


@pytest.mark.parametrize("name,values", [
    ("ggx_visible", {"alpha": 0.05, "theta_o": 85.0}), ("ggx_visible", {"alpha": 1.0, "theta_o": 40.0}),
    ("uniform_cone", {"cone": 40.0}), ("uniform_cone", {"cone": 150.0}),
    ("roughplastic", {"alpha": 0.05, "theta_o": 80.0}), ("roughdielectric", {"alpha": 0.08, "theta_o": 70.0}),
])
def test_a_routine_s_parameters_change_its_samples_and_it_still_passes(name, values):
    """The lab's sliders: at the ends of their ranges the routine passes with its pdf and its
    mistake is rejected; the samples are unit directions, and others than the defaults'."""
    right = W.run_routine(name, 50_000, seed=4, points=500, **values)
    assert right.result.p_value > W.LAB_ALPHA, right.result.summary()
    assert W.run_routine(name, 50_000, seed=4, mistake=True, **values).result.p_value < W.LAB_ALPHA
    assert right.parameters == {**{p.name: p.default for p in W.PARAMETERS[name]}, **values}
    assert right.directions.shape == (3, 500)
    np.testing.assert_allclose(np.linalg.norm(right.directions, axis=0), 1, atol=1e-6)
    default = W.run_routine(name, 50_000, seed=4, points=500)
    assert np.abs(default.directions - right.directions).max() > 0.05
    with pytest.raises(ValueError, match="between"):
        W.routine(name, **{next(iter(values)): 1e3})
    with pytest.raises(ValueError, match="no parameter"):
        W.routine("uniform_sphere", alpha=0.3)


def test_the_glass_samples_both_sides_and_the_plastic_one():
    glass = W.run_routine("roughdielectric", 20_000, points=2000)
    z = np.asarray(glass.directions[2])
    assert (z > 0).mean() > 0.02 and (z < 0).mean() > 0.5          # reflection and refraction
    plastic = W.run_routine("roughplastic", 20_000, points=2000)
    assert (np.asarray(plastic.directions[2]) >= 0).all()


def test_endpoint_takes_the_parameters_and_refuses_bad_ones(client):
    body = client.get("/api/warptest", params={"routine": "roughdielectric", "n": 20000, "alpha": 0.5,
                                               "theta_o": 30}).json()
    assert body["passed"] and body["parameters"] == {"alpha": 0.5, "theta_o": 30.0}
    assert len(body["directions"]) == 3 and len(body["directions"][0]) == MAX_POINTS
    listing = {r["name"]: r for r in client.get("/api/warptest/routines").json()["routines"]}
    assert [p["name"] for p in listing["ggx_visible"]["parameters"]] == ["alpha", "theta_o"]
    assert listing["uniform_cone"]["parameters"][0]["label"].startswith("cone angle")
    for params, message in (({"alpha": 5}, "alpha must be between"), ({"alpha": "rough"}, "alpha must be a number"),
                            ({"theta_o": "nan"}, "theta_o must be between")):
        r = client.get("/api/warptest", params={"routine": "ggx_visible", **params})
        assert r.status_code == 400 and message in r.json()["detail"], r.text
    assert client.get("/api/warptest", params={"routine": "uniform_triangle"}).json()["directions"] is None


def test_at_normal_incidence_the_visible_normals_are_all_normals():
    """θo = 0: G1 (v·m) D / cosθv is D(m) cosθm, so the lab's mistake is no mistake there,
    and it says so."""
    wrong = W.run_routine("ggx_visible", 50_000, mistake=True, alpha=0.5, theta_o=0.0)
    assert wrong.result.passed and "too close" in wrong.notes[0]
