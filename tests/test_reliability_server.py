"""The viewer server under load and faults: a real uvicorn server (`python -m server`, its
default host) in a subprocess on a free loopback port, driven by `websockets` clients
(tests/load/harness.py). Every loop is bounded in count and time; every address is 127.0.0.1.

Default profile (about 30 s): 16 viewers for 10 s, 100 rapid connect/disconnect cycles,
a burst of 100 set_pane messages a second for 3 s, hostile messages and scene names, path
traversal over HTTP. Slow profile (-m slow): 16 viewers for 60 s, bursts at 256x256, 400
churn cycles, and memory over repeated rounds. `python tests/load/run.py` prints the figures
of docs/RELIABILITY.md.
"""
from __future__ import annotations

import asyncio

import pytest

from load import harness as H

CAP = 4
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(scope="module")
def server():
    # no --host: the default must be the loopback address
    with H.Server("--max-renders", str(CAP), "--max-resolution", "256", "--max-spp", "65536",
                  host=None) as s:
        s.baseline = H.warm_up(s)
        yield s
        log = s.log()
        assert "Traceback" not in log, log[-3000:]


def run(coro, timeout):
    async def bounded():
        return await asyncio.wait_for(coro, timeout)
    return H.run_async(bounded())


def assert_idle(server, result):
    assert result["drain_seconds"] < 10, result
    st = server.status()
    assert st["renders"] == 0 and st["render_threads"] == 0, st


def test_binds_the_loopback_address_only(server):
    assert server.listening() == ["127.0.0.1"], server.listening()


def test_sixteen_viewers(server):
    r = run(H.viewers_scenario(server, n=16, seconds=10), 120)
    assert not r["failures"], r["failures"][:5]
    assert not r["errors"], r["errors"][:5]
    assert r["max_renders"] <= CAP and r["max_render_threads"] <= CAP, r
    assert r["least_frames"] >= 1, r                     # every viewer saw its render
    assert r["ping"]["n"] == 16 * r["rounds"] and r["ping"]["p95_ms"] < 1000, r["ping"]
    assert r["set_pane_ack"]["p95_ms"] < 2000, r["set_pane_ack"]
    assert_idle(server, r)
    assert server.rss_mib() < server.baseline["rss_mib"] + 96, (server.rss_mib(), server.baseline)


def test_rapid_connect_and_disconnect(server):
    r = run(H.churn_scenario(server, cycles=100), 120)
    assert r["completed"] == 100, r["failures"][:5]
    assert r["ping_after_ms"] is not None
    assert_idle(server, r)


def test_burst_of_setting_changes(server):
    r = run(H.burst_scenario(server, rate=100, seconds=3), 120)
    assert r["sent"] == r["planned"] == 300, r
    assert set(r["error_codes"]) <= {"render_limit"}, r["error_codes"]
    assert r["max_renders"] <= CAP, r
    assert all(p is not None and p < 5000 for p in r["final_ping_ms"]), r
    assert_idle(server, r)


def test_hostile_messages_scene_names_and_paths(server):
    r = run(H.hostile_scenario(server), 240)
    wrong = {k: v for k, v in r["messages"].items() if v[0] != v[1] or not v[2]}
    assert not wrong, wrong
    assert r["alive_after_messages"]
    assert r["oversized_close_code"] == 1009
    assert r["bystander_alive"]
    refused = {"invalid_message", "unknown_scene"}
    accepted = {k: v for k, v in r["scene_names"].items() if v not in refused}
    assert not accepted, accepted
    assert not r["http_leaks"], r["http_leaks"]


def test_render_cap_holds_for_one_page(server):
    async def go():
        v = await H.Viewer(server.ws_url).open()
        results = [await v.set_pane(pane=i, estimator="mis", seed=100 + i) for i in range(CAP + 1)]
        st = await asyncio.to_thread(server.status)
        await v.close()
        return results, st
    results, st = run(go(), 60)
    assert [e for _, e in results] == [None] * CAP + ["render_limit"], results
    assert st["renders"] == CAP
    assert H.wait_idle(server) < 10


@pytest.mark.slow
def test_sixteen_viewers_for_a_minute(server):
    r = run(H.viewers_scenario(server, n=16, seconds=60), 300)
    assert not r["failures"] and not r["errors"], (r["failures"][:5], r["errors"][:5])
    assert r["max_renders"] <= CAP and r["max_render_threads"] <= CAP, r
    assert r["ping"]["p95_ms"] < 1000, r["ping"]
    assert_idle(server, r)
    assert server.rss_mib() < server.baseline["rss_mib"] + 96


@pytest.mark.slow
def test_bursts_at_full_resolution(server):
    old = H.SMALL
    H.SMALL = {"width": 256, "height": 256}
    try:
        r = run(H.burst_scenario(server, rate=100, seconds=10, pages=2), 300)
    finally:
        H.SMALL = old
    assert set(r["error_codes"]) <= {"render_limit"}, r["error_codes"]
    assert r["max_renders"] <= CAP, r
    assert all(p is not None and p < 10000 for p in r["final_ping_ms"]), r
    assert_idle(server, r)


@pytest.mark.slow
def test_memory_returns_to_a_plateau_over_repeated_rounds(server):
    """Five rounds of churn, bursts and viewers: the memory after each round stops growing
    (the allocator keeps some of the peak; a leak would grow round after round)."""
    after = []
    for _ in range(5):
        run(H.churn_scenario(server, cycles=80), 120)
        run(H.burst_scenario(server, rate=100, seconds=3), 120)
        run(H.viewers_scenario(server, n=8, seconds=5), 120)
        H.wait_idle(server)
        after.append(server.rss_mib())
    assert after[-1] - after[1] < 32, after
