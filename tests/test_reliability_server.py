"""The viewer server under load and faults: a real uvicorn server (`python -m server`, its
default host) in a subprocess on a free loopback port, driven by `websockets` clients
(tests/load/harness.py). Every loop is bounded in count and time; every address is 127.0.0.1.

Default profile (about 45 s): 16 viewers for 10 s, a class of 30 viewers with 30 distinct
settings to 16 spp, 100 rapid connect/disconnect cycles, a burst of 100 set_pane messages a
second for 3 s, hostile messages and scene names, path traversal over HTTP, the cap on renders
held. Slow profile (-m slow): 16 viewers for 60 s, a class of 60, bursts at 256x256, and
memory over repeated rounds. `python tests/load/run.py` prints the figures of
docs/RELIABILITY.md.

The server runs with its default limits except the connections per address (every viewer
here comes from 127.0.0.1).
"""
from __future__ import annotations

import asyncio
import os

import pytest

from load import harness as H
from server.hub import KEEP_RECENT

VARIANTS = 4                # distinct settings of viewers_scenario
CORES = len(os.sched_getaffinity(0))
CONNECTIONS = "128"
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(scope="module")
def server():
    # no --host: the default must be the loopback address
    with H.Server("--max-resolution", "256", "--max-spp", "65536",
                  "--max-connections-per-client", CONNECTIONS, host=None) as s:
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
    assert r["max_renders"] <= VARIANTS and r["max_render_threads"] <= CORES, r
    assert r["least_frames"] >= 1, r                     # every viewer saw its render
    assert r["ping"]["n"] == 16 * r["rounds"] and r["ping"]["p95_ms"] < 1000, r["ping"]
    assert r["set_pane_ack"]["p95_ms"] < 2000, r["set_pane_ack"]
    assert_idle(server, r)
    assert server.rss_mib() < server.baseline["rss_mib"] + 96, (server.rss_mib(), server.baseline)


def assert_class(server, r, n):
    """Every viewer of the class got frames and reached its target, none was refused, no
    error; every render was its own; never more worker threads than cores."""
    assert r["got_a_frame"] == r["reached_target"] == n, r
    assert r["refused"] == 0 and not r["errors"] and not r["failures"], (r["errors"][:5], r["failures"][:5])
    assert r["distinct_settings"] == n and r["max_renders"] == n, r
    assert r["max_render_threads"] <= CORES and r["most_running"] <= CORES, r
    assert r["ping"]["n"] > 0 and r["ping"]["p95_ms"] < 2000, r["ping"]
    assert r["max_render_mib"] < n, r                   # 32x32 films: 0.8 MiB each
    assert_idle(server, r)


def test_a_class_of_thirty_viewers_with_thirty_settings(server):
    r = run(H.class_scenario(server, n=30, target_spp=16), 600)
    assert_class(server, r, 30)
    assert r["told_a_place"] >= 1, r                    # the later pages were told they wait


def test_rapid_connect_and_disconnect(server):
    r = run(H.churn_scenario(server, cycles=100), 120)
    assert r["completed"] == 100, r["failures"][:5]
    assert r["ping_after_ms"] is not None
    assert_idle(server, r)


def test_burst_of_setting_changes(server):
    r = run(H.burst_scenario(server, rate=100, seconds=3), 120)
    assert r["sent"] == r["planned"] == 300, r
    # 110 messages a second, over the 20 a page may send: some are refused, no render is
    assert set(r["error_codes"]) <= {"rate_limit"}, r["error_codes"]
    # six panes watch at most six renders; the page keeps at most KEEP_RECENT it left
    assert r["max_watched"] <= 6 and r["max_renders"] <= 6 + KEEP_RECENT, r
    assert r["max_render_threads"] <= CORES, r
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


def test_a_render_over_the_cap_waits_in_line_and_comes_in_when_one_goes_idle():
    """A server that holds at most 4 renders: a page's 5 renders of its own, all rendering,
    get 5 acks; the fifth waits in line, told so, holding nothing, while the 4 progress. A
    pane that changes its settings makes room: the render it leaves is kept, idle, and freed
    for the fifth, which comes in and renders; the pane's new render waits in line."""
    cap = 4

    async def go(s):
        v = await H.Viewer(s.ws_url).open()
        results = [await v.set_pane(pane=i, estimator="mis", seed=100 + i) for i in range(cap + 1)]
        while cap not in v.in_line:
            await asyncio.sleep(0.05)
        st = await asyncio.to_thread(s.status)
        while v.frames < 4 * cap:                       # frames of all four (a count, no deadline)
            await asyncio.sleep(0.05)
        progressed = {j["id"]: j["spp"] for j in (await asyncio.to_thread(s.status))["jobs"] if j["spp"]}
        await v.set_pane(pane=0, estimator="mis", seed=200)

        def fifth(status):
            return next(p for viewer in status["viewers"] for p in viewer["panes"] if p["pane"] == cap)
        while not fifth(after := await asyncio.to_thread(s.status))["spp"]:     # a count, no deadline
            await asyncio.sleep(0.05)
        await v.close()
        return results, st, progressed, after, v.errors

    with H.Server("--max-renders", str(cap), "--max-resolution", "256", host=None) as s:
        results, st, progressed, after, errors = run(go(s), 120)
        assert [e for _, e in results] == [None] * (cap + 1), results
        assert st["renders"] == cap and st["in_line"] == 1
        assert len(progressed) == cap and all(spp >= 1 for spp in progressed.values()), progressed
        assert not errors, errors
        assert after["renders"] == cap and after["in_line"] == 1        # pane 0's new render
        assert H.wait_idle(s) < 10
        assert "Traceback" not in s.log()


@pytest.mark.slow
def test_sixteen_viewers_for_a_minute(server):
    r = run(H.viewers_scenario(server, n=16, seconds=60), 300)
    assert not r["failures"] and not r["errors"], (r["failures"][:5], r["errors"][:5])
    assert r["max_renders"] <= VARIANTS and r["max_render_threads"] <= CORES, r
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
    assert set(r["error_codes"]) <= {"rate_limit"}, r["error_codes"]
    assert r["max_watched"] <= 12 and r["max_renders"] <= 2 * (6 + KEEP_RECENT), r
    assert r["max_render_threads"] <= CORES, r
    assert all(p is not None and p < 10000 for p in r["final_ping_ms"]), r
    assert_idle(server, r)


@pytest.mark.slow
def test_a_class_of_sixty_viewers_with_sixty_settings(server):
    r = run(H.class_scenario(server, n=60, target_spp=16), 900)
    assert_class(server, r, 60)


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
